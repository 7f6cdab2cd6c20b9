//! The fish's clock: the time as a compensated running sum of the advances,
//! and the origin of the internal step grid.
//!
//! A master advances the fish by h after h (10 ms, say), and the time is
//! their running sum. Summed naively, t_{k+1} = fl(t_k + h), its rounding
//! errors add up: after 10^5 advances of 10 ms the sum is off the exact
//! sum of the h by more than the grid's snap tolerance
//! ([`GRID_SNAP`](crate::model::integration::integrator::GRID_SNAP) of the internal step plus
//! 4 ulp of the time), so RK4's advances end a hair off the grid and take a
//! sliver step each (42.9 instead of 40 evaluations per 10 ms advance after
//! 1,000 s; BENCHMARKS.md, "Determinism and time splits"). The clock therefore keeps the
//! rounding error of the sum in a second word, the carry c (Neumaier's
//! improvement of Kahan's summation; Higham, *Accuracy and Stability of
//! Numerical Algorithms*, 2nd ed., 2002, sec. 4.3): with Knuth's TwoSum,
//! s + e = t + h exactly, then
//!
//! ```text
//! (s, e) = TwoSum(t, h)        s = fl(t + h), e its rounding error, exact
//! c'     = c + e
//! t'     = fl(s + c')          the sum rounded once
//! c''    = c' - (t' - s)       what t' leaves out (exact: |c'| << |s|)
//! ```
//!
//! so t stays within about an ulp of the exact sum of the steps however
//! many there are, and a master that advances by whole internal steps
//! stays on the grid. The carry is part of the FMU state.

/// The time \[s\] (with its carry) and the origin of the internal step
/// grid \[s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    time: f64,
    /// The rounding error of `time` against the exact sum of the advances
    /// (|carry| <= ulp(time) / 2).
    carry: f64,
    grid_origin: f64,
}

impl Clock {
    /// A clock at `t`, which is also the grid's origin.
    pub fn starting_at(t: f64) -> Clock {
        Clock {
            time: t,
            carry: 0.0,
            grid_origin: t,
        }
    }

    /// A clock as saved by [`Clock::time`], [`Clock::carry`] and
    /// [`Clock::grid_origin`]; `None` unless all three are finite and the
    /// carry is no larger than an ulp of the time (a rounding error).
    pub fn restored(time: f64, carry: f64, grid_origin: f64) -> Option<Clock> {
        let plausible = time.is_finite()
            && grid_origin.is_finite()
            && carry.is_finite()
            && carry.abs() <= f64::EPSILON * time.abs();
        plausible.then_some(Clock {
            time,
            carry,
            grid_origin,
        })
    }

    /// The time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The rounding error of [`Clock::time`] against the exact sum of the
    /// advances \[s\].
    pub fn carry(&self) -> f64 {
        self.carry
    }

    /// The origin of the internal step grid \[s\].
    pub fn grid_origin(&self) -> f64 {
        self.grid_origin
    }

    /// The clock `h` seconds later (`h` finite and >= 0; `h` = 0 is this
    /// clock).
    pub fn after(&self, h: f64) -> Clock {
        if h == 0.0 {
            return *self;
        }
        let (s, e) = two_sum(self.time, h);
        let c = self.carry + e;
        let time = s + c;
        Clock {
            time,
            carry: c - (time - s),
            grid_origin: self.grid_origin,
        }
    }

    /// Sets the time to `t`, exactly, and keeps the grid's origin (an
    /// integrator outside the model owns the time).
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
        self.carry = 0.0;
    }
}

/// Knuth's TwoSum: s = fl(a + b) and e with s + e = a + b exactly, for any
/// finite a and b (Higham 2002, Algorithm 4.4).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let b_virtual = s - a;
    let a_virtual = s - b_virtual;
    (s, (a - a_virtual) + (b - b_virtual))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_million_advances_of_a_millisecond_land_on_the_grid() {
        // fl(0.001) = 0.001 + 2.08e-20, so the exact sum of 10^6 of them is
        // 1000 + 2.1e-14, which rounds to 1000 (ulp 1.1e-13): the clock
        // must read exactly the grid point t_k = 0 + 10^6 fl(0.001) = 1000.
        // The naive sum is off by about 1e-10 s there (measured below).
        let mut clock = Clock::starting_at(0.0);
        let mut naive = 0.0_f64;
        for _ in 0..1_000_000 {
            clock = clock.after(0.001);
            naive += 0.001;
        }
        assert_eq!(clock.time(), 1_000_000.0 * 0.001);
        assert_eq!(clock.time(), 1000.0);
        assert!((naive - 1000.0).abs() > 1e-10, "naive sum {naive}");
    }

    #[test]
    fn the_carry_holds_what_the_time_leaves_out() {
        // 0.1 + 0.2 = 0.30000000000000004 in f64; the exact sum of
        // fl(0.1) and fl(0.2) is 0.3000000000000000166, half an ulp below
        // it (a tie, rounded to even, both in the sum and in the clock):
        // the carry is that difference, -2.8e-17, exactly.
        let clock = Clock::starting_at(0.1).after(0.2);
        assert_eq!(clock.time(), 0.1 + 0.2);
        let (s, e) = two_sum(0.1, 0.2);
        assert_eq!((clock.time(), clock.carry()), (s, e));
        assert!(clock.carry() < 0.0 && clock.carry().abs() <= f64::EPSILON * clock.time());
        assert_eq!(clock.grid_origin(), 0.1);
    }

    #[test]
    fn a_zero_advance_changes_nothing_and_restoring_checks_the_carry() {
        let clock = Clock::starting_at(2.0).after(1e-3).after(1e-3);
        assert_eq!(clock.after(0.0), clock);
        let back = Clock::restored(clock.time(), clock.carry(), clock.grid_origin());
        assert_eq!(back, Some(clock));
        assert_eq!(Clock::restored(1.0, 1e-10, 0.0), None);
        assert_eq!(Clock::restored(f64::NAN, 0.0, 0.0), None);
        assert_eq!(Clock::restored(1.0, 0.0, f64::INFINITY), None);
        let mut set = clock;
        set.set_time(5.0);
        assert_eq!(
            (set.time(), set.carry(), set.grid_origin()),
            (5.0, 0.0, 2.0)
        );
    }
}
