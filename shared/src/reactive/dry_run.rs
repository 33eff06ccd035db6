//! A program run against a list of timed input signals with a simulated host, without a robot: what the
//! browser shows while a student types (the chronogram, the active lines, the moves planned).
//!
//! The simulated host starts each motion when told, takes the duration the caller's closure gives (so the
//! app can plug in the real planner), reports `arrived` when that many instants have passed, holds the time
//! left while a motion is paused and forgets a braked one.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::ast::{Motion, Signal, Span};
use super::check::CheckedProgram;
use super::command::{Command, MotionId};
use super::machine::{Inputs, Machine, RuntimeError, SignalValue, VariableValue, DEFAULT_TICK_S};
use super::step::instants;

/// Longest dry run: an hour of program time.
pub const MAX_HORIZON_S: f64 = 3_600.0;

/// An input signal at a time from the start (`bump at 1.2 s`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimedSignal {
    /// Seconds from the start; it is present in the instant nearest to it.
    pub at_s: f64,
    /// The signal.
    pub signal: Signal,
}

/// How long and how finely to run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DryRunOptions {
    /// Instant length, seconds.
    pub tick_s: f64,
    /// Stop after this much program time if the program has not ended (a `loop` never does).
    pub horizon_s: f64,
}

impl Default for DryRunOptions {
    fn default() -> Self {
        DryRunOptions {
            tick_s: DEFAULT_TICK_S,
            horizon_s: 60.0,
        }
    }
}

/// One instant of the trace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InstantTrace {
    /// Its number, from 0.
    pub instant: u64,
    /// Its time, seconds from the start.
    pub time_s: f64,
    /// The signals present.
    pub present: Vec<Signal>,
    /// The commands to the host.
    pub commands: Vec<Command>,
    /// The statements active after it.
    pub active: Vec<Span>,
    /// The values the signals emitted with one carried.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<SignalValue>,
    /// The variables' values at its end.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub variables: Vec<VariableValue>,
}

/// How a planned move ended in the dry run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MoveOutcome {
    /// It reached its end.
    Arrived,
    /// An abort (or `every`) braked it.
    Braked,
    /// Still going when the dry run stopped.
    Unfinished,
}

/// A motion the program started.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedMove {
    /// Its id.
    pub id: MotionId,
    /// What it does.
    pub motion: Motion,
    /// Its statement's span.
    pub span: Span,
    /// When it started, seconds.
    pub start_s: f64,
    /// When it arrived or was braked.
    pub end_s: Option<f64>,
    /// How it ended.
    pub outcome: MoveOutcome,
}

/// The whole dry run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DryRun {
    /// Every instant, from 0 to the program's end or the horizon.
    pub instants: Vec<InstantTrace>,
    /// The moves, in the order they started.
    pub moves: Vec<PlannedMove>,
    /// The program ended before the horizon.
    pub ended: bool,
    /// A run-time failure (never for a checked program; kept so nothing panics).
    pub error: Option<RuntimeError>,
}

/// Bad dry-run parameters, naming the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DryRunError {
    /// `tick_s` is not a positive finite number.
    #[error("tick_s must be a positive number of seconds (got {0})")]
    Tick(f64),
    /// `horizon_s` is not between 0 and [`MAX_HORIZON_S`].
    #[error("horizon_s must be between 0 and {MAX_HORIZON_S} s (got {0})")]
    Horizon(f64),
    /// An input's time is not between 0 and the horizon.
    #[error("inputs[{index}].at_s must be between 0 and the horizon (got {at_s})")]
    InputTime {
        /// Which input.
        index: usize,
        /// Its time.
        at_s: f64,
    },
}

struct Running {
    left: u32,
    paused: bool,
}

/// The simulated host's robot, as the caller models it: how long each motion takes, and told when the program
/// brakes one, freezes one or takes one up again — so that a motion started after a brake can start where the
/// brake left the platform, not where the braked motion was going.
///
/// `index` is the motion's place in [`DryRun::moves`] (the order the motions started); `now_s` the instant's time.
pub trait DryRunHost {
    /// A motion starts: how long until it arrives (seconds; a value that is not a positive number counts as
    /// one instant).
    fn start(&mut self, index: usize, motion: &Motion, now_s: f64) -> f64;
    /// A running motion is braked and forgotten (an abort, a new `every` round).
    fn brake(&mut self, _index: usize, _now_s: f64) {}
    /// A running motion is frozen on its line (a `suspend`).
    fn pause(&mut self, _index: usize, _now_s: f64) {}
    /// A frozen motion is taken up again.
    fn resume(&mut self, _index: usize, _now_s: f64) {}
}

/// A host that only times the motions, by a closure.
struct Durations<F>(F);

impl<F: FnMut(&Motion) -> f64> DryRunHost for Durations<F> {
    fn start(&mut self, _index: usize, motion: &Motion, _now_s: f64) -> f64 {
        (self.0)(motion)
    }
}

/// Runs `program` against `inputs`; `duration_s` says how long each motion takes (seconds; a value that is
/// not a positive number counts as one instant).
pub fn dry_run(
    program: &CheckedProgram,
    inputs: &[TimedSignal],
    options: &DryRunOptions,
    duration_s: impl FnMut(&Motion) -> f64,
) -> Result<DryRun, DryRunError> {
    dry_run_with(program, inputs, options, &mut Durations(duration_s))
}

/// Runs `program` against `inputs` with `host` timing the motions and told of their brakes, freezes and resumes.
pub fn dry_run_with(
    program: &CheckedProgram,
    inputs: &[TimedSignal],
    options: &DryRunOptions,
    host: &mut dyn DryRunHost,
) -> Result<DryRun, DryRunError> {
    let tick = options.tick_s;
    let mut machine = Machine::new(program, tick).map_err(|_| DryRunError::Tick(tick))?;
    if !(options.horizon_s.is_finite() && (0.0..=MAX_HORIZON_S).contains(&options.horizon_s)) {
        return Err(DryRunError::Horizon(options.horizon_s));
    }
    let last = (options.horizon_s / tick).round() as u64;
    let mut timed: BTreeMap<u64, Vec<Signal>> = BTreeMap::new();
    for (index, input) in inputs.iter().enumerate() {
        if !(input.at_s.is_finite() && (0.0..=options.horizon_s).contains(&input.at_s)) {
            return Err(DryRunError::InputTime {
                index,
                at_s: input.at_s,
            });
        }
        timed
            .entry((input.at_s / tick).round() as u64)
            .or_default()
            .push(input.signal.clone());
    }

    let mut run = DryRun {
        instants: Vec::new(),
        moves: Vec::new(),
        ended: false,
        error: None,
    };
    let mut running: BTreeMap<MotionId, Running> = BTreeMap::new();
    let mut index_of: BTreeMap<MotionId, usize> = BTreeMap::new();
    for k in 0..=last {
        let now = k as f64 * tick;
        let mut arrived = Vec::new();
        for (id, motion) in running.iter_mut() {
            if !motion.paused {
                motion.left = motion.left.saturating_sub(1);
                if motion.left == 0 {
                    arrived.push(*id);
                }
            }
        }
        for id in &arrived {
            running.remove(id);
            if let Some(m) = index_of.get(id).and_then(|&i| run.moves.get_mut(i)) {
                m.end_s = Some(now);
                m.outcome = MoveOutcome::Arrived;
            }
        }
        let signals = timed.remove(&k).unwrap_or_default();
        let reaction = machine.react(&Inputs { signals, arrived });
        for command in &reaction.commands {
            match command {
                Command::Start { id, motion, span, .. } => {
                    let seconds = host.start(run.moves.len(), motion, now);
                    let left = if seconds.is_finite() && seconds > 0.0 {
                        instants(seconds, tick)
                    } else {
                        1
                    };
                    running.insert(*id, Running { left, paused: false });
                    index_of.insert(*id, run.moves.len());
                    run.moves.push(PlannedMove {
                        id: *id,
                        motion: motion.clone(),
                        span: *span,
                        start_s: now,
                        end_s: None,
                        outcome: MoveOutcome::Unfinished,
                    });
                }
                Command::Brake { id } => {
                    let was_running = running.remove(id).is_some();
                    if let Some(&i) = index_of.get(id) {
                        if let Some(m) = run.moves.get_mut(i) {
                            m.end_s = Some(now);
                            m.outcome = MoveOutcome::Braked;
                        }
                        if was_running {
                            host.brake(i, now);
                        }
                    }
                }
                Command::Pause { id } | Command::Resume { id } => {
                    let pause = matches!(command, Command::Pause { .. });
                    if let Some(m) = running.get_mut(id) {
                        let changed = m.paused != pause;
                        m.paused = pause;
                        if let (true, Some(&i)) = (changed, index_of.get(id)) {
                            if pause {
                                host.pause(i, now);
                            } else {
                                host.resume(i, now);
                            }
                        }
                    }
                }
            }
        }
        run.instants.push(InstantTrace {
            instant: reaction.instant,
            time_s: now,
            present: reaction.present,
            commands: reaction.commands,
            active: reaction.active,
            values: reaction.values,
            variables: reaction.variables,
        });
        if reaction.ended {
            run.ended = reaction.error.is_none();
            run.error = reaction.error;
            break;
        }
    }
    Ok(run)
}
