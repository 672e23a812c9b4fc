"""PyElastica 1.0.0 on the matched inertial problem of scenes/run_submerged_inertia.toml.

The submerged Fig. 10 sheet (2.20 x 0.66 x 0.03 mm, E = 0.165 MPa, density 2000 kg/m^3,
magnetization 45 kA/m rotating with s at one turn per length), free, in a 0.4 mT field rotating
ccw at 10 Hz, with the resistive-force drag xi_n = 4.0664e-3, xi_t = 3.0059e-3 Pa s, from rest,
3 periods. Prints one JSON line: the centroid velocity over period 3 (trapezoid mean of the
nodes, as magsheet's summary), the wall time of the time loop (after a short warm-up that
compiles PyElastica's numba kernels), the number of steps.

The Cosserat rod (round section in PyElastica) is matched to the sheet where the sheet's
physics lives: the radius gives the sheet's area (mass per length rho W T), its bend matrix and
the segments' rotational inertia are the sheet's (E W T^3 / 12, rho W T^3 / 12), stretch and
shear keep PyElastica's E A and
G A = E A / 3 (Poisson 0.5): strains ~3e-4 under the magnetic couple, so the rod is inextensible
and unshearable to about the accuracy compared (magsheet's Kirchhoff rod neglects the
rotational inertia, of relative size T^2 k^2 / 12 ~ 6e-4 for the sheet's wavenumbers k). Drag per node: -(xi_t (v.t) t + xi_n (v - (v.t) t)) on
the node's dual length (h/2 at the ends), t the mean tangent of the adjacent elements; magnetic
couple per element A M |B| sin(angle(B) - theta - 2 pi s / L), s at the element's middle,
applied in the element's material frame. Position Verlet, fixed step `--dt`.

Usage: python bench/pyelastica_peer.py --elements 50 --dt 1e-5
"""
import argparse
import json
import time

import numba
import numpy as np
import elastica as ea

# PyElastica refuses bending stiffnesses and moments of inertia below 2.2e-12 (its absolute
# tolerance): the run is in millimetres, milliseconds and milligrams. Then a pressure of 1 Pa
# is 1e-3, a force of 1 N is 1e3, a viscous drag of 1 Pa s is 1 and a velocity of 1 m/s is 1.
L, W, T = 2.20, 0.66, 0.03  # mm
E, RHO = 0.165e6 * 1e-3, 2000.0 * 1e-3  # mg/(mm ms^2), mg/mm^3
B0, FREQ = 0.4e-3, 10.0 * 1e-3  # T, 1/ms
# A M (area times magnetization, N/T) in force units per tesla.
AM = (0.66e-3 * 0.03e-3) * 45e3 * 1e3
XI_N, XI_T = 4.0664e-3, 3.0059e-3  # Pa s = mg/(mm ms)
PERIOD = 1.0 / FREQ  # ms
NPER = 3


class Sim(ea.BaseSystemCollection, ea.Forcing):
    pass


@numba.njit(cache=True)
def _drag(tangents, velocity, dual, forces):
    n = tangents.shape[1]
    for k in range(n + 1):
        tx = tz = 0.0
        if k > 0:
            tx += tangents[0, k - 1]
            tz += tangents[2, k - 1]
        if k < n:
            tx += tangents[0, k]
            tz += tangents[2, k]
        norm = np.sqrt(tx * tx + tz * tz)
        tx /= norm
        tz /= norm
        vx, vy, vz = velocity[0, k], velocity[1, k], velocity[2, k]
        vt = vx * tx + vz * tz
        forces[0, k] -= dual[k] * (XI_T * vt * tx + XI_N * (vx - vt * tx))
        forces[1, k] -= dual[k] * XI_N * vy
        forces[2, k] -= dual[k] * (XI_T * vt * tz + XI_N * (vz - vt * tz))


@numba.njit(cache=True)
def _couple(tangents, directors, material, am_h, bx, bz, torques):
    for j in range(tangents.shape[1]):
        phi = np.arctan2(tangents[2, j], tangents[0, j]) + material[j]
        tau = am_h * (bz * np.cos(phi) - bx * np.sin(phi))
        # Positive tau turns x towards z: about -y; into the element's material frame.
        for i in range(3):
            torques[i, j] -= directors[i, 1, j] * tau


class SheetLoads(ea.NoForces):
    """RFT drag on the nodes and the magnetic couple on the elements (x-z plane)."""

    def __init__(self, n):
        super().__init__()
        h = L / n
        self.h = h
        self.dual = np.full(n + 1, h)
        self.dual[0] = self.dual[-1] = 0.5 * h
        self.material = 2.0 * np.pi * (np.arange(n) + 0.5) * h / L

    def apply_forces(self, system, time=0.0):
        _drag(system.tangents, system.velocity_collection, self.dual, system.external_forces)

    def apply_torques(self, system, time=0.0):
        a = 2.0 * np.pi * FREQ * time
        _couple(
            system.tangents,
            system.director_collection,
            self.material,
            AM * self.h,
            B0 * np.cos(a),
            B0 * np.sin(a),
            system.external_torques,
        )


def build(n):
    radius = np.sqrt(W * T / np.pi)
    rod = ea.CosseratRod.straight_rod(
        n,
        np.zeros(3),
        np.array([1.0, 0.0, 0.0]),
        np.array([0.0, 0.0, 1.0]),
        L,
        radius,
        RHO,
        youngs_modulus=E,
    )
    # The sheet's bending stiffness and rotational inertia about both bending axes (the
    # motion bends about d2). The round section's inertia, rho A^2 / (4 pi), is 21 times the
    # sheet's: kept, it moved the period-3 velocity by 1.2e-3 (100 elements).
    i_sheet = W * T**3 / 12.0
    rod.bend_matrix[0, 0, :] = E * i_sheet
    rod.bend_matrix[1, 1, :] = E * i_sheet
    h = L / n
    for k in range(n):
        j = rod.mass_second_moment_of_inertia[:, :, k].copy()
        j[0, 0] = j[1, 1] = RHO * i_sheet * h
        rod.mass_second_moment_of_inertia[:, :, k] = j
        rod.inv_mass_second_moment_of_inertia[:, :, k] = np.linalg.inv(j)
    sim = Sim()
    sim.append(rod)
    sim.add_forcing_to(rod).using(SheetLoads, n)
    sim.finalize()
    return sim, rod


def centroid(rod):
    x = rod.position_collection
    n = x.shape[1] - 1
    return (x[:, 1:n].sum(axis=1) + 0.5 * (x[:, 0] + x[:, n])) / n


def run(n, dt):
    steps_per_period = int(round(PERIOD / (dt * 1e3)))
    dt = PERIOD / steps_per_period
    # Warm-up: numba compiles the kernels on the first steps.
    sim, rod = build(n)
    stepper = ea.PositionVerlet()
    t = np.float64(0.0)
    for _ in range(5):
        t = stepper.step(sim, t, np.float64(dt))
    sim, rod = build(n)
    stepper = ea.PositionVerlet()
    t = np.float64(0.0)
    start = time.perf_counter()
    c2 = None
    for period in range(NPER):
        for _ in range(steps_per_period):
            t = stepper.step(sim, t, np.float64(dt))
        if period == NPER - 2:
            c2 = centroid(rod)
    wall = time.perf_counter() - start
    c3 = centroid(rod)
    v = (c3 - c2) / PERIOD
    finite = bool(np.all(np.isfinite(rod.position_collection)))
    return {
        "elements": n,
        "dt": dt * 1e-3,
        "steps": 3 * steps_per_period,
        "velocity_m_s": [float(v[0]), float(v[2])],
        "wall_s": wall,
        "finite": finite,
    }


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--elements", type=int, required=True)
    p.add_argument("--dt", type=float, required=True)
    a = p.parse_args()
    print(json.dumps(run(a.elements, a.dt)))
