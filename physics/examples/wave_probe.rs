//! One finite-width correction point on a chosen sheet: `wave_probe KAPPA RE_W L_OVER_W NL NW`.
//! A sixth argument `cosine` clusters the cells across at the long sides.
use physics::fluid::finite_width::compute_correction_on;
use physics::surface_mesh::GridSpacing;
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let a: Vec<f64> = args[..5].iter().map(|s| s.parse().unwrap()).collect();
    let across = if args.get(5).map(String::as_str) == Some("cosine") {
        GridSpacing::Cosine
    } else {
        GridSpacing::Uniform
    };
    let t = std::time::Instant::now();
    let (d, m, n) =
        compute_correction_on(a[0], a[1], (a[2], a[3] as usize, a[4] as usize), across).unwrap();
    println!(
        "kappa {} Re_w {} L/W {} {}x{} {across:?}: damping {d:.4} added mass {m:.4} ({n} cells, {:.1} s)",
        a[0],
        a[1],
        a[2],
        a[3],
        a[4],
        t.elapsed().as_secs_f64()
    );
}
