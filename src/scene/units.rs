//! Quantities with units, as scene files write them ("4.59 mm", "9 mT", "1 cSt") or as plain SI
//! numbers. Every quantity is converted to SI on parsing; the unit must match the expected
//! [`Dimension`].

/// What a quantity measures (decides which unit symbols are accepted).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    Length,
    /// Pa (Young's modulus, pressure).
    Stress,
    /// A/m.
    Magnetization,
    /// T (magnetic flux density).
    FluxDensity,
    /// Hz.
    Frequency,
    /// m^2/s.
    KinematicViscosity,
    /// Pa*s.
    DynamicViscosity,
    /// rad.
    Angle,
    /// N/m.
    SurfaceTension,
    /// kg/m^3.
    Density,
    /// m/s^2.
    Acceleration,
    /// s.
    Time,
    /// N/m^2 per unit speed: drag per length per speed, Pa*s.
    DragCoefficient,
    /// No unit.
    Dimensionless,
}

impl Dimension {
    /// What a quantity of this dimension is, in words, with an example value: "a magnetic flux
    /// density such as \"10 mT\"" (error messages).
    pub fn description(self) -> &'static str {
        match self {
            Dimension::Length => "a length such as \"4.59 mm\"",
            Dimension::Stress => "a stress or modulus such as \"0.165 MPa\"",
            Dimension::Magnetization => "a magnetization such as \"45 kA/m\"",
            Dimension::FluxDensity => "a magnetic flux density such as \"10 mT\"",
            Dimension::Frequency => "a frequency such as \"40 Hz\"",
            Dimension::KinematicViscosity => "a kinematic viscosity such as \"1 cSt\"",
            Dimension::DynamicViscosity => "a dynamic viscosity such as \"1 mPa*s\"",
            Dimension::Angle => "an angle such as \"36 deg\"",
            Dimension::SurfaceTension => "a surface tension such as \"72 mN/m\"",
            Dimension::Density => "a density such as \"1000 kg/m^3\"",
            Dimension::Acceleration => "an acceleration such as \"9.8 m/s^2\"",
            Dimension::Time => "a time such as \"2 ms\"",
            Dimension::DragCoefficient => {
                "a drag coefficient per length (a viscosity) such as \"1 mPa*s\""
            }
            Dimension::Dimensionless => "a plain number (no unit)",
        }
    }

    /// The dimensions that have unit symbols of their own (every one but the drag coefficient,
    /// which shares Pa*s with the dynamic viscosity, and the dimensionless).
    pub const WITH_UNITS: [Dimension; 12] = [
        Dimension::Length,
        Dimension::Stress,
        Dimension::Magnetization,
        Dimension::FluxDensity,
        Dimension::Frequency,
        Dimension::KinematicViscosity,
        Dimension::DynamicViscosity,
        Dimension::Angle,
        Dimension::SurfaceTension,
        Dimension::Density,
        Dimension::Acceleration,
        Dimension::Time,
    ];

    /// The SI unit symbol.
    pub fn si_symbol(self) -> &'static str {
        match self {
            Dimension::Length => "m",
            Dimension::Stress => "Pa",
            Dimension::Magnetization => "A/m",
            Dimension::FluxDensity => "T",
            Dimension::Frequency => "Hz",
            Dimension::KinematicViscosity => "m^2/s",
            Dimension::DynamicViscosity | Dimension::DragCoefficient => "Pa*s",
            Dimension::Angle => "rad",
            Dimension::SurfaceTension => "N/m",
            Dimension::Density => "kg/m^3",
            Dimension::Acceleration => "m/s^2",
            Dimension::Time => "s",
            Dimension::Dimensionless => "",
        }
    }

    /// The accepted unit symbols, SI first.
    pub fn unit_symbols(self) -> impl Iterator<Item = &'static str> {
        self.units().iter().map(|(u, _)| *u)
    }

    /// Accepted unit symbols and their factor to SI.
    fn units(self) -> &'static [(&'static str, f64)] {
        match self {
            Dimension::Length => &[
                ("m", 1.0),
                ("cm", 1e-2),
                ("mm", 1e-3),
                ("um", 1e-6),
                ("µm", 1e-6),
                ("μm", 1e-6),
                ("nm", 1e-9),
            ],
            Dimension::Stress => &[
                ("Pa", 1.0),
                ("kPa", 1e3),
                ("MPa", 1e6),
                ("GPa", 1e9),
                ("N/m^2", 1.0),
            ],
            Dimension::Magnetization => &[("A/m", 1.0), ("kA/m", 1e3), ("MA/m", 1e6)],
            Dimension::FluxDensity => &[
                ("T", 1.0),
                ("mT", 1e-3),
                ("uT", 1e-6),
                ("µT", 1e-6),
                ("μT", 1e-6),
                ("G", 1e-4),
            ],
            Dimension::Frequency => &[("Hz", 1.0), ("kHz", 1e3), ("1/s", 1.0)],
            Dimension::KinematicViscosity => &[
                ("m^2/s", 1.0),
                ("mm^2/s", 1e-6),
                ("cSt", 1e-6),
                ("St", 1e-4),
            ],
            Dimension::DynamicViscosity | Dimension::DragCoefficient => &[
                ("Pa*s", 1.0),
                ("Pa s", 1.0),
                ("mPa*s", 1e-3),
                ("mPa s", 1e-3),
                ("cP", 1e-3),
                ("P", 0.1),
            ],
            Dimension::Angle => &[("rad", 1.0), ("deg", std::f64::consts::PI / 180.0)],
            Dimension::SurfaceTension => &[("N/m", 1.0), ("mN/m", 1e-3)],
            Dimension::Density => &[("kg/m^3", 1.0), ("g/cm^3", 1e3), ("g/ml", 1e3)],
            Dimension::Acceleration => &[("m/s^2", 1.0)],
            Dimension::Time => &[("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("min", 60.0)],
            Dimension::Dimensionless => &[],
        }
    }
}

/// Why a quantity could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    #[error("`{text}` is not a number followed by a unit")]
    NotAQuantity { text: String },
    #[error(
        "unit `{unit}` is not a unit of {} (use one of: {accepted})",
        dimension.description()
    )]
    WrongUnit {
        unit: String,
        dimension: Dimension,
        accepted: String,
    },
    #[error("`{text}` is not finite")]
    NotFinite { text: String },
}

/// Parses "4.59 mm" (or "4.59mm", or "4.59" meaning SI) into SI units.
pub fn parse_quantity(text: &str, dimension: Dimension) -> Result<f64, UnitError> {
    let t = text.trim();
    // Longest numeric prefix that parses as f64.
    let split = (1..=t.len())
        .rev()
        .filter(|&i| t.is_char_boundary(i))
        .find(|&i| t[..i].trim_end().parse::<f64>().is_ok());
    let Some(i) = split else {
        return Err(UnitError::NotAQuantity { text: t.into() });
    };
    let value: f64 = t[..i].trim_end().parse().expect("checked above");
    let unit = t[i..].trim();
    let factor = if unit.is_empty() {
        1.0
    } else {
        match dimension.units().iter().find(|(u, _)| *u == unit) {
            Some((_, f)) => *f,
            None => {
                let accepted: Vec<&str> = dimension.units().iter().map(|(u, _)| *u).collect();
                return Err(UnitError::WrongUnit {
                    unit: unit.into(),
                    dimension,
                    accepted: if accepted.is_empty() {
                        "no unit".into()
                    } else {
                        accepted.join(", ")
                    },
                });
            }
        }
    };
    let si = value * factor;
    if !si.is_finite() {
        return Err(UnitError::NotFinite { text: t.into() });
    }
    Ok(si)
}

/// A scene value read as a quantity of `dimension`: a TOML number is SI, a TOML string goes
/// through [`parse_quantity`]. `None` when the value is neither (the caller names what it
/// expected); a number is returned as written, finite or not, for the caller's bound checks.
/// Every reader of a quantity in a scene (keys, bands, lists, points, the experiment tables)
/// calls this.
pub fn value_quantity(value: &toml::Value, dimension: Dimension) -> Option<Result<f64, UnitError>> {
    match value {
        toml::Value::Integer(i) => Some(Ok(*i as f64)),
        toml::Value::Float(f) => Some(Ok(*f)),
        toml::Value::String(s) => Some(parse_quantity(s, dimension)),
        _ => None,
    }
}

/// `x` to 12 significant digits in its shortest form: plain between 1e-6 and 1e9 (`0.009`, not
/// `0.009000000000000001`), with an exponent outside (`1e-300`, where f64's `Display` would
/// write 300 digits).
pub fn number_text(x: f64) -> String {
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    if rounded != 0.0 && rounded.is_finite() && !(1e-6..1e9).contains(&rounded.abs()) {
        format!("{rounded:e}")
    } else {
        format!("{rounded}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn numbers_print_short_at_any_magnitude() {
        assert_eq!(number_text(0.009000000000000001), "0.009");
        assert_eq!(number_text(3e-5), "0.00003");
        assert_eq!(number_text(1e-300), "1e-300");
        assert_eq!(number_text(-1e300), "-1e300");
        assert_eq!(number_text(2.5e9), "2.5e9");
        assert_eq!(number_text(0.0), "0");
        assert_eq!(number_text(f64::NAN), "NaN");
    }

    #[test]
    fn seed_quantities_convert_to_si() {
        assert_relative_eq!(
            parse_quantity("4.59 mm", Dimension::Length).unwrap(),
            4.59e-3
        );
        assert_relative_eq!(
            parse_quantity("9 mT", Dimension::FluxDensity).unwrap(),
            9e-3
        );
        assert_relative_eq!(
            parse_quantity("1 cSt", Dimension::KinematicViscosity).unwrap(),
            1e-6
        );
        assert_relative_eq!(
            parse_quantity("45 kA/m", Dimension::Magnetization).unwrap(),
            45e3
        );
        assert_relative_eq!(
            parse_quantity("0.165 MPa", Dimension::Stress).unwrap(),
            0.165e6
        );
        assert_relative_eq!(
            parse_quantity("36 deg", Dimension::Angle).unwrap(),
            36f64.to_radians()
        );
        assert_relative_eq!(
            parse_quantity("1e-3 Pa*s", Dimension::DynamicViscosity).unwrap(),
            1e-3
        );
        assert_relative_eq!(
            parse_quantity("1000 kg/m^3", Dimension::Density).unwrap(),
            1000.0
        );
        assert_relative_eq!(
            parse_quantity("9.8 m/s^2", Dimension::Acceleration).unwrap(),
            9.8
        );
        assert_relative_eq!(parse_quantity("2.5", Dimension::Length).unwrap(), 2.5);
        assert_relative_eq!(parse_quantity("40Hz", Dimension::Frequency).unwrap(), 40.0);
    }

    #[test]
    fn wrong_units_and_garbage_are_refused() {
        assert!(matches!(
            parse_quantity("9 mm", Dimension::FluxDensity),
            Err(UnitError::WrongUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("mm", Dimension::Length),
            Err(UnitError::NotAQuantity { .. })
        ));
        assert!(matches!(
            parse_quantity("NaN mm", Dimension::Length),
            Err(UnitError::NotFinite { .. })
        ));
    }
}
