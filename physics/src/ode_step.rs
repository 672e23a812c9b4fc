//! The classical fourth-order Runge-Kutta step, the one explicit ODE step of the laws and
//! studies (the meniscus shooting, the heading law, the path follower between camera frames).
//!
//! For the autonomous system y' = f(y), one step of size h:
//! k1 = f(y), k2 = f(y + h k1 / 2), k3 = f(y + h k2 / 2), k4 = f(y + h k3),
//! y(h) = y + h (k1 + 2 k2 + 2 k3 + k4) / 6, with a local error O(h^5) and a global one O(h^4).

/// One RK4 step of size `h` of y' = f(y) from `y` (see the module doc).
pub fn rk4_step<const N: usize>(
    f: impl Fn(&[f64; N]) -> [f64; N],
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let shifted = |k: &[f64; N], c: f64| -> [f64; N] { std::array::from_fn(|i| y[i] + c * k[i]) };
    let k1 = f(y);
    let k2 = f(&shifted(&k1, 0.5 * h));
    let k3 = f(&shifted(&k2, 0.5 * h));
    let k4 = f(&shifted(&k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fourth_order_on_the_harmonic_oscillator() {
        // y = (cos t, -sin t) for y'' = -y: the error at t = 1 falls 16 times per halving.
        let error = |steps: usize| {
            let h = 1.0 / steps as f64;
            let mut y = [1.0, 0.0];
            for _ in 0..steps {
                y = rk4_step(|y| [y[1], -y[0]], &y, h);
            }
            (y[0] - 1f64.cos()).hypot(y[1] + 1f64.sin())
        };
        let order = (error(10) / error(20)).log2();
        assert!((order - 4.0).abs() < 0.1, "observed order {order}");
    }
}
