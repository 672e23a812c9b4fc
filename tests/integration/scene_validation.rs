//! Bad scenes are refused with a message naming the key and the file.
use magsheet::scene::{Scene, SceneError, BUILTIN_DEFAULT};

fn refuse(text: &str) -> (SceneError, String) {
    let e = Scene::from_toml_str(text, "bad_scene.toml").expect_err("scene must be refused");
    let msg = e.to_string();
    assert!(
        msg.contains("bad_scene.toml"),
        "message names the file: {msg}"
    );
    (e, msg)
}

#[test]
fn unknown_key_is_refused() {
    let (e, msg) = refuse(&BUILTIN_DEFAULT.replace("[sheet]", "[sheet]\nlenght = \"1 mm\""));
    assert!(matches!(e, SceneError::UnknownKey { .. }));
    assert!(msg.contains("sheet.lenght"), "{msg}");
    let (e, _) = refuse(&format!("{BUILTIN_DEFAULT}\n[physics]\nx = 1\n"));
    assert!(matches!(e, SceneError::UnknownKey { .. }));
}

#[test]
fn missing_required_key_is_refused() {
    let (e, msg) = refuse(&BUILTIN_DEFAULT.replace("youngs_modulus = \"0.165 MPa\"", ""));
    assert!(matches!(e, SceneError::MissingKey { .. }));
    assert!(msg.contains("sheet.youngs_modulus"), "{msg}");
    let (_, msg) = refuse(&BUILTIN_DEFAULT.replace("frequency = \"40 Hz\"", ""));
    assert!(msg.contains("field.frequency"), "{msg}");
}

#[test]
fn bad_unit_is_refused() {
    let (e, msg) = refuse(&BUILTIN_DEFAULT.replace("\"9 mT\"", "\"9 mm\""));
    assert!(matches!(e, SceneError::BadUnit { .. }));
    assert!(
        msg.contains("field.magnitude") && msg.contains("mm"),
        "{msg}"
    );
}

#[test]
fn unphysical_values_are_refused() {
    let (e, msg) = refuse(&BUILTIN_DEFAULT.replace("\"4.59 mm\"", "\"-4.59 mm\""));
    assert!(matches!(e, SceneError::BadValue { .. }));
    assert!(msg.contains("sheet.length"), "{msg}");
    let (_, msg) = refuse(&BUILTIN_DEFAULT.replace("\"0.165 MPa\"", "0"));
    assert!(msg.contains("sheet.youngs_modulus"), "{msg}");
    let (_, msg) = refuse(&BUILTIN_DEFAULT.replace("\"1.31 mm\"", "nan"));
    assert!(msg.contains("sheet.width"), "{msg}");
    let (_, msg) = refuse(&BUILTIN_DEFAULT.replace("\"1.31 mm\"", "\"NaN mm\""));
    assert!(msg.contains("sheet.width"), "{msg}");
    let (_, msg) = refuse(&BUILTIN_DEFAULT.replace("kind = \"free\"", "kind = \"glued\""));
    assert!(msg.contains("boundary.kind"), "{msg}");
    let (_, msg) = refuse(&BUILTIN_DEFAULT.replace(
        "kind = \"free\"",
        "kind = \"pinned\"\nframe_span = \"5 mm\"",
    ));
    assert!(msg.contains("boundary.frame_span"), "{msg}");
}

#[test]
fn file_errors_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("broken.toml");
    std::fs::write(&p, "[sheet\nlength = 1").unwrap();
    let msg = Scene::from_file(&p).unwrap_err().to_string();
    assert!(msg.contains("broken.toml"), "{msg}");
    let msg = Scene::from_file(&dir.path().join("absent.toml"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("absent.toml"), "{msg}");
}

#[test]
fn example_scenes_parse_with_seed_values() {
    let root = env!("CARGO_MANIFEST_DIR");
    for f in [
        "floating_table1",
        "fig7",
        "submerged_fig10",
        "underwater_fig11",
    ] {
        let s = Scene::from_file(&std::path::Path::new(root).join(format!("scenes/{f}.toml")))
            .unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_eq!(s.magnetization.magnitude, 45e3, "{f}");
        assert!((s.sheet.youngs_modulus - 0.165e6).abs() < 1e-6, "{f}");
    }
    let f7 = Scene::from_file(&std::path::Path::new(root).join("scenes/fig7.toml")).unwrap();
    let dirs: Vec<f64> = f7
        .statics_directions()
        .iter()
        .map(|a| a.to_degrees())
        .collect();
    assert_eq!(dirs.len(), 8);
    assert!((dirs[7] - 315.0).abs() < 1e-9);
}

/// `[fluid] grid_spacing`: "uniform" and "cosine" are read, anything else is refused naming the
/// key and the allowed values, and it is refused together with a mesh file (whose nodes fix the
/// spacing).
#[test]
fn grid_spacing_is_validated() {
    use magsheet::mesh::GridSpacing;
    let with = |extra: &str| {
        BUILTIN_DEFAULT.replace(
            "model = \"unsteady\"",
            &format!("model = \"stokeslet\"\ngrid = \"24x6\"\n{extra}"),
        )
    };
    let s = Scene::from_toml_str(&with("grid_spacing = \"cosine\""), "ok.toml").unwrap();
    assert_eq!(s.fluid.grid_spacing, Some(GridSpacing::Cosine));
    let s = Scene::from_toml_str(&with(""), "ok.toml").unwrap();
    assert_eq!(s.fluid.grid_spacing, None);
    let (e, msg) = refuse(&with("grid_spacing = \"chebyshev\""));
    assert!(matches!(e, SceneError::BadValue { .. }));
    assert!(
        msg.contains("fluid.grid_spacing") && msg.contains("uniform, cosine"),
        "{msg}"
    );
    let (_, msg) = refuse(&with(
        "grid_spacing = \"cosine\"\nmesh = \"meshes/floating_48x12.msh\"",
    ));
    assert!(
        msg.contains("fluid.grid_spacing") && msg.contains("mesh"),
        "{msg}"
    );
}

/// Misspelled keys, sections and values are refused with the nearest spelling.
#[test]
fn typos_get_a_did_you_mean() {
    let (_, msg) = refuse(&BUILTIN_DEFAULT.replace("[sheet]", "[sheet]\nlenght = \"1 mm\""));
    assert!(msg.contains("did you mean `sheet.length`?"), "{msg}");
    let (_, msg) = refuse(&BUILTIN_DEFAULT.replace("[fluid]", "[fluid]\nviscosity = \"1 cSt\""));
    assert!(
        msg.contains("did you mean `environment.viscosity`?"),
        "{msg}"
    );
    let (_, msg) = refuse(&BUILTIN_DEFAULT.replace("[boundary]", "[boundry]"));
    assert!(msg.contains("did you mean `[boundary]`?"), "{msg}");
    let (_, msg) = refuse(&BUILTIN_DEFAULT.replace("\"on-water\"", "\"on water\""));
    assert!(msg.contains("did you mean \"on-water\"?"), "{msg}");
    // Nothing close: no suggestion.
    let (_, msg) = refuse(&format!("{BUILTIN_DEFAULT}\n[physics]\nx = 1\n"));
    assert!(!msg.contains("did you mean"), "{msg}");
}

/// A plain number far outside its key's plausible range is read (SI) with a warning naming the
/// key, the value and the unit it was probably meant in; unit strings and the shipped values
/// give none.
#[test]
fn implausible_plain_numbers_warn() {
    let s = Scene::from_toml_str(BUILTIN_DEFAULT, "ok.toml").unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    for (old, new, key, hint) in [
        ("\"9 mT\"", "9", "field.magnitude", "\"9 mT\""),
        ("\"4.59 mm\"", "4.59", "sheet.length", "\"4.59 mm\""),
        (
            "\"0.165 MPa\"",
            "0.165",
            "sheet.youngs_modulus",
            "\"0.165 MPa\"",
        ),
        ("\"0.106 mm\"", "106", "sheet.thickness", "\"106 um\""),
        (
            "\"45 kA/m\"",
            "45",
            "magnetization.magnitude",
            "\"45 kA/m\"",
        ),
    ] {
        let s = Scene::from_toml_str(&BUILTIN_DEFAULT.replace(old, new), "w.toml").unwrap();
        assert_eq!(s.warnings.len(), 1, "{key}: {:?}", s.warnings);
        let w = &s.warnings[0];
        assert!(
            w.contains(key) && w.contains(new) && w.contains(hint),
            "{w}"
        );
    }
    // The same numbers in SI are plausible: no warning.
    let si = BUILTIN_DEFAULT
        .replace("\"9 mT\"", "0.009")
        .replace("\"4.59 mm\"", "4.59e-3")
        .replace("\"0.165 MPa\"", "165000");
    let s = Scene::from_toml_str(&si, "si.toml").unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

/// The unsteady fluid's `trailing_edge` and `band`, documented in the README, are accepted (the
/// old key list refused them) and listed as unused by other fluid models.
#[test]
fn unsteady_fluid_keys_are_accepted() {
    // The default carries the unsteady fluid: switched to RFT, its density is unused too.
    let text = BUILTIN_DEFAULT.replace(
        "model = \"unsteady\"",
        "model = \"rft\"\ntrailing_edge = \"start\"\nband = [\"10 Hz\", \"800 Hz\"]",
    );
    let s = Scene::from_toml_str(&text, "t.toml").unwrap();
    assert_eq!(s.fluid.band, Some((10.0, 800.0)));
    assert_eq!(
        s.ignored_keys,
        vec![
            "sheet.density".to_string(),
            "fluid.trailing_edge".to_string(),
            "fluid.band".to_string()
        ]
    );
    // Unsteady (as shipped), the same keys are used.
    let text = BUILTIN_DEFAULT.replace(
        "model = \"unsteady\"",
        "model = \"unsteady\"\ntrailing_edge = \"start\"\nband = [\"10 Hz\", \"800 Hz\"]",
    );
    let s = Scene::from_toml_str(&text, "t.toml").unwrap();
    assert!(s.ignored_keys.is_empty(), "{:?}", s.ignored_keys);
}

/// The main job (`magsheet` without a scene) is the shipped floating Table 1 scene: the same
/// sheet, field, liquid, fluid model (unsteady, with the sheet's density), boundary and solver.
#[test]
fn the_builtin_default_is_the_shipped_floating_scene() {
    use magsheet::scene::FluidModel;
    let builtin = Scene::builtin_default();
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/run_floating_table1.toml");
    let shipped = Scene::from_file(&path).unwrap();
    assert_eq!(builtin.fluid.model, FluidModel::Unsteady);
    assert_eq!(builtin.sheet, shipped.sheet);
    assert_eq!(builtin.magnetization, shipped.magnetization);
    assert_eq!(builtin.field, shipped.field);
    assert_eq!(builtin.environment, shipped.environment);
    assert_eq!(builtin.boundary, shipped.boundary);
    assert_eq!(builtin.fluid, shipped.fluid);
    assert_eq!(builtin.solver, shipped.solver);
    assert!(builtin.ignored_keys.is_empty() && builtin.warnings.is_empty());
}

/// `[fluid] poles_per_decade` defaults to 3, and 0 or more than 12 is refused naming the key.
#[test]
fn poles_per_decade_is_validated() {
    let s = Scene::from_toml_str(BUILTIN_DEFAULT, "t.toml").unwrap();
    assert_eq!(s.fluid.poles_per_decade, 3);
    let with = |n: &str| {
        BUILTIN_DEFAULT.replace(
            "model = \"unsteady\"",
            &format!("model = \"unsteady\"\npoles_per_decade = {n}"),
        )
    };
    let s = Scene::from_toml_str(&with("6"), "t.toml").unwrap();
    assert_eq!(s.fluid.poles_per_decade, 6);
    for bad in ["0", "13", "2.5"] {
        let (e, msg) = refuse(&with(bad));
        assert_eq!(e.key(), Some("fluid.poles_per_decade"), "{bad}: {msg}");
        assert!(msg.contains("bad_scene.toml"), "{msg}");
    }
}
