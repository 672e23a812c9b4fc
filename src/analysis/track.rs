//! The path-following study's records ([`crate::study::track`], `magsheet track`, seed
//! Fig. 9): the speed and steering table U(B_a), K(B_a) its dynamics runs give, read by linear
//! interpolation in B_a, and the followed track with its deviation from the path.
use crate::physics::yaw::HeadingModel;

/// One row of the speed table: a dynamics run at actuation amplitude `field`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedPoint {
    /// B_a, T.
    pub field: f64,
    /// U, m/s, along the sheet's axis (signed).
    pub speed: f64,
    /// K = <m_x B_x>, N m.
    pub stiffness: f64,
    /// Shape repeat error of the last period of the run.
    pub shape_error: f64,
    /// Wall time of the run, s.
    pub wall_s: f64,
}

/// U(B_a) and K(B_a) at the scene's frequency and steering field, and the yaw drag D.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedTable {
    pub points: Vec<SpeedPoint>,
    /// D, N m s.
    pub drag: f64,
}

impl SpeedTable {
    /// (U, K) at amplitude `b`, linear between the table's amplitudes (clamped at its ends).
    pub fn at(&self, b: f64) -> (f64, f64) {
        let p = &self.points;
        if b <= p[0].field || p.len() == 1 {
            return (p[0].speed, p[0].stiffness);
        }
        for w in p.windows(2) {
            if b <= w[1].field {
                let t = (b - w[0].field) / (w[1].field - w[0].field);
                return (
                    w[0].speed + t * (w[1].speed - w[0].speed),
                    w[0].stiffness + t * (w[1].stiffness - w[0].stiffness),
                );
            }
        }
        let l = p[p.len() - 1];
        (l.speed, l.stiffness)
    }

    /// The heading model at amplitude `b`.
    pub fn heading(&self, b: f64) -> HeadingModel {
        HeadingModel {
            stiffness: self.at(b).1,
            drag: self.drag,
        }
    }
}

/// A simulated path following.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Camera reading times, s, and the true state at each.
    pub time: Vec<f64>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub heading: Vec<f64>,
    /// |U| at the amplitude set at that reading, m/s.
    pub speed: Vec<f64>,
    /// Distance from the path, m.
    pub deviation: Vec<f64>,
    /// Time at which each segment was begun, s (first: 0).
    pub segment_start: Vec<f64>,
    pub completed: bool,
    /// Why the simulation stopped short ("" when completed).
    pub stopped_because: String,
}

impl Track {
    /// Appends the state at camera reading `t`.
    pub fn record(&mut self, t: f64, p: [f64; 2], psi: f64, speed: f64, deviation: f64) {
        self.time.push(t);
        self.x.push(p[0]);
        self.y.push(p[1]);
        self.heading.push(psi);
        self.speed.push(speed);
        self.deviation.push(deviation);
    }

    pub fn max_deviation(&self) -> f64 {
        self.deviation.iter().copied().fold(0.0, f64::max)
    }
    pub fn mean_deviation(&self) -> f64 {
        self.deviation.iter().sum::<f64>() / self.deviation.len().max(1) as f64
    }
}
