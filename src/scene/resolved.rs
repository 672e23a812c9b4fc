//! What a scene resolves to: every parameter in SI units (the provenance's resolved
//! parameters without the derived physics quantities), the field directions of a statics sweep, the keys a statics run ignores.
use serde_json::json;
use toml::Table;

use super::keys;
use super::reader::Reader;
use super::{FieldKind, FieldKindName, MagnetizationProfile, ProfileName, Scene};
use crate::mesh::GridSpacing;
use crate::names::Named;

impl Scene {
    /// Dotted keys present in the scene that a statics run does not use (fluid, viscosity,
    /// time-stepping keys), in addition to [`Scene::ignored_keys`].
    pub fn ignored_by_statics(&self) -> Vec<String> {
        let table: Table = toml::from_str(&self.text).unwrap_or_default();
        let r = Reader::new(&table, &self.origin);
        let mut ignored: Vec<String> = self.ignored_keys.clone();
        for k in keys::all_keys().filter(|k| !k.statics && r.has(k.key)) {
            if !ignored.iter().any(|x| x == k.key) {
                ignored.push(k.key.into());
            }
        }
        ignored
    }

    /// Every parameter of the scene in SI units (the provenance's resolved parameters without
    /// the derived physics quantities, which `crate::assemble::resolved` adds).
    pub fn parameters_json(&self) -> serde_json::Value {
        let s = &self.sheet;
        let profile = ProfileName::of(&self.magnetization.profile).name();
        let wavelength = match self.magnetization.profile {
            MagnetizationProfile::Sinusoidal { wavelength } => Some(wavelength),
            MagnetizationProfile::Uniform => None,
        };
        let field_kind = match self.field.kind {
            FieldKind::Constant { angle } => {
                json!({"kind": FieldKindName::Constant.name(), "angle_rad": angle})
            }
            FieldKind::Rotating { frequency, sense } => {
                json!({"kind": FieldKindName::Rotating.name(),
                "frequency_hz": frequency, "sense": sense.name()})
            }
            FieldKind::Oscillating { angle, frequency } => {
                json!({"kind": FieldKindName::Oscillating.name(),
                "angle_rad": angle, "frequency_hz": frequency})
            }
        };
        let e = &self.environment;
        let b = &self.boundary;
        let f = &self.fluid;
        let v = &self.solver;
        json!({
            "origin": self.origin,
            "sheet": {"length_m": s.length, "width_m": s.width, "thickness_m": s.thickness,
                      "youngs_modulus_pa": s.youngs_modulus, "density_kg_m3": s.density,
                      "area_m2": s.area()},
            "magnetization": {"profile": profile, "magnitude_a_m": self.magnetization.magnitude,
                              "wavelength_m": wavelength},
            "field": {"program": field_kind, "magnitude_t": self.field.magnitude,
                      "steering_t": self.field.steering, "angles": self.field.angles,
                      "ramp_s": self.field.ramp},
            "environment": {"medium": e.medium.name(),
                            "viscosity_m2_s": e.viscosity, "fluid_density_kg_m3": e.fluid_density,
                            "dynamic_viscosity_pa_s": e.dynamic_viscosity(),
                            "surface_tension_n_m": e.surface_tension, "gravity_m_s2": e.gravity,
                            "meniscus": e.meniscus.name()},
            "boundary": {"kind": b.kind.name(), "frame_span_m": b.frame_span,
                         "frame": b.frame.name(),
                         "frame_length_m": b.frame_length, "frame_radius_m": b.frame_radius,
                         "orientation": b.orientation.name()},
            "fluid": {"model": f.model.name(), "drag_normal_pa_s": f.drag_normal,
                      "drag_tangential_pa_s": f.drag_tangential, "effective_radius_m": f.effective_radius,
                      "grid": f.grid.map(|(a, b)| vec![a, b]),
                      "grid_spacing": f.grid_spacing.map(GridSpacing::name), "mesh": f.mesh.as_ref().map(|p| p.display().to_string()),
                      "blob_m": f.blob, "geometry_tolerance": f.geometry_tolerance,
                      "trailing_edge": f.trailing_edge.name(),
                      "leading_edge_suction": f.leading_edge_suction,
                      "steady_drag": f.steady_drag.name(),
                      "surface": f.surface.name(),
                      "band_hz": f.band.map(|(a, b)| vec![a, b])},
            "solver": {"elements": v.elements, "rtol": v.rtol, "atol": v.atol, "periods": v.periods,
                       "frames_per_period": v.frames_per_period,
                       "statics_method": v.statics_method.name(),
                       "step_size": v.step_size, "tolerance": v.tolerance,
                       "large_deflection": v.large_deflection, "inertia": v.inertia,
                       "max_order": v.max_order, "method": v.method.name(),
                       "extrapolate_period_map": v.extrapolate_period_map,
                       "warm_start": v.warm_start,
                       "start_up_periods": v.start_up_periods},
            "output": {"file": self.output.file.as_ref().map(|p| p.display().to_string())},
            "ignored_keys": self.ignored_keys,
        })
    }

    /// The field directions of a statics sweep, rad: `angles` directions over one turn, starting
    /// at the constant field's angle (or 0), turning with the field's sense.
    pub fn statics_directions(&self) -> Vec<f64> {
        let n = self.field.angles.max(1);
        let (start, sign) = match self.field.kind {
            FieldKind::Constant { angle } => (angle, 1.0),
            FieldKind::Rotating { sense, .. } => (0.0, sense.sign()),
            FieldKind::Oscillating { angle, .. } => (angle, 1.0),
        };
        (0..n)
            .map(|k| start + sign * 2.0 * std::f64::consts::PI * k as f64 / n as f64)
            .collect()
    }
}
