"""Finite eigenvalues of the linearized rod DAE, det(F_y + lambda F_y') = 0, from the pencil
that `cargo run --release --example inertial_spectrum -- SCENE N OUT.txt` writes.

Prints the oscillatory modes (Im lambda > 0) by frequency: omega = Im lambda, damping rate
-Re lambda and damping ratio zeta = -Re lambda / |lambda|, and the highest omega against n^2.
Needs numpy and scipy (validation/.venv).

    python bench/pencil_spectrum.py /tmp/pencil16.txt [/tmp/pencil32.txt ...]
"""
import sys

import numpy as np
import scipy.linalg as sl

for path in sys.argv[1:]:
    with open(path) as f:
        n = int(f.readline())
        m = np.loadtxt(f)
    fy, fyp = m[:n], m[n:]
    lam = sl.eig(fy, -fyp, right=False)
    lam = lam[np.isfinite(lam)]
    osc = lam[lam.imag > 1e-9 * np.abs(lam).max()]
    osc = osc[np.argsort(osc.imag)]
    real = lam[np.abs(lam.imag) <= 1e-9 * np.abs(lam).max()]
    print(f"{path}: {n} unknowns, {lam.size} finite eigenvalues, {osc.size} oscillatory pairs")
    print(f"  real eigenvalues (rigid motion, overdamped): {np.sort(real.real)[:6]} ...")
    for k in list(range(min(4, osc.size))) + list(range(max(4, osc.size - 3), osc.size)):
        z = osc[k]
        print(f"  mode {k + 1:3d}: omega {z.imag:10.4e} rad/s, damping rate {-z.real:9.3e} 1/s, "
              f"zeta {-z.real / abs(z):8.2e}")
    if osc.size:
        print(f"  highest omega / n_elements^2 = {osc[-1].imag / ((n - 6) / 10) ** 2:.4e} rad/s")
