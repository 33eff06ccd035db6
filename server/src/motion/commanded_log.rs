//! What the planner commanded lately: every streamed line's acceleration steps with the instant it started,
//! braked where the planner braked it and cut where it was stopped. The platform phone's plot draws it under
//! the measured acceleration; the recording and the align run pair it with the phone's samples.
//!
//! On the clock of the setpoints as they really went out: a loaded server sends some late (the ticks wait), and
//! the platform then follows the plan late, so the plan's own time would drift from the motion by as much. Each
//! line keeps when each setpoint went out, and maps plan time to the wall clock through them.

use cablebot_shared::sensors::{AccelStep, CommandedAcceleration};
use cablebot_shared::{LinePlanSummary, Vec3};
use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// Lines kept: more than a minute of the shortest moves (a hold-to-jog is one line per press).
const MAX_LINES: usize = 256;
/// Lines that ended longer ago than this are forgotten (the phone's history is a minute).
const KEEP: Duration = Duration::from_secs(90);

/// One streamed line's commanded acceleration.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandedLine {
    /// When its first setpoint went out.
    pub started: Instant,
    acceleration: CommandedAcceleration,
    /// The setpoint period (s).
    dt: f64,
    /// When each setpoint went out (s since `started`): the k-th starts the motion from plan time k·dt to
    /// (k + 1)·dt.
    sent_s: Vec<f64>,
    /// Stopped this long after its start (an emergency stop, a fault): the drives brake on their own from
    /// there, which the planner no longer commands.
    cut_s: Option<f64>,
}

impl CommandedLine {
    /// The steps (wall-clock time since `started`, robot frame), none past the cut.
    pub fn steps(&self) -> Vec<AccelStep> {
        let cut = self.cut_s.unwrap_or(f64::INFINITY);
        self.acceleration
            .steps()
            .iter()
            .map(|step| AccelStep {
                from_s: self.wall_of(step.from_s),
                to_s: self.wall_of(step.to_s).min(cut),
                ..*step
            })
            .filter(|step| step.from_s < step.to_s)
            .collect()
    }

    /// The commanded acceleration at `at` (robot frame, m/s²); zero outside the line.
    pub fn at(&self, at: Instant) -> Vec3 {
        let Some(wall) = at.checked_duration_since(self.started).map(|d| d.as_secs_f64()) else {
            return Vec3::zeros();
        };
        if self.cut_s.is_some_and(|cut| wall >= cut) {
            return Vec3::zeros();
        }
        self.acceleration.at(self.plan_time(wall))
    }

    /// When it came (or comes) to rest.
    pub fn ends(&self) -> Instant {
        let duration = self
            .cut_s
            .unwrap_or(f64::INFINITY)
            .min(self.wall_of(self.acceleration.duration_s()));
        self.started + Duration::from_secs_f64(duration.max(0.0))
    }

    /// The plan's time at `wall` s after the start: from the last setpoint sent by then, the motion towards
    /// the next one (which takes a period; a drive whose next setpoint is late waits there).
    fn plan_time(&self, wall: f64) -> f64 {
        let sent = self.sent_s.partition_point(|&s| s <= wall);
        let Some(last) = sent.checked_sub(1) else {
            return wall;
        };
        let since = wall - self.sent_s[last];
        let since = if sent < self.sent_s.len() {
            since.min(self.dt)
        } else {
            since
        };
        last as f64 * self.dt + since
    }

    /// When the plan's time `t` s came (or comes, at the plan's pace after the last setpoint sent).
    fn wall_of(&self, t: f64) -> f64 {
        if t <= 0.0 || self.sent_s.is_empty() {
            return t;
        }
        let k = ((t / self.dt).floor() as usize).min(self.sent_s.len() - 1);
        self.sent_s[k] + (t - k as f64 * self.dt)
    }
}

/// The recent lines, oldest first; each has an id so the streaming task can amend its own.
#[derive(Debug, Default)]
pub(super) struct CommandedLog {
    lines: VecDeque<(u64, CommandedLine)>,
    next_id: u64,
}

impl CommandedLog {
    /// A line with setpoints every `dt` s starts now; its id.
    pub fn begin(&mut self, summary: &LinePlanSummary, dt: f64) -> u64 {
        let now = Instant::now();
        while self.lines.len() >= MAX_LINES || self.lines.front().is_some_and(|(_, line)| line.ends() + KEEP < now) {
            self.lines.pop_front();
        }
        self.next_id += 1;
        self.lines.push_back((
            self.next_id,
            CommandedLine {
                started: now,
                acceleration: CommandedAcceleration::for_line(summary),
                dt,
                sent_s: Vec::new(),
                cut_s: None,
            },
        ));
        self.next_id
    }

    /// The planner braked line `id` from the setpoint at `t_s` (as `LinePlan::stop` does).
    pub fn brake(&mut self, id: u64, t_s: f64) {
        if let Some(line) = self.line(id) {
            line.acceleration = line.acceleration.stopped_at(t_s);
        }
    }

    /// The next setpoint of line `id` goes out now.
    pub fn sent(&mut self, id: u64) {
        if let Some(line) = self.line(id) {
            line.sent_s.push(line.started.elapsed().as_secs_f64());
        }
    }

    /// Line `id` was stopped now.
    pub fn cut(&mut self, id: u64) {
        if let Some(line) = self.line(id) {
            line.cut_s = Some(line.started.elapsed().as_secs_f64());
        }
    }

    fn line(&mut self, id: u64) -> Option<&mut CommandedLine> {
        self.lines
            .iter_mut()
            .rev()
            .find(|(line_id, _)| *line_id == id)
            .map(|(_, line)| line)
    }

    /// The lines still moving at or after `since`, oldest first.
    pub fn lines_since(&self, since: Instant) -> Vec<CommandedLine> {
        self.lines
            .iter()
            .filter(|(_, line)| line.ends() >= since)
            .map(|(_, line)| line.clone())
            .collect()
    }

    /// The plan time now of the last line, if it began at or after `since` (the running motion's announcement):
    /// where along its plan the drives are, on the clock of its setpoints as they went out.
    pub fn plan_time_since(&self, since: Instant) -> Option<f64> {
        let (_, line) = self.lines.back()?;
        (line.started >= since).then(|| line.plan_time(line.started.elapsed().as_secs_f64()))
    }

    /// What the planner commanded at `at` (robot frame, m/s²): zero when no line ran.
    pub fn at(&self, at: Instant) -> Vec3 {
        self.lines
            .iter()
            .rev()
            .find(|(_, line)| line.started <= at)
            .map_or_else(Vec3::zeros, |(_, line)| line.at(at))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cablebot_shared::{vec3, LinePlan, MotionLimits, SuspendedConfig, SuspendedDesign};

    /// The plan of the default robot's line from (1, 1.5, 1) along x to `to_x`, at the default limits.
    fn line_along_x(to_x: f64) -> LinePlanSummary {
        let design = SuspendedDesign::new(SuspendedConfig::default()).unwrap();
        let plan = LinePlan::new(
            &design,
            &vec3(1.0, 1.5, 1.0),
            &vec3(to_x, 1.5, 1.0),
            &MotionLimits::default(),
        )
        .unwrap();
        *plan.summary()
    }

    #[test]
    fn a_cut_line_commands_nothing_after_its_cut_and_a_braked_one_brakes_early() {
        let plan = line_along_x(2.0);
        let mut log = CommandedLog::default();
        let id = log.begin(&plan, 0.02);
        let full = log.line(id).unwrap().clone();
        assert_eq!(full.steps().len(), 2);
        let started = full.started;
        assert!((full.at(started + Duration::from_millis(100)).x - plan.accel_m_s2).abs() < 1e-12);
        log.brake(id, 1.0);
        let braked = log.line(id).unwrap().clone();
        // Braked at 1 s at cruise speed 0.1 m/s: 0.5 s of braking, ending at 1.5 s instead of 10.5 s.
        assert!((braked.ends() - started).as_secs_f64() < 1.6, "{braked:?}");
        log.cut(id);
        let cut = log.line(id).unwrap();
        assert!(cut.steps().iter().all(|step| step.to_s <= cut.cut_s.unwrap()));
        assert_eq!(cut.at(started + Duration::from_secs(5)), Vec3::zeros());
    }

    #[test]
    fn late_setpoints_delay_the_commanded_steps_as_they_delayed_the_motion() {
        let plan = line_along_x(1.05);
        let dt = 0.02;
        let mut line = CommandedLine {
            started: Instant::now(),
            acceleration: CommandedAcceleration::for_line(&plan),
            dt,
            sent_s: Vec::new(),
            cut_s: None,
        };
        // 5 cm at the default limits: 0.5 s speeding up, 0.5 s braking. The 11th setpoint goes out 0.1 s late,
        // and every one after it as late.
        line.sent_s = (0..50)
            .map(|k| k as f64 * dt + if k >= 10 { 0.1 } else { 0.0 })
            .collect();
        let steps = line.steps();
        assert!(
            (steps[0].from_s - 0.0).abs() < 1e-12 && (steps[0].to_s - 0.6).abs() < 1e-9,
            "{steps:?}"
        );
        assert!(
            (steps[1].from_s - 0.6).abs() < 1e-9 && (steps[1].to_s - 1.1).abs() < 1e-9,
            "{steps:?}"
        );
        let at = |wall: f64| line.at(line.started + Duration::from_secs_f64(wall)).x;
        // Still speeding up at 0.55 s of wall time (plan time 0.45 s), braking at 0.65 s; the wait itself (the
        // drive at its 11th setpoint from 0.22 to 0.30 s) is plan time 0.2 s.
        assert!(at(0.55) > 0.1 && at(0.65) < -0.1);
        assert!((line.plan_time(0.25) - 0.2).abs() < 1e-9 && (line.plan_time(0.31) - 0.21).abs() < 1e-9);
        assert!((line.ends() - line.started).as_secs_f64() > 1.09);
    }

    #[test]
    fn the_running_lines_plan_time_lags_the_wall_clock_by_its_late_start_and_not_an_earlier_lines() {
        let plan = line_along_x(2.0);
        let announced = Instant::now() - Duration::from_secs(1);
        let mut log = CommandedLog::default();
        let id = log.begin(&plan, 0.02);
        // Its first setpoint went out 0.3 s after the move was announced (the drives engaged first), one every
        // 20 ms since: 1 s after the announcement the drives are 0.7 s along the plan, not 1 s.
        let line = log.line(id).unwrap();
        line.started = announced;
        line.sent_s = (0..60).map(|k| 0.3 + k as f64 * 0.02).collect();
        let t = log.plan_time_since(announced).unwrap();
        assert!((0.7..0.72).contains(&t), "{t}");
        // A move announced after the last line began has no line of its own yet.
        assert_eq!(log.plan_time_since(Instant::now()), None);
    }
}
