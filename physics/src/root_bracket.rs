//! Bisection on a bracket, the one root finder of the laws and studies.
//!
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
}
