//! What a planned straight line does to each cable over time: its length, its motor's speed (counts/s) and its
//! tension, at any times — the numbers behind the plots the page draws before Go and fills in during a move.
//!
//! Nothing here plans anew: every sample comes from the plan's own profile ([`LinePlan::motion_at`]), so at a
//! setpoint's time the sampled point and lengths are the setpoint's. With ṗ the platform's velocity and
//! uᵢ = (p − aᵢ)/lᵢ the unit vector from coil i to the platform:
//!
//! - length lᵢ = |p − aᵢ| (the design's inverse kinematics);
//! - cable speed dlᵢ/dt = uᵢ·ṗ;
//! - motor speed dρᵢ/dt = sᵢ·(dρ/dl)(lᵢ)·dlᵢ/dt in counts/s, with the winch's gearing dρ/dl = N/(2π·r) at that
//!   length (its radius grows with the cable wound when the winch has build-up) and sᵢ its direction;
//! - tensions: the design's statics at p (the distribution the go-to preview and the picture show).
//!
//! Along a straight line the distance to a coil is convex in the path parameter: a cable reverses at most
//! once, and always the same way — it shortens until the platform passes the point of the line nearest its
//! coil, then lengthens ([`reversals`]).

use serde::{Deserialize, Serialize};

use crate::design::RobotDesign;
use crate::error::GeometryError;
use crate::per_cable::PerCable;
use crate::planner::{LinePlan, MotionLimits};
use crate::point::Vec3;

/// The plots' time step (s): ten points a second, the rate at which the page draws what the drives report.
pub const PLOT_STEP_S: f64 = 0.1;

/// A cable counts as reversing only if it shortens and then lengthens by at least this much (m) each way: a
/// closest approach a fraction of a millimetre from an end of the line is not worth saying.
pub const MIN_REVERSAL_M: f64 = 5e-4;

/// One cable's state at one time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurveSample {
    /// Time since the start of the move (s).
    pub t_s: f64,
    /// The platform's point (m).
    pub point: Vec3,
    /// Cable lengths lᵢ (m).
    pub lengths_m: PerCable<f64>,
    /// Cable speeds dlᵢ/dt (m/s): positive while the cable lengthens.
    pub cable_speeds_m_s: PerCable<f64>,
    /// Motor speeds dρᵢ/dt (counts/s), signed as the motor counts.
    pub motor_speeds_counts_s: PerCable<f64>,
    /// Tensions (N), from the statics at the point.
    pub tensions_n: PerCable<f64>,
    /// Whether the statics found tensions within the bounds there.
    pub feasible: bool,
}

/// Where one cable reverses: it shortens until `t_s`, then lengthens.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Reversal {
    /// The cable (0 = A).
    pub cable: usize,
    /// When its length is least (s from the start of the move).
    pub t_s: f64,
    /// That least length (m): the coil's distance from the line.
    pub length_m: f64,
}

/// The largest value of a quantity over the samples, which cable has it and when.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extreme {
    /// The cable (0 = A).
    pub cable: usize,
    /// The value (its sign kept, for a speed).
    pub value: f64,
    /// When (s).
    pub t_s: f64,
}

/// What a caption says about a move.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveSummary {
    /// The move's duration (s).
    pub duration_s: f64,
    /// The fastest motor: largest |dρ/dt| (counts/s).
    pub fastest: Option<Extreme>,
    /// The cable that carries the most: largest tension (N).
    pub most_tension: Option<Extreme>,
    /// The least tension of any cable over the move (N).
    pub least_tension: Option<Extreme>,
    /// The cables that shorten, then lengthen, in the order they reverse.
    pub reversals: Vec<Reversal>,
}

/// The times the plots sample: every `step_s` from 0, the last exactly at the end — ⌈T/step⌉ + 1 points for a
/// move of T seconds (one point for a move of none), as the planner counts its setpoints.
pub fn plot_times(duration_s: f64, step_s: f64) -> Vec<f64> {
    if !(duration_s.is_finite() && duration_s > 0.0 && step_s.is_finite() && step_s > 0.0) {
        return vec![0.0];
    }
    let n = (duration_s / step_s - 1e-9).ceil().max(0.0) as usize + 1;
    (0..n).map(|k| (k as f64 * step_s).min(duration_s)).collect()
}

/// The plan's state at each of `times` (s from its start; clamped to its span).
pub fn sample_plan(
    design: &dyn RobotDesign,
    plan: &LinePlan<'_>,
    times: &[f64],
) -> Result<Vec<CurveSample>, GeometryError> {
    let coils = design.coils();
    let winches = design.winches();
    times
        .iter()
        .map(|&t| {
            let (point, velocity) = plan.motion_at(t);
            let lengths_m = design.inverse(&point)?;
            let cable_speeds_m_s = PerCable::from_fn(coils.len(), |i| {
                let l = lengths_m[i];
                if l > 0.0 {
                    (point - coils[i]).dot(&velocity) / l
                } else {
                    0.0
                }
            });
            let motor_speeds_counts_s = PerCable::from_fn(coils.len(), |i| {
                winches.get(i).map_or(0.0, |w| {
                    w.direction.sign() * w.steps_per_metre(lengths_m[i]) * cable_speeds_m_s[i]
                })
            });
            let statics = design.statics(&point)?;
            Ok(CurveSample {
                t_s: t.clamp(0.0, plan.summary().duration_s),
                point,
                lengths_m,
                cable_speeds_m_s,
                motor_speeds_counts_s,
                tensions_n: statics.tensions_n,
                feasible: statics.feasible,
            })
        })
        .collect()
}

/// The cables that shorten and then lengthen along the plan, each by at least [`MIN_REVERSAL_M`], in the
/// order they reverse: at the point of the line nearest the coil, s* = (a − p₀)·d, when the profile reaches it.
pub fn reversals(design: &dyn RobotDesign, plan: &LinePlan<'_>) -> Vec<Reversal> {
    let summary = plan.summary();
    let (start, end) = (summary.start, summary.end);
    let span = (end - start).norm();
    if span <= 0.0 {
        return Vec::new();
    }
    let direction = (end - start) / span;
    let mut found: Vec<Reversal> = design
        .coils()
        .iter()
        .enumerate()
        .filter_map(|(cable, coil)| {
            let s_star = (coil - start).dot(&direction);
            if !(s_star > 0.0 && s_star < span) {
                return None;
            }
            let nearest = (start + direction * s_star - coil).norm();
            let shortens = (start - coil).norm() - nearest;
            let lengthens = (end - coil).norm() - nearest;
            if shortens < MIN_REVERSAL_M || lengthens < MIN_REVERSAL_M {
                return None;
            }
            Some(Reversal {
                cable,
                t_s: time_at(plan, start, direction, s_star),
                length_m: nearest,
            })
        })
        .collect();
    found.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    found
}

/// When the plan's platform is `s` along the line (the profile never goes back, so bisection finds it).
fn time_at(plan: &LinePlan<'_>, start: Vec3, direction: Vec3, s: f64) -> f64 {
    let along = |t: f64| (plan.motion_at(t).0 - start).dot(&direction);
    let (mut lo, mut hi) = (0.0, plan.summary().duration_s);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if along(mid) < s {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn extreme(samples: &[CurveSample], value: impl Fn(&CurveSample, usize) -> f64, largest: bool) -> Option<Extreme> {
    let mut best: Option<Extreme> = None;
    for sample in samples {
        for cable in 0..sample.lengths_m.len() {
            let v = value(sample, cable);
            let better = best.is_none_or(|b| {
                let (v, b) = if largest {
                    (v.abs(), b.value.abs())
                } else {
                    (-v, -b.value)
                };
                v > b
            });
            if v.is_finite() && better {
                best = Some(Extreme {
                    cable,
                    value: v,
                    t_s: sample.t_s,
                });
            }
        }
    }
    best
}

/// The caption's facts: the fastest motor, the cable that carries the most and the least, the reversals.
pub fn summarize(duration_s: f64, samples: &[CurveSample], reversals: Vec<Reversal>) -> CurveSummary {
    CurveSummary {
        duration_s,
        fastest: extreme(samples, |s, i| s.motor_speeds_counts_s[i], true),
        most_tension: extreme(samples, |s, i| s.tensions_n[i], true),
        least_tension: extreme(samples, |s, i| s.tensions_n[i], false),
        reversals,
    }
}

/// A planned move's plots in one: the plan's samples every [`PLOT_STEP_S`], its reversals and its summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MoveCurves {
    /// Start and end of the line (m).
    pub start: Vec3,
    pub end: Vec3,
    /// The samples, ⌈T/0.1 s⌉ + 1 of them.
    pub samples: Vec<CurveSample>,
    /// What the captions say.
    pub summary: CurveSummary,
    /// The planner's cable speed limit in counts/s for each cable, at the slowest gearing the move meets
    /// (the lowest |dρ/dl| along it): a motor's speed may reach it, never pass it.
    pub speed_limits_counts_s: PerCable<f64>,
}

/// Plans `start → end` as the server will (same design, same limits) and samples it for the plots.
pub fn move_curves(
    design: &dyn RobotDesign,
    start: &Vec3,
    end: &Vec3,
    limits: &MotionLimits,
) -> Result<MoveCurves, GeometryError> {
    let plan = LinePlan::new(design, start, end, limits)?;
    let duration = plan.summary().duration_s;
    let samples = sample_plan(design, &plan, &plot_times(duration, PLOT_STEP_S))?;
    let found = reversals(design, &plan);
    let winches = design.winches();
    let speed_limits_counts_s = PerCable::from_fn(design.cable_count(), |i| {
        let gearing = samples
            .iter()
            .map(|s| winches.get(i).map_or(0.0, |w| w.steps_per_metre(s.lengths_m[i])))
            .fold(f64::INFINITY, f64::min);
        limits.max_cable_speed_m_s * gearing
    });
    Ok(MoveCurves {
        start: *start,
        end: plan.summary().end,
        summary: summarize(duration, &samples, found),
        samples,
        speed_limits_counts_s,
    })
}

/// The largest gap (m) between measured lengths (`(t, lengths)`, a length `None` where unknown) and the plan's at
/// the same times, computed exactly from the plan (not from the plotted samples).
pub fn largest_gap(
    design: &dyn RobotDesign,
    plan: &LinePlan<'_>,
    measured: &[(f64, Vec<Option<f64>>)],
) -> Result<Option<f64>, GeometryError> {
    let mut gap: Option<f64> = None;
    for (t, lengths) in measured {
        let planned = design.inverse(&plan.motion_at(*t).0)?;
        for (i, l) in lengths.iter().enumerate() {
            if let (Some(l), Some(p)) = (l, planned.get(i)) {
                let g = (l - p).abs();
                gap = Some(gap.map_or(g, |old: f64| old.max(g)));
            }
        }
    }
    Ok(gap)
}

/// One line of a program's dry run, as the dry run timed it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimelineLine {
    /// Where it starts and ends (m).
    pub from: Vec3,
    pub to: Vec3,
    /// When it starts on the dry run's clock (s).
    pub start_s: f64,
    /// When an abort braked it, if one did (s).
    pub braked_s: Option<f64>,
    /// When a suspend froze it and when it was taken up again (`None`: still frozen at the end) (s).
    pub pauses: Vec<(f64, Option<f64>)>,
}

/// The cable lengths over a dry run's timeline at each of `times` (s): before the first line, the first line's
/// start; during a line, its plan at the line's own time (its clock held while it is frozen); a braked line
/// brakes at the plan's acceleration from the instant it was braked to rest; after a line, its last lengths
/// until the next one starts. `None` where a line cannot be planned.
pub fn timeline_lengths(
    design: &dyn RobotDesign,
    limits: &MotionLimits,
    lines: &[TimelineLine],
    times: &[f64],
) -> Vec<Option<PerCable<f64>>> {
    // Each line's plan, braked where the dry run braked it.
    let plans: Vec<Option<LinePlan<'_>>> = lines.iter().map(|line| line_plan(design, limits, line)).collect();
    times
        .iter()
        .map(|&t| {
            let current = lines.iter().rposition(|line| line.start_s <= t);
            let (line, plan) = match current {
                Some(k) => (&lines[k], plans[k].as_ref()?),
                None => (lines.first()?, plans.first()?.as_ref()?),
            };
            let own = if current.is_some() { own_time(line, t) } else { 0.0 };
            design.inverse(&plan.motion_at(own).0).ok()
        })
        .collect()
}

/// A dry run's line as the robot carries it out: its plan, braked from the setpoint of the braking instant
/// (on the line's own clock) to rest at the plan's acceleration if the dry run braked it. `None` if it cannot
/// be planned.
fn line_plan<'a>(design: &'a dyn RobotDesign, limits: &MotionLimits, line: &TimelineLine) -> Option<LinePlan<'a>> {
    let mut plan = LinePlan::new(design, &line.from, &line.to, limits).ok()?;
    if let Some(braked) = line.braked_s {
        let own = own_time(line, braked);
        let dt = 1.0 / limits.rate_hz;
        // The line streams up to the setpoint of the braking instant, then brakes from it.
        let taken = (own / dt).round() as usize + 1;
        plan.by_ref().take(taken).for_each(drop);
        plan.stop();
    }
    Some(plan)
}

/// Where a dry run's motion takes the platform, as the page resolves it (a saved position's name, a move by).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DryRunTarget {
    /// A straight line to this point (m).
    Line(Vec3),
    /// Something that is not a line of the platform (a coil's turns), taking this long (s).
    Other { seconds: f64 },
}

/// The simulated host of a program's dry run with the robot's planner: each motion a line from where the
/// platform is when it starts, as the server carries it out. A motion started while the previous line still
/// runs or brakes waits for the platform to be still (the server's next motion waits for the last one's task),
/// and starts from where that line came to rest — after a brake, the point where the brake stopped the
/// platform, not the braked line's target.
pub struct PlannedDryRun<'a, R> {
    design: &'a dyn RobotDesign,
    limits: MotionLimits,
    resolve: R,
    start: Vec3,
    /// Where the platform comes to rest after the last line, and when (s, the dry run's clock).
    at: Vec3,
    free_at_s: f64,
    /// Each motion's line in [`crate::reactive::DryRun::moves`]' order (`None`: not a line, or not plannable).
    lines: Vec<Option<TimelineLine>>,
}

impl<'a, R: FnMut(&crate::reactive::Motion, &Vec3) -> DryRunTarget> PlannedDryRun<'a, R> {
    /// A dry run from `start`; `resolve` says where a motion goes from a point.
    pub fn new(design: &'a dyn RobotDesign, limits: MotionLimits, start: Vec3, resolve: R) -> Self {
        Self {
            design,
            limits,
            resolve,
            start,
            at: start,
            free_at_s: 0.0,
            lines: Vec::new(),
        }
    }

    /// Each motion's line, in the order the motions started.
    pub fn lines(&self) -> &[Option<TimelineLine>] {
        &self.lines
    }

    /// The platform's path: the start, then where each line came to rest (its target, or where it was braked).
    pub fn path(&self) -> Vec<Vec3> {
        let mut path = vec![self.start];
        for line in self.lines.iter().flatten() {
            if let Some(plan) = line_plan(self.design, &self.limits, line) {
                let end = plan.summary().end;
                if path.last() != Some(&end) {
                    path.push(end);
                }
            }
        }
        path
    }

    /// Whether `index` is the last line started (the one the platform's rest depends on).
    fn is_last_line(&self, index: usize) -> bool {
        self.lines.iter().rposition(Option::is_some) == Some(index)
    }
}

impl<R: FnMut(&crate::reactive::Motion, &Vec3) -> DryRunTarget> crate::reactive::DryRunHost for PlannedDryRun<'_, R> {
    fn start(&mut self, index: usize, motion: &crate::reactive::Motion, now_s: f64) -> f64 {
        debug_assert_eq!(index, self.lines.len());
        let to = match (self.resolve)(motion, &self.at) {
            DryRunTarget::Line(to) => to,
            DryRunTarget::Other { seconds } => {
                self.lines.push(None);
                return seconds;
            }
        };
        let wait = (self.free_at_s - now_s).max(0.0);
        let Ok(plan) = LinePlan::new(self.design, &self.at, &to, &self.limits) else {
            // The robot would refuse it: it does not move the platform.
            self.lines.push(None);
            return 0.1;
        };
        let duration = plan.summary().duration_s;
        self.lines.push(Some(TimelineLine {
            from: self.at,
            to,
            start_s: now_s + wait,
            braked_s: None,
            pauses: Vec::new(),
        }));
        self.at = to;
        self.free_at_s = now_s + wait + duration;
        wait + duration
    }

    fn brake(&mut self, index: usize, now_s: f64) {
        let last = self.is_last_line(index);
        let Some(Some(line)) = self.lines.get_mut(index) else {
            return;
        };
        line.braked_s = Some(now_s);
        let line = line.clone();
        if let (true, Some(plan)) = (last, line_plan(self.design, &self.limits, &line)) {
            self.at = plan.summary().end;
            let left = (plan.summary().duration_s - own_time(&line, now_s)).max(0.0);
            self.free_at_s = now_s + left;
        }
    }

    fn pause(&mut self, index: usize, now_s: f64) {
        if let Some(Some(line)) = self.lines.get_mut(index) {
            line.pauses.push((now_s, None));
        }
    }

    fn resume(&mut self, index: usize, now_s: f64) {
        let last = self.is_last_line(index);
        if let Some(Some(line)) = self.lines.get_mut(index) {
            if let Some((from, open @ None)) = line.pauses.last_mut() {
                *open = Some(now_s);
                if last {
                    // Frozen, its end came later by as long.
                    self.free_at_s += (now_s - from.max(line.start_s)).max(0.0);
                }
            }
        }
    }
}

/// A line's own time at `t` on the dry run's clock: the time since it started less the time it was frozen.
fn own_time(line: &TimelineLine, t: f64) -> f64 {
    let frozen: f64 = line
        .pauses
        .iter()
        .map(|&(from, to)| {
            let to = to.unwrap_or(f64::INFINITY).min(t);
            (to - from.max(line.start_s)).max(0.0)
        })
        .sum();
    (t - line.start_s - frozen).max(0.0)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::planner::Setpoint;
    use crate::point::vec3;
    use crate::statics::{unit_vectors, StaticsConfig};
    use crate::suspended::{SuspendedConfig, SuspendedDesign};
    use crate::winch::Direction;

    fn design() -> SuspendedDesign {
        SuspendedDesign::new(SuspendedConfig::default()).unwrap()
    }

    /// A diagonal from near A towards C at 1 m: B and D (the other diagonal's coils) are nearest the line
    /// half-way, so both shorten and then lengthen.
    fn from() -> Vec3 {
        vec3(1.0, 1.0, 1.0)
    }
    fn to() -> Vec3 {
        vec3(2.0, 2.0, 1.0)
    }

    fn setpoints(d: &SuspendedDesign, from: &Vec3, to: &Vec3) -> Vec<Setpoint> {
        LinePlan::new(d, from, to, &MotionLimits::default())
            .unwrap()
            .map(Result::unwrap)
            .collect()
    }

    #[test]
    fn at_every_setpoints_time_the_samples_are_the_setpoints_point_and_lengths_and_the_statics_there() {
        let d = design();
        let plan = LinePlan::new(&d, &from(), &to(), &MotionLimits::default()).unwrap();
        let points = setpoints(&d, &from(), &to());
        let times: Vec<f64> = points.iter().map(|s| s.t_s).collect();
        let samples = sample_plan(&d, &plan, &times).unwrap();
        assert_eq!(samples.len(), points.len());
        let weight = StaticsConfig::default().weight_n();
        for (sample, setpoint) in samples.iter().zip(&points) {
            assert!(
                (sample.point - setpoint.point).norm() < 1e-12,
                "{sample:?} {setpoint:?}"
            );
            for i in 0..4 {
                assert!((sample.lengths_m[i] - setpoint.lengths_m[i]).abs() < 1e-12);
            }
            // The tensions are the statics' at the setpoint, and they hold the platform up: Σ tᵢ·uᵢ = m·g·e_z.
            let statics = d.statics(&setpoint.point).unwrap();
            assert_eq!(sample.tensions_n, statics.tensions_n);
            let units = unit_vectors(d.coils(), &setpoint.point).unwrap();
            let force: Vec3 = units.iter().zip(sample.tensions_n.iter()).map(|(u, t)| u * *t).sum();
            assert!((force - vec3(0.0, 0.0, weight)).norm() < 1e-9, "{force:?}");
            assert!(sample.feasible);
        }
    }

    /// The worst gap (counts) between a tick's change of the setpoints' motor counts and the sampled motor speed
    /// integrated over that tick (Simpson's rule on eight sub-intervals).
    fn worst_integration_gap(d: &SuspendedDesign) -> f64 {
        let plan = LinePlan::new(d, &from(), &to(), &MotionLimits::default()).unwrap();
        let points = setpoints(d, &from(), &to());
        let mut worst: f64 = 0.0;
        for pair in points.windows(2) {
            let (t0, t1) = (pair[0].t_s, pair[1].t_s);
            let n = 8;
            let times: Vec<f64> = (0..=n).map(|k| t0 + (t1 - t0) * k as f64 / n as f64).collect();
            let s = sample_plan(d, &plan, &times).unwrap();
            let h = (t1 - t0) / n as f64;
            for i in 0..4 {
                let f = |k: usize| s[k].motor_speeds_counts_s[i];
                let simpson: f64 = (0..n / 2)
                    .map(|j| f(2 * j) + 4.0 * f(2 * j + 1) + f(2 * j + 2))
                    .sum::<f64>()
                    * h
                    / 3.0;
                let counted = (pair[1].motor_steps[i] - pair[0].motor_steps[i]) as f64;
                worst = worst.max((simpson - counted).abs());
            }
        }
        worst
    }

    #[test]
    fn the_motor_speeds_integrate_to_the_setpoints_motor_counts() {
        // Between two setpoints the motor goes from one rounded count to the next: the sampled speed, integrated
        // over the tick, gives that change within the rounding (half a count at each end).
        let d = design();
        let worst = worst_integration_gap(&d);
        assert!(worst <= 1.0 + 1e-6, "{worst}");
        // With spool build-up the gearing changes with the length, and the speeds still add up to the counts.
        let mut config = SuspendedConfig::default();
        for w in &mut config.winches {
            w.build_up_m = 2e-5;
        }
        let built_up = SuspendedDesign::new(config).unwrap();
        let worst = worst_integration_gap(&built_up);
        assert!(worst <= 1.0 + 1e-6, "{worst}");
        // And the speeds are those of a real motion: the fastest motor near the planner's cable speed limit.
        let curves = move_curves(&d, &from(), &to(), &MotionLimits::default()).unwrap();
        let fastest = curves.summary.fastest.unwrap();
        assert!(fastest.value.abs() <= curves.speed_limits_counts_s[fastest.cable] * (1.0 + 1e-9));
        assert!(fastest.value.abs() > 1000.0, "{fastest:?}");
    }

    #[test]
    fn a_reversed_winch_counts_the_other_way() {
        let mut config = SuspendedConfig::default();
        config.winches[2].direction = Direction::Reversed;
        let reversed = SuspendedDesign::new(config).unwrap();
        let d = design();
        let times = plot_times(3.0, 0.5);
        let normal = sample_plan(
            &d,
            &LinePlan::new(&d, &from(), &to(), &MotionLimits::default()).unwrap(),
            &times,
        )
        .unwrap();
        let other = sample_plan(
            &reversed,
            &LinePlan::new(&reversed, &from(), &to(), &MotionLimits::default()).unwrap(),
            &times,
        )
        .unwrap();
        for (a, b) in normal.iter().zip(&other) {
            assert_eq!(a.motor_speeds_counts_s[2], -b.motor_speeds_counts_s[2]);
            assert_eq!(a.motor_speeds_counts_s[0], b.motor_speeds_counts_s[0]);
            assert_eq!(a.cable_speeds_m_s[2], b.cable_speeds_m_s[2]);
        }
    }

    #[test]
    fn b_and_d_shorten_then_lengthen_where_the_setpoints_lengths_are_least() {
        let d = design();
        let plan = LinePlan::new(&d, &from(), &to(), &MotionLimits::default()).unwrap();
        let found = reversals(&d, &plan);
        let names: Vec<usize> = found.iter().map(|r| r.cable).collect();
        assert_eq!(names.len(), 2, "{found:?}");
        assert!(names.contains(&1) && names.contains(&3), "{found:?}");
        // Half-way along a symmetric profile: at half the duration, at the coil's distance from the line.
        let half = plan.summary().duration_s / 2.0;
        let points = setpoints(&d, &from(), &to());
        for r in &found {
            assert!((r.t_s - half).abs() < 1e-6, "{r:?} vs {half}");
            // The setpoints' least length is at the setpoint nearest that time, and within a tick's travel of it.
            let least = points
                .iter()
                .min_by(|a, b| a.lengths_m[r.cable].total_cmp(&b.lengths_m[r.cable]))
                .unwrap();
            assert!((least.t_s - r.t_s).abs() <= 0.02 + 1e-9, "{} vs {}", least.t_s, r.t_s);
            assert!(least.lengths_m[r.cable] >= r.length_m - 1e-12);
            assert!(least.lengths_m[r.cable] - r.length_m < 1e-6);
            // The cable's speed is negative before and positive after.
            let s = sample_plan(&d, &plan, &[r.t_s - 0.1, r.t_s + 0.1]).unwrap();
            assert!(s[0].cable_speeds_m_s[r.cable] < 0.0 && s[1].cable_speeds_m_s[r.cable] > 0.0);
        }
        // A and C do not reverse: A lengthens all the way, C shortens all the way.
        for sample in sample_plan(&d, &plan, &plot_times(2.0 * half, 0.1)[1..])
            .unwrap()
            .iter()
            .take(20)
        {
            assert!(sample.cable_speeds_m_s[0] > 0.0 && sample.cable_speeds_m_s[2] < 0.0);
        }
        // A straight move along x through the centre: no coil's nearest point is inside it.
        let along_x = LinePlan::new(&d, &vec3(1.2, 1.5, 1.0), &vec3(1.8, 1.5, 1.0), &MotionLimits::default()).unwrap();
        assert!(reversals(&d, &along_x).is_empty());
    }

    #[test]
    fn the_plot_has_a_point_every_tenth_of_a_second_and_one_at_the_end() {
        assert_eq!(plot_times(0.0, 0.1), vec![0.0]);
        assert_eq!(plot_times(0.25, 0.1).len(), 4);
        assert_eq!(*plot_times(0.25, 0.1).last().unwrap(), 0.25);
        assert_eq!(plot_times(0.3, 0.1).len(), 4);
        let d = design();
        let curves = move_curves(&d, &from(), &to(), &MotionLimits::default()).unwrap();
        let duration = curves.summary.duration_s;
        assert_eq!(curves.samples.len(), (duration / 0.1).ceil() as usize + 1);
        assert_eq!(curves.samples.last().unwrap().point, to());
        let most = curves.summary.most_tension.unwrap();
        let least = curves.summary.least_tension.unwrap();
        assert!(most.value > least.value && least.value > 0.0, "{most:?} {least:?}");
    }

    #[test]
    fn the_gap_between_measured_and_planned_lengths_is_taken_from_the_plan_itself() {
        let d = design();
        let plan = LinePlan::new(&d, &from(), &to(), &MotionLimits::default()).unwrap();
        let exact: Vec<(f64, Vec<Option<f64>>)> = setpoints(&d, &from(), &to())
            .iter()
            .map(|s| (s.t_s, s.lengths_m.iter().map(|l| Some(*l)).collect()))
            .collect();
        assert!(largest_gap(&d, &plan, &exact).unwrap().unwrap() < 1e-12);
        let mut off = exact.clone();
        off[10].1[2] = off[10].1[2].map(|l| l + 0.0015);
        off[11].1[1] = None;
        let gap = largest_gap(&d, &plan, &off).unwrap().unwrap();
        assert!((gap - 0.0015).abs() < 1e-12, "{gap}");
        assert_eq!(largest_gap(&d, &plan, &[]).unwrap(), None);
    }

    #[test]
    fn a_dry_runs_timeline_holds_between_lines_freezes_a_suspended_one_and_brakes_an_aborted_one() {
        let d = design();
        let limits = MotionLimits::default();
        let duration = LinePlan::new(&d, &from(), &to(), &limits).unwrap().summary().duration_s;
        let l_from = d.inverse(&from()).unwrap();
        let l_to = d.inverse(&to()).unwrap();
        let plain = TimelineLine {
            from: from(),
            to: to(),
            start_s: 1.0,
            braked_s: None,
            pauses: Vec::new(),
        };
        let at = |lines: &[TimelineLine], t: f64| timeline_lengths(&d, &limits, lines, &[t])[0].unwrap();
        // Before the line: its start; long after: its end.
        assert_eq!(at(std::slice::from_ref(&plain), 0.0), l_from);
        assert!((at(std::slice::from_ref(&plain), 1.0 + duration + 5.0)[0] - l_to[0]).abs() < 1e-12);
        // Frozen for 2 s at 2 s: at 3.5 s it is where it was at 2 s.
        let frozen = TimelineLine {
            pauses: vec![(2.0, Some(4.0))],
            ..plain.clone()
        };
        assert_eq!(
            at(std::slice::from_ref(&frozen), 3.5),
            at(std::slice::from_ref(&plain), 2.0)
        );
        assert_eq!(at(&[frozen], 5.0), at(std::slice::from_ref(&plain), 3.0));
        // Braked at 2 s (1 s into the line): it stops short of the target, within half a second of braking.
        let braked = TimelineLine {
            braked_s: Some(2.0),
            ..plain.clone()
        };
        let rest = at(std::slice::from_ref(&braked), 10.0);
        assert!((rest[0] - l_to[0]).abs() > 0.05, "{rest:?} {l_to:?}");
        assert_eq!(at(std::slice::from_ref(&braked), 2.6), rest);
        assert!((at(&[braked], 1.8)[0] - at(&[plain], 1.8)[0]).abs() < 1e-12);
    }
    #[test]
    fn after_a_brake_the_dry_runs_next_line_starts_where_the_brake_stopped_the_platform() {
        use crate::reactive::examples::SQUARE_TOUR;
        use crate::reactive::{compile, dry_run_with, parse_timed_signals, DryRunOptions, Lang, Motion};
        let d = design();
        let limits = MotionLimits::default();
        let home = vec3(1.5, 1.5, 1.0);
        let program = compile(SQUARE_TOUR.source(Lang::En)).unwrap();
        let red = parse_timed_signals("button red at 3 s").unwrap();
        let options = DryRunOptions {
            tick_s: 0.02,
            horizon_s: 60.0,
        };
        let mut host = PlannedDryRun::new(&d, limits, home, |m: &Motion, at: &Vec3| match m {
            Motion::MoveTo { target: [x, y, z] } => DryRunTarget::Line(vec3(*x, *y, *z)),
            Motion::MoveBy { delta: [x, y, z] } => DryRunTarget::Line(at + vec3(*x, *y, *z)),
            _ => DryRunTarget::Other { seconds: 1.0 },
        });
        let run = dry_run_with(&program, &red, &options, &mut host).unwrap();
        assert!(run.ended);
        let lines: Vec<TimelineLine> = host.lines().iter().flatten().cloned().collect();
        assert_eq!(lines.len(), 2, "{lines:?}");
        let (braked, back) = (&lines[0], &lines[1]);
        assert_eq!(braked.braked_s, Some(3.0));
        // Braked part-way to (1.2, 1.2, 1): it came to rest on the line, well short of its target.
        let rest = line_plan(&d, &limits, braked).unwrap().summary().end;
        let corner = vec3(1.2, 1.2, 1.0);
        assert!((rest - corner).norm() > 0.1, "{rest:?}");
        assert!(
            ((rest - home).cross(&(corner - home))).norm() < 1e-9,
            "{rest:?} off the line"
        );
        // The way home starts there, once the platform is still, and the path goes through it.
        assert_eq!(back.from, rest);
        assert_eq!(back.to, home);
        let braking = line_plan(&d, &limits, braked).unwrap().summary().duration_s - own_time(braked, 3.0);
        assert!(braking > 0.0);
        assert!(
            (back.start_s - (3.0 + braking)).abs() < 1e-9,
            "{} vs {}",
            back.start_s,
            3.0 + braking
        );
        assert_eq!(host.path(), vec![home, rest, home]);
        // The dry run waits for that too: the way home arrives after the braking and its own plan.
        let home_move = &run.moves[1];
        let own = LinePlan::new(&d, &rest, &home, &limits).unwrap().summary().duration_s;
        let arrived = home_move.end_s.unwrap();
        assert!(
            arrived >= back.start_s + own - 1e-9 && arrived < back.start_s + own + 0.03,
            "{arrived}"
        );
        // Over the whole timeline no cable length jumps: between two instants none changes by more than the
        // cable speed limit allows.
        let end = run.instants.len() as f64 * options.tick_s;
        let times = plot_times(end, options.tick_s);
        let lengths: Vec<PerCable<f64>> = timeline_lengths(&d, &limits, &lines, &times)
            .into_iter()
            .map(Option::unwrap)
            .collect();
        let step = limits.max_cable_speed_m_s * options.tick_s * (1.0 + 1e-6);
        for (k, pair) in lengths.windows(2).enumerate() {
            for (i, (after, before)) in pair[1].iter().zip(pair[0].iter()).enumerate() {
                let change = (after - before).abs();
                assert!(change <= step, "cable {i} jumps {change} m at {} s", times[k + 1]);
            }
        }
        assert!((lengths.last().unwrap()[0] - d.inverse(&home).unwrap()[0]).abs() < 1e-12);
    }
}
