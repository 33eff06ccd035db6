//! The acceleration the planner commands along a straight move: the trapezoid's steps (+a while speeding
//! up, 0 at cruise, −a while braking) along the line's direction, in the robot's frame. What the plot
//! draws under the measured acceleration, and what the alignment compares the phone with.
//!
//! Worked out from the plan's summary with the same formulas as the planner's profile (t_a = v/a with
//! v = min(v_max, √(a·L)), cruise (L − v·t_a)/v), so the server need not keep the plan to draw it.

use serde::{Deserialize, Serialize};

use crate::planner::LinePlanSummary;
use crate::point::Vec3;

/// One step of constant commanded acceleration over [from_s, to_s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AccelStep {
    /// Start, time since the start of the move (s).
    pub from_s: f64,
    /// End (s).
    pub to_s: f64,
    /// Acceleration, robot frame (m/s²).
    pub accel_m_s2: Vec3,
}

/// The commanded acceleration of one straight move over time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CommandedAcceleration {
    direction: Vec3,
    accel_m_s2: f64,
    /// Speed at the end of the acceleration step (the peak speed).
    peak_m_s: f64,
    steps: Vec<AccelStep>,
}

impl CommandedAcceleration {
    /// The move as planned (before any [`LinePlan::stop`](crate::LinePlan::stop): a stopped plan's
    /// summary still has the planned length, speed and acceleration; use [`Self::stopped_at`] then).
    pub fn for_line(summary: &LinePlanSummary) -> Self {
        let delta = summary.end - summary.start;
        let (length, v_max, a) = (summary.length_m, summary.speed_m_s, summary.accel_m_s2);
        let n = delta.norm();
        let usable = [length, v_max, a, n].iter().all(|x| x.is_finite() && *x > 0.0);
        if !usable {
            return Self {
                direction: Vec3::zeros(),
                accel_m_s2: 0.0,
                peak_m_s: 0.0,
                steps: Vec::new(),
            };
        }
        let direction = delta / n;
        let v = v_max.min((a * length).sqrt());
        let t_a = v / a;
        let t_c = ((length - v * t_a) / v).max(0.0);
        let steps = vec![
            AccelStep {
                from_s: 0.0,
                to_s: t_a,
                accel_m_s2: direction * a,
            },
            AccelStep {
                from_s: t_a + t_c,
                to_s: 2.0 * t_a + t_c,
                accel_m_s2: -direction * a,
            },
        ];
        Self {
            direction,
            accel_m_s2: a,
            peak_m_s: v,
            steps,
        }
    }

    /// The same move braked at time `t_s` at the plan's acceleration, as [`LinePlan::stop`](crate::LinePlan::stop)
    /// does (it brakes from the last setpoint handed out, at (setpoints taken − 1)/rate). Unchanged if the
    /// move is already braking or over.
    pub fn stopped_at(&self, t_s: f64) -> Self {
        let (Some(first), Some(last)) = (self.steps.first(), self.steps.last()) else {
            return self.clone();
        };
        if !t_s.is_finite() || t_s >= last.from_s {
            return self.clone();
        }
        let t = t_s.max(0.0);
        let speed = self.accel_m_s2 * t.min(first.to_s);
        let mut steps = vec![AccelStep {
            from_s: 0.0,
            to_s: t.min(first.to_s),
            accel_m_s2: first.accel_m_s2,
        }];
        steps.push(AccelStep {
            from_s: t,
            to_s: t + speed / self.accel_m_s2,
            accel_m_s2: -self.direction * self.accel_m_s2,
        });
        steps.retain(|s| s.to_s > s.from_s);
        Self { steps, ..self.clone() }
    }

    /// The commanded acceleration at `t_s` (robot frame, m/s²); zero before, at cruise and after.
    pub fn at(&self, t_s: f64) -> Vec3 {
        self.steps
            .iter()
            .find(|s| t_s >= s.from_s && t_s < s.to_s)
            .map_or_else(Vec3::zeros, |s| s.accel_m_s2)
    }

    /// The non-zero steps, in time order, for drawing.
    pub fn steps(&self) -> &[AccelStep] {
        &self.steps
    }

    /// When the move comes to rest (s).
    pub fn duration_s(&self) -> f64 {
        self.steps.last().map_or(0.0, |s| s.to_s)
    }

    /// The peak speed of the move as planned (m/s).
    pub fn peak_speed_m_s(&self) -> f64 {
        self.peak_m_s
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::planner::{LinePlan, MotionLimits, Setpoint};
    use crate::point::vec3;
    use crate::suspended::{SuspendedConfig, SuspendedDesign};

    /// Compares with the plan's own positions: within one step of constant acceleration the second
    /// difference (p₊ − 2p + p₋)/dt² of the setpoints is that acceleration exactly. Returns how many
    /// triples were compared.
    fn agrees_with_setpoints(c: &CommandedAcceleration, points: &[Setpoint], dt: f64) -> usize {
        let mut compared = 0;
        for w in points.windows(3) {
            let (t0, t2) = (w[0].t_s, w[2].t_s);
            // The last setpoint's time is clamped to the end: its spacing is not dt.
            if (t2 - t0 - 2.0 * dt).abs() > 1e-9 {
                continue;
            }
            let same_step = c.steps().iter().any(|s| t0 >= s.from_s && t2 < s.to_s)
                || c.steps().iter().all(|s| t2 < s.from_s || t0 >= s.to_s);
            if !same_step {
                continue;
            }
            let second = (w[2].point - w[1].point * 2.0 + w[0].point) / (dt * dt);
            let want = c.at(w[1].t_s);
            assert!(
                (second - want).norm() < 1e-6,
                "t = {}: {second:?} vs {want:?}",
                w[1].t_s
            );
            compared += 1;
        }
        compared
    }

    #[test]
    fn the_steps_are_those_of_the_planned_positions() {
        let d = SuspendedDesign::new(SuspendedConfig::default()).unwrap();
        let limits = MotionLimits::default();
        // A long move (trapezoid) and a short one (triangle), along a slanted line.
        for (p0, p1) in [
            (vec3(1.0, 1.2, 0.8), vec3(1.9, 1.6, 1.1)),
            (vec3(1.5, 1.5, 1.0), vec3(1.52, 1.49, 1.0)),
        ] {
            let plan = LinePlan::new(&d, &p0, &p1, &limits).unwrap();
            let summary = *plan.summary();
            let c = CommandedAcceleration::for_line(&summary);
            assert!((c.duration_s() - summary.duration_s).abs() < 1e-12);
            let points: Vec<Setpoint> = plan.map(|r| r.unwrap()).collect();
            let compared = agrees_with_setpoints(&c, &points, 1.0 / limits.rate_hz);
            assert!(compared + 8 >= points.len(), "{compared} of {}", points.len());
            // Speeding up along the line, braking against it.
            let u = (p1 - p0).normalize();
            assert!((c.at(0.01) - u * summary.accel_m_s2).norm() < 1e-12);
            assert!((c.at(summary.duration_s - 0.01) + u * summary.accel_m_s2).norm() < 1e-12);
            assert_eq!(c.at(summary.duration_s + 0.01), Vec3::zeros());
        }
    }

    #[test]
    fn a_stopped_plan_brakes_where_the_planner_brakes() {
        let d = SuspendedDesign::new(SuspendedConfig::default()).unwrap();
        let limits = MotionLimits::default();
        let dt = 1.0 / limits.rate_hz;
        for taken in [10usize, 100] {
            // Stopped while speeding up (0.18 s) and at cruise (1.98 s).
            let mut plan = LinePlan::new(&d, &vec3(1.0, 1.5, 1.0), &vec3(2.0, 1.5, 1.0), &limits).unwrap();
            let c = CommandedAcceleration::for_line(plan.summary());
            let mut points: Vec<Setpoint> = plan.by_ref().take(taken).map(|r| r.unwrap()).collect();
            plan.stop();
            let stopped = c.stopped_at((taken - 1) as f64 * dt);
            assert!((stopped.duration_s() - plan.summary().duration_s).abs() < 1e-12);
            points.extend(plan.map(|r| r.unwrap()));
            let compared = agrees_with_setpoints(&stopped, &points, dt);
            assert!(compared + 8 >= points.len(), "{compared} of {}", points.len());
        }
        // Already braking: nothing changes.
        let plan = LinePlan::new(&d, &vec3(1.0, 1.5, 1.0), &vec3(2.0, 1.5, 1.0), &limits).unwrap();
        let c = CommandedAcceleration::for_line(plan.summary());
        assert_eq!(c.stopped_at(c.duration_s() - 0.1), c);
    }

    #[test]
    fn a_move_of_nothing_commands_nothing() {
        let d = SuspendedDesign::new(SuspendedConfig::default()).unwrap();
        let p = vec3(1.5, 1.5, 1.0);
        let plan = LinePlan::new(&d, &p, &p, &MotionLimits::default()).unwrap();
        let c = CommandedAcceleration::for_line(plan.summary());
        assert!(c.steps().is_empty());
        assert_eq!(c.at(0.0), Vec3::zeros());
        assert_eq!(c.stopped_at(0.0), c);
    }
}
