//! The bracketing root finders of the laws, studies and solvers: bisection on a predicate
//! ([`bisect`]) and the Illinois variant of regula falsi on values ([`illinois`]).
//!
//! **Bisection.**
//! Given lo and hi with the root x* between them and a predicate `on_lo_side(x)` that is true
//! for x on lo's side of x* and false on hi's side, each step halves the bracket:
//! mid = (lo + hi) / 2 replaces lo when `on_lo_side(mid)`, else hi. After n steps the bracket
//! is |hi - lo| 2^-n wide; the loop also stops when the midpoint no longer differs from an end
//! (the bracket is then one floating-point step wide), so the answer does not depend on n
//! beyond that. The predicate form serves both an increasing and a decreasing function and a
//! sign test that is cheaper than the value (the meniscus shooting).

/// The midpoint of the bracket after at most `max_steps` halvings (see the module doc).
pub fn bisect(
    mut lo: f64,
    mut hi: f64,
    max_steps: usize,
    mut on_lo_side: impl FnMut(f64) -> bool,
) -> f64 {
    for _ in 0..max_steps {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if on_lo_side(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The root of `f` in the bracket [a, b] (f(a) = `fa` and f(b) = `fb` of opposite signs) by the
/// Illinois variant of regula falsi (Dowell and Jarratt 1971): the secant of the bracket's ends
/// gives the next point c, which replaces the end of its own sign; when the same end is kept
/// twice in a row its stored value is halved, so that the kept end moves too and the
/// convergence is superlinear (order about 1.44) instead of regula falsi's linear one. It
/// stops when the bracket is narrower than `tolerance` or f(c) = 0, and returns c; after
/// `max_steps` secant steps it returns the bracket's midpoint. For a costly f (the rod's
/// period-mean load) where [`bisect`] would need a step per halving.
pub fn illinois(
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    tolerance: f64,
    max_steps: usize,
    mut f: impl FnMut(f64) -> f64,
) -> f64 {
    let mut side = 0;
    for _ in 0..max_steps {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c);
        if (b - a).abs() < tolerance || fc == 0.0 {
            return c;
        }
        if fc.signum() == fb.signum() {
            (b, fb) = (c, fc);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            (a, fa) = (c, fc);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_square_root_of_two_from_either_side() {
        let up = bisect(0.0, 2.0, 200, |x| x * x < 2.0);
        assert!((up - 2f64.sqrt()).abs() <= 2.0 * f64::EPSILON);
        // A decreasing function: lo's side is where it is positive.
        let down = bisect(0.0, 2.0, 200, |x| 2.0 - x * x > 0.0);
        assert_eq!(up, down);
        // A reversed bracket (lo > hi) works the same.
        let rev = bisect(2.0, 0.0, 200, |x| x * x > 2.0);
        assert!((rev - 2f64.sqrt()).abs() <= 2.0 * f64::EPSILON);
    }

    #[test]
    fn the_bracket_width_halves_each_step() {
        // Ten steps from [0, 1] on x* = 1/3: |answer - x*| <= 2^-11.
        let x = bisect(0.0, 1.0, 10, |x| x < 1.0 / 3.0);
        assert!((x - 1.0 / 3.0).abs() <= 0.5f64.powi(11));
        assert!(
            (x - 1.0 / 3.0).abs() > 0.5f64.powi(30),
            "stopped after 10 steps"
        );
    }

    #[test]
    fn illinois_converges_superlinearly_where_regula_falsi_stalls() {
        // x^10 - 0.5 on [0, 1.3]: plain regula falsi keeps the end 1.3 for ever and creeps;
        // Illinois reaches 1e-12 in a few dozen evaluations.
        let root = 0.5f64.powf(0.1);
        let mut calls = 0;
        let f = |x: f64| x.powi(10) - 0.5;
        let x = illinois((0.0, f(0.0)), (1.3, f(1.3)), 1e-12, 100, |x| {
            calls += 1;
            f(x)
        });
        assert!((x - root).abs() < 1e-10, "{x} against {root}");
        assert!(calls < 40, "{calls} evaluations");
        // A root at an end's neighbour and a decreasing function.
        let y = illinois((0.0, 2.0), (2.0, -2.0), 1e-14, 100, |x| 2.0 - x * x);
        assert!((y - 2f64.sqrt()).abs() < 1e-12);
    }
}
