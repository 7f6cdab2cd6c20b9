//! The heading and speed autopilot of fish.fmu, as pure safe Rust (no FMI
//! types). It is the control law of `python/fishtools/autopilot.py`, the
//! same guidance, gains and anti-windup, run inside an FMU:
//!
//! - Guidance: aim at the current waypoint, psi_d = atan2(y_w - y, x_w - x)
//!   (NED: x north, y east, yaw psi clockwise from north); a waypoint counts
//!   as reached inside `radius` of the head's origin, then the next one is
//!   the target.
//! - Heading: `tail_offset = sat(K_psi e - K_r r_f, +-offset_max)`, e the
//!   heading error wrapped to [-pi, pi), r_f the mean yaw rate over the last
//!   tail-beat period. A positive tail_offset turns the fish toward positive
//!   yaw (fish.fmu's convention).
//! - Speed: `tbf = sat(U_d / stride + K_u (U_d - U_f) + K_i int (U_d - U_f) dt,
//!   (tbf_min, tbf_max))`, U_f the head's progress over the last tail-beat
//!   period divided by its duration. The integral runs only within `band`
//!   of the set point and not while tbf is saturated in the error's
//!   direction (conditional integration against wind-up).
//!
//! Why the means over one tail-beat period: the head yaws and sways at the
//! beat frequency, which the controller must not chase. The samples of that
//! period are kept in a ring buffer of fixed capacity, allocated once.

use std::collections::VecDeque;
use std::f64::consts::PI;

/// The most waypoints a route holds (FMI 2.0 has no arrays: each is a pair
/// of parameters).
pub const MAX_WAYPOINTS: usize = 8;

/// The most samples the tail-beat window keeps; older ones are dropped. At
/// the default 20 ms sampling this is 82 s, far more than the longest
/// window (1 / 0.1 Hz = 10 s).
pub const WINDOW_CAPACITY: usize = 4096;

/// Controller settings; the defaults are those of the Python autopilot,
/// tuned on fish.fmu's defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Control period (s); default 0.1.
    pub period: f64,
    /// tail_offset per rad of heading error (1); default 2.0.
    pub k_psi: f64,
    /// tail_offset per rad/s of mean yaw rate (s); default 0.5.
    pub k_r: f64,
    /// tail_offset limit (rad); default 0.7 (fish.fmu accepts 0.8).
    pub offset_max: f64,
    /// Feed-forward speed per TBF (m); default 0.145: fish.fmu's steady
    /// speed / TBF at 6 V and 0.74 m with the data-sheet servo,
    /// 0.1447 to 0.1453 m from 0.7 to 1.0 Hz (docs/data/sweep_defaults.csv).
    /// It was 0.16 for the former Kp 40 V/rad servo; with 0.16 the
    /// feed-forward under-commands the new fish and a 0.12 m/s leg stays
    /// 9 to 12 % slow until the first waypoint (python/tests/test_system.py).
    pub stride: f64,
    /// TBF per m/s of speed error (1/m); default 4.0.
    pub k_u: f64,
    /// TBF per m of integrated speed error (1/(m s)); default 1.5.
    pub k_i: f64,
    /// Integrate only within this fraction of the set point (1); default 0.1.
    pub band: f64,
    /// Lowest commanded TBF (Hz); default 0.3.
    pub tbf_min: f64,
    /// Highest commanded TBF (Hz); default 1.3, below the speed peak of
    /// fish.fmu at 6 V (about 2.3 Hz with the data-sheet servo, 1.4 Hz
    /// with the former one), beyond which more TBF means less
    /// speed and the loop's sign would flip.
    pub tbf_max: f64,
}

impl Gains {
    /// The Python autopilot's defaults.
    pub const DEFAULT: Gains = Gains {
        period: 0.1,
        k_psi: 2.0,
        k_r: 0.5,
        offset_max: 0.7,
        stride: 0.145,
        k_u: 4.0,
        k_i: 1.5,
        band: 0.1,
        tbf_min: 0.3,
        tbf_max: 1.3,
    };
}

/// The default route: four legs of 3 to 4 m with turns of 90 to 135
/// degrees (the Python autopilot's).
pub const DEFAULT_ROUTE: [(f64, f64); 4] = [(4.0, 0.0), (4.0, 3.0), (1.0, 3.0), (1.0, 0.5)];

/// The angle in [-pi, pi).
pub fn wrap(angle: f64) -> f64 {
    (angle + PI).rem_euclid(2.0 * PI) - PI
}

/// One sample of the fish's pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// North position (m).
    pub x: f64,
    /// East position (m).
    pub y: f64,
    /// Yaw, unwrapped (continuous across +-pi) (rad).
    pub yaw: f64,
}

/// What the autopilot commands, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Tail-beat frequency (Hz).
    pub tbf: f64,
    /// Steering offset of the first joint (rad).
    pub tail_offset: f64,
    /// Heading set point psi_d (rad) (NaN once the route is done).
    pub heading_setpoint: f64,
    /// Mean progress speed over the window U_f (m/s).
    pub mean_speed: f64,
    /// Distance to the current waypoint (m) (0 once the route is done).
    pub distance: f64,
}

/// The autopilot's state between control periods.
#[derive(Debug, Clone, PartialEq)]
pub struct Autopilot {
    /// Settings.
    pub gains: Gains,
    /// Acceptance radius of a waypoint (m).
    pub radius: f64,
    /// The route, (north, east) in m.
    pub route: Vec<(f64, f64)>,
    /// Index of the waypoint aimed at (route.len() once done).
    pub target: usize,
    /// Integral of the speed error (m).
    pub integral: f64,
    /// The last command.
    pub command: Command,
    /// The samples of the last tail-beat period (at most
    /// [`WINDOW_CAPACITY`]).
    pub window: VecDeque<Sample>,
    /// The last raw yaw recorded (rad), to unwrap the next one.
    pub last_raw_yaw: f64,
}

impl Autopilot {
    /// A new autopilot at the start of `route` for the speed set point
    /// `speed` (m/s): it commands the feed-forward TBF (within its limits)
    /// and no steering until its first control period.
    pub fn new(gains: Gains, radius: f64, route: &[(f64, f64)], speed: f64) -> Self {
        let tbf = if speed <= 0.0 {
            gains.tbf_min
        } else {
            gains.tbf_max.min(speed / gains.stride)
        };
        Autopilot {
            gains,
            radius,
            route: route.to_vec(),
            target: 0,
            integral: 0.0,
            command: Command {
                tbf,
                tail_offset: 0.0,
                heading_setpoint: f64::NAN,
                mean_speed: 0.0,
                distance: 0.0,
            },
            window: VecDeque::with_capacity(WINDOW_CAPACITY),
            last_raw_yaw: f64::NAN,
        }
    }

    /// Whether every waypoint has been reached.
    pub fn done(&self) -> bool {
        self.target >= self.route.len()
    }

    /// Records the pose at time `t` (yaw as the fish reports it, wrapped or
    /// not). Never allocates: at capacity the oldest sample is dropped.
    pub fn record(&mut self, t: f64, x: f64, y: f64, yaw: f64) {
        let unwrapped = match self.window.back() {
            Some(last) if self.last_raw_yaw.is_finite() => last.yaw + wrap(yaw - self.last_raw_yaw),
            _ => yaw,
        };
        self.last_raw_yaw = yaw;
        if self.window.len() == WINDOW_CAPACITY {
            self.window.pop_front();
        }
        self.window.push_back(Sample {
            t,
            x,
            y,
            yaw: unwrapped,
        });
    }

    /// One control period, from the samples recorded so far: trims the
    /// window to one tail-beat period of the current TBF, advances the
    /// target past every waypoint within `radius`, and returns the new
    /// command (TBF 0 and no steering once the route is done).
    pub fn update(&mut self, speed_setpoint: f64) -> Command {
        let g = self.gains;
        // Keep one tail-beat period (at least two samples) of the window.
        let window = 1.0 / self.command.tbf.max(0.1);
        while self.window.len() > 2 {
            let newest = self.window[self.window.len() - 1].t;
            if newest - self.window[1].t >= window {
                self.window.pop_front();
            } else {
                break;
            }
        }
        let (Some(first), Some(last)) = (self.window.front(), self.window.back()) else {
            return self.command;
        };
        let (first, last) = (*first, *last);
        let span = last.t - first.t;
        let yaw_mean = self.window.iter().map(|s| s.yaw).sum::<f64>() / self.window.len() as f64;
        let (r_mean, u_mean) = if span > 0.0 {
            (
                (last.yaw - first.yaw) / span,
                (last.x - first.x).hypot(last.y - first.y) / span,
            )
        } else {
            (0.0, 0.0)
        };
        while let Some(&(xw, yw)) = self.route.get(self.target) {
            if (xw - last.x).hypot(yw - last.y) > self.radius {
                break;
            }
            self.target += 1;
        }
        let Some(&(xw, yw)) = self.route.get(self.target) else {
            self.command = Command {
                tbf: 0.0,
                tail_offset: 0.0,
                heading_setpoint: f64::NAN,
                mean_speed: u_mean,
                distance: 0.0,
            };
            return self.command;
        };
        let heading_setpoint = (yw - last.y).atan2(xw - last.x);
        let e = wrap(heading_setpoint - yaw_mean);
        let tail_offset = (g.k_psi * e - g.k_r * r_mean).clamp(-g.offset_max, g.offset_max);
        let err = speed_setpoint - u_mean;
        let raw = speed_setpoint / g.stride + g.k_u * err + g.k_i * self.integral;
        let tbf = raw.clamp(g.tbf_min, g.tbf_max);
        // Conditional integration (anti-windup): only near the set point,
        // and not while saturated in the direction of the error.
        let near = err.abs() < g.band * speed_setpoint;
        if near && (tbf == raw || (raw > g.tbf_max && err < 0.0) || (raw < g.tbf_min && err > 0.0))
        {
            self.integral += err * g.period;
        }
        self.command = Command {
            tbf,
            tail_offset,
            heading_setpoint,
            mean_speed: u_mean,
            distance: (xw - last.x).hypot(yw - last.y),
        };
        self.command
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn pilot() -> Autopilot {
        Autopilot::new(Gains::DEFAULT, 0.3, &DEFAULT_ROUTE, 0.15)
    }

    /// The feed-forward TBF at 0.15 m/s, U_d / stride \[Hz\].
    const FF: f64 = 0.15 / 0.145;

    #[test]
    fn starts_at_the_feed_forward_tbf() {
        // U_d / stride = 0.15 / 0.145 = 1.0345 Hz, inside (0.3, 1.3).
        assert_relative_eq!(pilot().command.tbf, FF, max_relative = 1e-15);
        // A set point above tbf_max * stride = 0.1885 m/s saturates.
        let fast = Autopilot::new(Gains::DEFAULT, 0.3, &DEFAULT_ROUTE, 0.5);
        assert_eq!(fast.command.tbf, 1.3);
    }

    #[test]
    fn wrap_is_into_minus_pi_pi() {
        assert_relative_eq!(wrap(3.0 * PI / 2.0), -PI / 2.0, epsilon = 1e-15);
        assert_relative_eq!(wrap(-3.0 * PI / 2.0), PI / 2.0, epsilon = 1e-15);
        assert_eq!(wrap(PI), -PI);
        assert_eq!(wrap(0.25), 0.25);
    }

    #[test]
    fn straight_at_the_set_speed_gives_the_feed_forward_and_no_steering() {
        // Swimming north at exactly 0.15 m/s toward (4, 0): no heading
        // error, no yaw rate, no speed error: tbf = 0.15 / 0.145, offset 0,
        // and the (zero) error is integrated.
        let mut p = pilot();
        for k in 0..=100 {
            let t = 0.02 * k as f64;
            p.record(t, 0.15 * t, 0.0, 0.0);
        }
        let c = p.update(0.15);
        assert_relative_eq!(c.mean_speed, 0.15, max_relative = 1e-12);
        assert_relative_eq!(c.tbf, FF, max_relative = 1e-12);
        assert_eq!(c.tail_offset, 0.0);
        assert_relative_eq!(c.distance, 4.0 - 0.3, max_relative = 1e-12);
        assert_eq!(c.heading_setpoint, 0.0);
        // The 2 s of samples were trimmed to one period of 1.0345 Hz
        // (0.9667 s): the newest minus the second-oldest sample is below it,
        // the newest minus the oldest is not.
        let newest = p.window[p.window.len() - 1].t;
        assert!(newest - p.window[1].t < 1.0 / FF);
        assert!(newest - p.window[0].t >= 1.0 / FF);
    }

    #[test]
    fn heading_error_steers_toward_the_waypoint_with_saturation() {
        // At the origin facing north, target (0, 4) due east: e = +pi/2,
        // K_psi e = pi = 3.14 > 0.7, so the offset saturates at +0.7
        // (positive turns toward positive yaw, i.e. east).
        let mut p = Autopilot::new(Gains::DEFAULT, 0.3, &[(0.0, 4.0)], 0.15);
        p.record(0.0, 0.0, 0.0, 0.0);
        p.record(0.1, 0.0, 0.0, 0.0);
        let c = p.update(0.15);
        assert_eq!(c.tail_offset, 0.7);
        assert_relative_eq!(c.heading_setpoint, PI / 2.0, max_relative = 1e-15);
        // A small error: target at 0.1 rad off north, yaw rate 0.02 rad/s:
        // offset = 2 * 0.1 - 0.5 * 0.02 = 0.19.
        let mut p = Autopilot::new(
            Gains::DEFAULT,
            0.3,
            &[(4.0 * 0.1f64.cos(), 4.0 * 0.1f64.sin())],
            0.15,
        );
        p.record(0.0, 0.0, 0.0, -0.001);
        p.record(0.1, 0.0, 0.0, 0.001);
        let c = p.update(0.15);
        assert_relative_eq!(c.tail_offset, 2.0 * 0.1 - 0.5 * 0.02, max_relative = 1e-12);
    }

    #[test]
    fn yaw_is_unwrapped_across_pi() {
        // Yaw crossing +pi as the fish reports it wrapped: -pi + 0.05 after
        // pi - 0.05 is a turn of +0.1 rad, not -6.18.
        let mut p = pilot();
        p.record(0.0, 0.0, 0.0, PI - 0.05);
        p.record(0.1, 0.0, 0.0, -PI + 0.05);
        assert_relative_eq!(p.window[1].yaw - p.window[0].yaw, 0.1, max_relative = 1e-12);
    }

    #[test]
    fn waypoints_are_passed_in_order_and_the_route_ends_with_tbf_zero() {
        let mut p = Autopilot::new(Gains::DEFAULT, 0.3, &[(1.0, 0.0), (1.1, 0.0)], 0.15);
        p.record(0.0, 0.0, 0.0, 0.0);
        p.record(0.1, 0.9, 0.0, 0.0);
        p.update(0.15);
        // Within 0.3 m of (1, 0) and of (1.1, 0): both are passed at once.
        assert!(p.done());
        assert_eq!(p.target, 2);
        assert_eq!(p.command.tbf, 0.0);
        assert_eq!(p.command.tail_offset, 0.0);
    }

    #[test]
    fn the_integral_winds_only_near_the_set_point() {
        // 10 % band: at 0.14 m/s (error 0.01 < 0.015) it integrates
        // 0.01 * 0.1 = 1e-3 per period; at 0.05 m/s (error 0.1) it does not.
        let mut p = pilot();
        p.record(0.0, 0.0, 0.0, 0.0);
        p.record(1.0, 0.14, 0.0, 0.0);
        p.update(0.15);
        assert_relative_eq!(p.integral, 1e-3, max_relative = 1e-9);
        let mut q = pilot();
        q.record(0.0, 0.0, 0.0, 0.0);
        q.record(1.0, 0.05, 0.0, 0.0);
        let c = q.update(0.15);
        assert_eq!(q.integral, 0.0);
        // raw = 1.0345 + 4 * 0.1 = 1.4345 > 1.3: saturated.
        assert_eq!(c.tbf, 1.3);
    }

    #[test]
    fn the_window_never_grows_past_its_capacity() {
        let mut p = pilot();
        let cap = p.window.capacity();
        for k in 0..(WINDOW_CAPACITY + 10) {
            p.record(k as f64 * 1e-3, 0.0, 0.0, 0.0);
        }
        assert_eq!(p.window.len(), WINDOW_CAPACITY);
        assert_eq!(p.window.capacity(), cap, "no reallocation");
        assert_eq!(p.window[0].t, 10e-3);
    }
}
