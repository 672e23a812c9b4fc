//! Work-precision per fluid model: a model the dynamics cannot run, or one the scene format does
//! not know, is a typed error naming it before any run starts (no panic, nothing computed).
use magsheet::scene::{FluidModel, Scene};
use magsheet::study::convergence::{with_fluid_model, work_precision, ConvergenceError};

fn floating() -> Scene {
    Scene::from_file(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/run_floating_table1.toml"
    )))
    .unwrap()
}

#[test]
fn unavailable_and_unknown_fluid_models_are_errors_before_any_run() {
    let scene = floating();
    // "none" (no fluid) can never drive a dynamics run; it comes after "rft" in the list, so an
    // eager implementation would have run the rft study first (seconds) — this returns at once.
    let start = std::time::Instant::now();
    let e = work_precision(&scene, &["rft".into(), "none".into()], 1.0, &|| false).unwrap_err();
    assert!(matches!(e, ConvergenceError::Setup(_)), "{e:?}");
    assert!(e.to_string().contains("none"), "{e}");
    assert!(start.elapsed().as_secs_f64() < 5.0);
    let e = work_precision(&scene, &["bogus".into()], 1.0, &|| false).unwrap_err();
    let mut chain = e.to_string();
    let mut src = std::error::Error::source(&e);
    while let Some(c) = src {
        chain.push_str(&c.to_string());
        src = c.source();
    }
    assert!(chain.contains("fluid.model"), "{chain}");
}

#[test]
fn the_fluid_model_is_set_through_the_scene_key() {
    let scene = floating();
    let s = with_fluid_model(&scene, "sbt").unwrap();
    assert_eq!(s.fluid.model, FluidModel::Sbt);
    // Everything else is the scene's own.
    assert_eq!(s.sheet, scene.sheet);
    assert_eq!(s.solver, scene.solver);
}
