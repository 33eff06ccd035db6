//! Straight-line motion: timed setpoints (t, point, lengths, motor positions) at a fixed rate, along a
//! trapezoidal profile, under Cartesian and per-cable speed and acceleration limits, close enough
//! together that the platform stays within ε of the line. Plans are iterators: a long move costs no
//! memory.
//!
//! Moving every motor to its target on its own does not move the platform along the line (≈ 0.5 m off
//! on a 2.37 m move). Between two setpoints the controllers move the lengths linearly; a segment of length
//! Δ then bows off the line by at most Δ²/(8·l_min·σ_min(J)), so Δ ≤ √(8·ε·l_min·σ_min(J)).

use serde::{Deserialize, Serialize};

use crate::design::RobotDesign;
use crate::error::{positive, GeometryError};
use crate::per_cable::PerCable;
use crate::point::{coil_name, finite_point, Vec3, START, TARGET};
use crate::profile::Profile;

/// Speed, acceleration, tolerance and rate of the planner.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotionLimits {
    /// Platform speed limit (m/s), default 0.10.
    pub max_speed_m_s: f64,
    /// Platform acceleration limit (m/s²), default 0.20.
    pub max_accel_m_s2: f64,
    /// Speed limit of any cable, |dlᵢ/dt| (m/s), default 0.10.
    pub max_cable_speed_m_s: f64,
    /// Acceleration limit of any cable, |d²lᵢ/dt²| (m/s²), default 0.30.
    pub max_cable_accel_m_s2: f64,
    /// How far the platform may leave the straight line, ε (m), default 0.1 mm.
    pub line_tolerance_m: f64,
    /// Setpoint rate (Hz), default 50.
    pub rate_hz: f64,
}

impl Default for MotionLimits {
    fn default() -> Self {
        Self {
            max_speed_m_s: 0.10,
            max_accel_m_s2: 0.20,
            max_cable_speed_m_s: 0.10,
            max_cable_accel_m_s2: 0.30,
            line_tolerance_m: 1e-4,
            rate_hz: 50.0,
        }
    }
}

impl MotionLimits {
    /// Every figure finite and > 0.
    pub fn validate(&self) -> Result<(), GeometryError> {
        // Named as in the configuration's [motion] table, which is where a bad value comes from.
        positive("max_speed_m_s", self.max_speed_m_s)?;
        positive("max_accel_m_s2", self.max_accel_m_s2)?;
        positive("max_cable_speed_m_s", self.max_cable_speed_m_s)?;
        positive("max_cable_accel_m_s2", self.max_cable_accel_m_s2)?;
        positive("line_tolerance_m", self.line_tolerance_m)?;
        positive("rate_hz", self.rate_hz)?;
        Ok(())
    }
}

/// One timed setpoint for the motor controllers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Setpoint {
    /// Time since the start of the move (s).
    pub t_s: f64,
    /// Platform point (m).
    pub point: Vec3,
    /// Cable lengths lᵢ (m).
    pub lengths_m: PerCable<f64>,
    /// Motor positions (counts).
    pub motor_steps: PerCable<i64>,
}

/// What a line plan will do, known before the first setpoint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinePlanSummary {
    /// Start point.
    pub start: Vec3,
    /// End point.
    pub end: Vec3,
    /// Distance |p₁ − p₀| (m).
    pub length_m: f64,
    /// Cruise speed after scaling to every limit (m/s).
    pub speed_m_s: f64,
    /// Acceleration after scaling to every limit (m/s²).
    pub accel_m_s2: f64,
    /// Longest allowed distance between setpoints, Δ = √(8·ε·min(l_min·σ_min)) with a 10 % margin (m).
    pub max_step_m: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Number of setpoints (start and end included).
    pub setpoints: u64,
}

/// A planned straight line, yielding setpoints at the fixed rate (the last one exactly at the end).
#[derive(Debug, Clone)]
pub struct LinePlan<'a> {
    design: &'a dyn RobotDesign,
    direction: Vec3,
    profile: Profile,
    dt: f64,
    next: u64,
    count: u64,
    summary: LinePlanSummary,
}

/// Checks a point with the design's workspace rules, as a [`GeometryError::Refused`].
fn admit(design: &dyn RobotDesign, p: &Vec3) -> Result<(), GeometryError> {
    design.check(p).map(|_| ()).map_err(GeometryError::from)
}

fn ticks(duration: f64, dt: f64) -> u64 {
    // Setpoints at k·dt for k = 0 … ⌈T/dt⌉ (the last clamped to T).
    let n = (duration / dt - 1e-9).ceil().max(0.0);
    n as u64 + 1
}

impl<'a> LinePlan<'a> {
    /// Plans p₀ → p₁. Checks both ends and samples of the line (every ≤ 1 cm) against the workspace;
    /// scales the speed v and acceleration a so that, with l′ = ∂l/∂s and l″ = ∂²l/∂s²,
    /// v ≤ v_max, a ≤ a_max, |l′ᵢ|·v ≤ v_cable, |l′ᵢ|·a + l″ᵢ·v² ≤ a_cable for every cable (|l′ᵢ| is largest
    /// at an end of the line, l″ᵢ = hᵢ²/lᵢ³ ≤ hᵢ²/l_min,ᵢ³), and v/rate ≤ Δ.
    pub fn new(
        design: &'a dyn RobotDesign,
        p0: &Vec3,
        p1: &Vec3,
        limits: &MotionLimits,
    ) -> Result<Self, GeometryError> {
        finite_point(START, p0)?;
        finite_point(TARGET, p1)?;
        limits.validate()?;
        admit(design, p0)?;
        admit(design, p1)?;
        let delta = p1 - p0;
        let length = delta.norm();
        let direction = if length > 0.0 { delta / length } else { Vec3::zeros() };
        let coils = design.coils();
        // Workspace and conditioning along the line.
        let samples = ((length / 0.01).ceil() as usize).max(1);
        let mut weakest = f64::INFINITY;
        for q in 0..=samples {
            let p = p0 + delta * (q as f64 / samples as f64);
            if q != 0 && q != samples {
                admit(design, &p)?;
            }
            let l_min = coils.iter().map(|a| (p - a).norm()).fold(f64::INFINITY, f64::min);
            weakest = weakest.min(l_min * design.sigma_min(&p));
        }
        let max_step = 0.9 * (8.0 * limits.line_tolerance_m * weakest).sqrt();
        let mut v = limits.max_speed_m_s.min(max_step * limits.rate_hz);
        let mut slopes = PerCable::<f64>::filled(coils.len());
        let mut curvature = PerCable::<f64>::filled(coils.len());
        for (i, a) in coils.iter().enumerate() {
            let s0 = (a - p0).dot(&direction);
            let h2 = ((a - p0) - direction * s0).norm_squared();
            let slope = |s: f64| {
                let l = (p0 + direction * s - a).norm();
                if l > 0.0 {
                    ((s - s0) / l).abs()
                } else {
                    1.0
                }
            };
            slopes[i] = slope(0.0).max(slope(length));
            let l_min = if (0.0..=length).contains(&s0) {
                h2.sqrt()
            } else {
                (p0 - a).norm().min((p1 - a).norm())
            };
            curvature[i] = if l_min > 0.0 { h2 / l_min.powi(3) } else { 0.0 };
            if slopes[i] > 0.0 {
                v = v.min(limits.max_cable_speed_m_s / slopes[i]);
            }
            if curvature[i] * v * v > 0.5 * limits.max_cable_accel_m_s2 {
                v = (0.5 * limits.max_cable_accel_m_s2 / curvature[i]).sqrt();
            }
        }
        let mut acc = limits.max_accel_m_s2;
        for i in 0..coils.len() {
            if slopes[i] > 0.0 {
                acc = acc.min((limits.max_cable_accel_m_s2 - curvature[i] * v * v) / slopes[i]);
            }
        }
        let profile = Profile::trapezoid(length, v, acc);
        let dt = 1.0 / limits.rate_hz;
        let count = ticks(profile.duration(), dt);
        Ok(Self {
            design,
            direction,
            profile,
            dt,
            next: 0,
            count,
            summary: LinePlanSummary {
                start: *p0,
                end: *p1,
                length_m: length,
                speed_m_s: v,
                accel_m_s2: acc,
                max_step_m: max_step,
                duration_s: profile.duration(),
                setpoints: count,
            },
        })
    }

    /// The plan's figures.
    pub fn summary(&self) -> &LinePlanSummary {
        &self.summary
    }

    /// The platform's point and velocity (m/s) at time `t_s` of the plan (clamped to its span), from the profile
    /// the setpoints are taken from: at a setpoint's time, the setpoint's point (the end exactly at the end).
    pub fn motion_at(&self, t_s: f64) -> (Vec3, Vec3) {
        let (s, v) = self.profile.sample(t_s);
        if t_s >= self.profile.duration() {
            (self.summary.end, Vec3::zeros())
        } else {
            (self.summary.start + self.direction * s, self.direction * v)
        }
    }

    /// Brake now: from the last setpoint handed out, decelerate at the plan's acceleration to rest on the
    /// line (s_stop = s + v²/(2a)). Used when the user releases a jog button or presses stop.
    pub fn stop(&mut self) {
        let t = self.next.saturating_sub(1) as f64 * self.dt;
        self.profile = self.profile.stopped_at(t, self.summary.accel_m_s2);
        self.count = ticks(self.profile.duration(), self.dt).max(self.next);
        self.summary.duration_s = self.profile.duration();
        self.summary.setpoints = self.count;
        self.summary.end = self.summary.start + self.direction * self.profile.end_position();
    }

    fn setpoint(&self, k: u64) -> Result<Setpoint, GeometryError> {
        let t = (k as f64 * self.dt).min(self.profile.duration());
        let (s, _) = self.profile.sample(t);
        let point = if k + 1 >= self.count {
            self.summary.end
        } else {
            self.summary.start + self.direction * s
        };
        let lengths_m = self.design.inverse(&point)?;
        let motor_steps = self.design.motor_orders(&lengths_m)?;
        Ok(Setpoint {
            t_s: t,
            point,
            lengths_m,
            motor_steps,
        })
    }
}

impl Iterator for LinePlan<'_> {
    type Item = Result<Setpoint, GeometryError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.next >= self.count {
            return None;
        }
        let k = self.next;
        self.next += 1;
        Some(self.setpoint(k))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = (self.count - self.next) as usize;
        (left, Some(left))
    }
}

/// Continuous run (jogging): a line from `start` along `direction` to the last point the workspace
/// allows (searched up to `max_distance_m`, to 0.1 mm). Call [`LinePlan::stop`] when the user lets go.
pub fn continuous_run<'a>(
    design: &'a dyn RobotDesign,
    start: &Vec3,
    direction: &Vec3,
    max_distance_m: f64,
    limits: &MotionLimits,
) -> Result<LinePlan<'a>, GeometryError> {
    finite_point(START, start)?;
    finite_point(["direction.x", "direction.y", "direction.z"], direction)?;
    positive("run distance", max_distance_m)?;
    let n = direction.norm();
    if n.is_nan() || n == 0.0 {
        return Err(GeometryError::NonPositive {
            field: "direction length".into(),
            value: n,
        });
    }
    let u = direction / n;
    admit(design, start)?;
    let ok = |d: f64| design.check(&(start + u * d)).is_ok();
    // March in 1 cm steps to the first refused point, then bisect the boundary.
    let step = 0.01;
    let mut good = 0.0;
    let mut bad = None;
    let mut d = step;
    while d <= max_distance_m + step {
        let dd = d.min(max_distance_m);
        if ok(dd) {
            good = dd;
            if dd >= max_distance_m {
                break;
            }
        } else {
            bad = Some(dd);
            break;
        }
        d += step;
    }
    if let Some(mut b) = bad {
        while b - good > 1e-4 {
            let mid = 0.5 * (good + b);
            if ok(mid) {
                good = mid;
            } else {
                b = mid;
            }
        }
    }
    LinePlan::new(design, start, &(start + u * good), limits)
}

/// Moves one cable from its present length to `target_m`, the others held: the platform swings to the
/// lowest point the lengths allow (the slack-aware position). Trapezoidal in that cable's length under
/// the cable speed and acceleration limits.
#[derive(Debug, Clone)]
pub struct SingleCableMove<'a> {
    design: &'a dyn RobotDesign,
    lengths: PerCable<f64>,
    cable: usize,
    from_m: f64,
    sign: f64,
    profile: Profile,
    dt: f64,
    next: u64,
    count: u64,
}

impl<'a> SingleCableMove<'a> {
    /// Plans the move; refuses a target outside the winch's length range.
    pub fn new(
        design: &'a dyn RobotDesign,
        lengths: &[f64],
        cable: usize,
        target_m: f64,
        limits: &MotionLimits,
    ) -> Result<Self, GeometryError> {
        limits.validate()?;
        crate::fk::check_lengths(design.cable_count(), lengths)?;
        let Some(w) = design.winches().get(cable) else {
            return Err(GeometryError::OutOfRange {
                field: "cable number".into(),
                value: cable as f64,
                min: 0.0,
                max: design.cable_count() as f64 - 1.0,
            });
        };
        if !target_m.is_finite() {
            return Err(GeometryError::non_finite(format!("target length {}", coil_name(cable))));
        }
        if target_m > w.max_length_m {
            return Err(crate::refusal::Refusal::CableTooLong {
                cable: coil_name(cable),
                needed_m: target_m,
                max_m: w.max_length_m,
            }
            .into());
        }
        if target_m < w.min_length_m {
            return Err(crate::refusal::Refusal::CableTooShort {
                cable: coil_name(cable),
                needed_m: target_m,
                min_m: w.min_length_m,
            }
            .into());
        }
        let from = lengths[cable];
        let profile = Profile::trapezoid(
            (target_m - from).abs(),
            limits.max_cable_speed_m_s,
            limits.max_cable_accel_m_s2,
        );
        let dt = 1.0 / limits.rate_hz;
        Ok(Self {
            design,
            lengths: PerCable::from_slice(lengths)?,
            cable,
            from_m: from,
            sign: if target_m >= from { 1.0 } else { -1.0 },
            profile,
            dt,
            next: 0,
            count: ticks(profile.duration(), dt),
        })
    }

    /// Duration (s).
    pub fn duration_s(&self) -> f64 {
        self.profile.duration()
    }
}

impl Iterator for SingleCableMove<'_> {
    type Item = Result<Setpoint, GeometryError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.next >= self.count {
            return None;
        }
        let t = (self.next as f64 * self.dt).min(self.profile.duration());
        self.next += 1;
        let mut lengths = self.lengths;
        lengths[self.cable] = self.from_m + self.sign * self.profile.sample(t).0;
        Some(self.design.forward_slack_aware(&lengths).and_then(|sol| {
            Ok(Setpoint {
                t_s: t,
                point: sol.position,
                lengths_m: lengths,
                motor_steps: self.design.motor_orders(&lengths)?,
            })
        }))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = (self.count - self.next) as usize;
        (left, Some(left))
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::point::vec3;
    use crate::suspended::{SuspendedConfig, SuspendedDesign};

    fn design() -> SuspendedDesign {
        SuspendedDesign::new(SuspendedConfig::default()).unwrap()
    }

    #[test]
    fn a_short_move_by_hand() {
        // 0.5 m along +x through the centre at 1 m height: cable speeds stay below the platform speed
        // (|l′| < 1), so the default 0.10 m/s and 0.20 m/s² apply... unless a cable limit bites.
        let d = design();
        let limits = MotionLimits::default();
        let plan = LinePlan::new(&d, &vec3(1.25, 1.5, 1.0), &vec3(1.75, 1.5, 1.0), &limits).unwrap();
        let s = *plan.summary();
        assert!((s.length_m - 0.5).abs() < 1e-15);
        assert!(s.speed_m_s <= 0.1 && s.speed_m_s > 0.09);
        let points: Vec<Setpoint> = plan.map(|r| r.unwrap()).collect();
        assert_eq!(points.len() as u64, s.setpoints);
        assert_eq!(points[0].point, vec3(1.25, 1.5, 1.0));
        assert_eq!(points.last().unwrap().point, vec3(1.75, 1.5, 1.0));
        assert!((points.last().unwrap().t_s - s.duration_s).abs() < 1e-12);
        for w in points.windows(2) {
            assert!(w[1].t_s > w[0].t_s && w[1].t_s - w[0].t_s <= 0.02 + 1e-12);
            assert!(w[0].point.y == 1.5 && w[0].point.z == 1.0);
        }
    }

    #[test]
    fn refused_ends_are_reported_before_moving() {
        let d = design();
        let e = LinePlan::new(
            &d,
            &vec3(1.5, 1.5, 1.0),
            &vec3(1.5, 1.5, 1.95),
            &MotionLimits::default(),
        )
        .unwrap_err();
        assert!(matches!(
            e,
            GeometryError::Refused(crate::refusal::Refusal::TooCloseToCoils { .. })
        ));
        assert!(e.to_string().contains("below coil A"), "{e}");
    }

    #[test]
    fn continuous_run_stops_at_the_boundary_and_on_request() {
        let d = design();
        let limits = MotionLimits::default();
        let mut run = continuous_run(&d, &vec3(1.5, 1.5, 1.0), &vec3(0.0, 0.0, 1.0), 5.0, &limits).unwrap();
        // Up until 0.15 m below the coils (or until tensions pass 10 N).
        let end = run.summary().end;
        assert!(end.z < 1.85 + 1e-9 && end.z > 1.5, "{end:?}");
        let first: Vec<Setpoint> = run.by_ref().take(100).map(|r| r.unwrap()).collect();
        run.stop();
        let rest: Vec<Setpoint> = run.map(|r| r.unwrap()).collect();
        let last = rest.last().unwrap();
        assert!(last.point.z < end.z);
        assert!(last.t_s > first.last().unwrap().t_s);
        // Braking from cruise at 0.2 m/s² takes 0.5 s: about 25 more setpoints.
        assert!(rest.len() <= 27, "{}", rest.len());
    }

    #[test]
    fn single_cable_move_lengthens_one_cable() {
        let d = design();
        let l = d.inverse(&vec3(1.5, 1.5, 1.0)).unwrap();
        let mv = SingleCableMove::new(&d, &l, 3, l[3] + 0.05, &MotionLimits::default()).unwrap();
        let pts: Vec<Setpoint> = mv.map(|r| r.unwrap()).collect();
        let last = pts.last().unwrap();
        assert!((last.lengths_m[3] - l[3] - 0.05).abs() < 1e-12);
        assert_eq!(last.lengths_m[0], l[0]);
        // D goes slack; A and C (the diagonal through the centre) still hold the platform where it was.
        assert!((last.point - vec3(1.5, 1.5, 1.0)).norm() < 1e-9, "{:?}", last.point);
        let slack = d.forward_slack_aware(&last.lengths_m).unwrap();
        assert!(slack.slack[3]);
        // Shortening B instead pulls the platform towards B.
        let mv = SingleCableMove::new(&d, &l, 1, l[1] - 0.05, &MotionLimits::default()).unwrap();
        let last = mv.last().unwrap().unwrap();
        assert!(last.point.x > 1.5 && last.point.y < 1.5, "{:?}", last.point);
        let e = SingleCableMove::new(&d, &l, 3, 9.0, &MotionLimits::default()).unwrap_err();
        assert_eq!(e.to_string(), "cable D would need 9.00 m, the winch holds 3.50 m");
    }
}
