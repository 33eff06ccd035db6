//! The sensor hub: the one platform phone's stream (validation, the last 60 s, the detector), who it is, the
//! obstacle switch and the last bumps. Every phone goes through it, a WebSocket one or the simulator's.

use super::reaction::{self, Decided};
use super::recording::Recording;
use crate::motion::MotionService;
use cablebot_app::wire::{
    MotionEvent, PlatformAlignment, PlatformBump, PlatformCommandedLine, PlatformCounts, PlatformFrame, PlatformPhone,
    PlatformSample, PlatformState, PlatformThresholds, Role, Said,
};
use cablebot_shared::sensors::{Alignment, Axes, MotionSample, PhoneStream, SampleRefusal, SensorConfig, Signal};
use cablebot_shared::{GeometryError, Vec3};
use std::collections::VecDeque;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};
use tokio::sync::{broadcast, oneshot};

/// Bumps kept for the page, the newest last.
pub const MAX_BUMPS: usize = 20;
/// The client id the simulator's virtual phone goes by.
pub const SIMULATED_CLIENT: &str = "simulated";
/// Samples the plot gets without `since_ms` (s).
const DEFAULT_PLOT_S: f64 = 5.0;
/// Most samples one `GET /api/platform` returns (the newest).
pub const MAX_PLOT_SAMPLES: usize = 1500;

/// One platform phone's connection; a reconnection is a new one.
pub type Connection = u64;

/// Shared by the routes, the WebSocket tasks, the simulated phone and the silence watch; cheap to clone.
#[derive(Clone)]
pub struct Hub {
    inner: Arc<Inner>,
}

struct Inner {
    service: MotionService,
    config: SensorConfig,
    /// The server's clock for every `at_ms`.
    epoch: Instant,
    state: Mutex<State>,
    /// Every edge with whether a running program got it (the simulator's `signal` waits for its knock's bump).
    edges: broadcast::Sender<Edge>,
    /// The simulated phone's knock requests, when it lies on the platform.
    knocks: Mutex<Option<Arc<std::sync::atomic::AtomicUsize>>>,
}

#[derive(Default)]
struct State {
    phone: Option<Phone>,
    next_connection: Connection,
    designated: Option<String>,
    obstacle: bool,
    malformed: u64,
    second_phone: u64,
    bumps: VecDeque<PlatformBump>,
    /// The last accepted sample, or the claim before the first: what the silence watch measures from.
    last_heard: Option<Instant>,
    /// How the connected phone lies on the platform, once aligned; forgotten when it leaves.
    alignment: Option<Aligned>,
    /// The recording for the CSV export (kept after it stops, until the next one starts).
    recording: Recording,
}

/// An alignment, and the connection of the phone it belongs to.
struct Aligned {
    connection: Connection,
    alignment: Alignment,
    at_ms: f64,
}

struct Phone {
    connection: Connection,
    client: String,
    simulated: bool,
    stream: PhoneStream,
    /// Tells the phone's WebSocket task to close, and why.
    kick: Option<oneshot::Sender<Said>>,
}

/// The samples of a span of time, for the align run.
pub struct RunSamples {
    /// Each sample's time (server clock, ms) and acceleration without gravity (phone frame), oldest first.
    pub samples: Vec<(f64, Vec3)>,
    /// The detector's gravity at rest (phone frame), if known.
    pub gravity: Option<Vec3>,
}

/// An edge of the platform's signals, as it went out.
#[derive(Debug, Clone, Copy)]
pub struct Edge {
    pub signal: Signal,
    /// A running program got it.
    pub delivered: bool,
}

/// A granted claim: the connection, and the channel on which the hub says it is over.
pub struct Claim {
    pub connection: Connection,
    pub kicked: oneshot::Receiver<Said>,
}

/// What became of one message's samples.
#[derive(Debug, Clone)]
pub struct Received {
    pub accepted: usize,
    pub refused: Vec<SampleRefusal>,
    pub counts: PlatformCounts,
}

/// The phone that sent it is no longer the platform phone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotThePhone;

impl Hub {
    /// The hub, its silence watch not yet running ([`crate::platform::start`] starts both); refuses a
    /// configuration that does not validate.
    pub(super) fn new(service: MotionService) -> Result<Self, GeometryError> {
        let config = service.handle().config().get().platform;
        config.validate()?;
        let hub = Self {
            inner: Arc::new(Inner {
                service,
                config,
                epoch: Instant::now(),
                state: Mutex::new(State::default()),
                edges: broadcast::channel(64).0,
                knocks: Mutex::new(None),
            }),
        };
        Ok(hub)
    }

    fn state(&self) -> MutexGuard<'_, State> {
        self.inner.state.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    pub fn service(&self) -> &MotionService {
        &self.inner.service
    }

    pub fn config(&self) -> &SensorConfig {
        &self.inner.config
    }

    /// The server's clock (ms since the hub started).
    pub fn now_ms(&self) -> f64 {
        self.inner.epoch.elapsed().as_secs_f64() * 1000.0
    }

    /// An instant on the server's clock (ms).
    pub fn ms_of(&self, instant: Instant) -> f64 {
        match instant.checked_duration_since(self.inner.epoch) {
            Some(after) => after.as_secs_f64() * 1000.0,
            None => -(self.inner.epoch.duration_since(instant).as_secs_f64() * 1000.0),
        }
    }

    /// The instant of a time on the server's clock (ms); times before the hub started are its start.
    pub fn instant_of(&self, at_ms: f64) -> Instant {
        self.inner.epoch + Duration::from_secs_f64((at_ms / 1000.0).clamp(0.0, 1e9))
    }

    /// The platform phone's connection now, if one is on the platform.
    pub fn phone_connection(&self) -> Option<Connection> {
        self.state().phone.as_ref().map(|phone| phone.connection)
    }

    /// The samples of the phone of `connection` taken between `from_ms` and `to_ms` (server clock): their time
    /// and acceleration without gravity (phone frame), with the detector's gravity at rest, if known. None
    /// when that phone is no longer the platform phone.
    pub fn samples_between(&self, connection: Connection, from_ms: f64, to_ms: f64) -> Option<RunSamples> {
        let state = self.state();
        let phone = state.phone.as_ref().filter(|phone| phone.connection == connection)?;
        let reference = phone.stream.detector().reference();
        let clock = phone.stream.clock();
        let samples = phone
            .stream
            .ring()
            .last_seconds(self.inner.config.history.span_s)
            .filter_map(|valid| {
                let sample = valid.sample();
                let at_ms = clock.to_server_ms(sample.t_ms)?;
                let measured = sample.dynamic_acceleration(reference.as_ref())?;
                (from_ms..=to_ms).contains(&at_ms).then_some((at_ms, measured))
            })
            .collect();
        Some(RunSamples {
            samples,
            gravity: reference,
        })
    }

    /// Keeps the alignment of the phone of `connection` and tells every client; none if that phone left
    /// meanwhile.
    pub fn set_alignment(&self, connection: Connection, alignment: Alignment) -> Option<PlatformAlignment> {
        let mut state = self.state();
        if state.phone.as_ref().map(|phone| phone.connection) != Some(connection) {
            return None;
        }
        let at_ms = self.now_ms();
        let aligned = Aligned {
            connection,
            alignment,
            at_ms,
        };
        let summary = summary(&aligned);
        state.alignment = Some(aligned);
        drop(state);
        tracing::info!(
            yaw_deg = summary.yaw_deg,
            tilt_deg = summary.tilt_deg,
            "platform phone aligned"
        );
        self.inner
            .service
            .handle()
            .publish(MotionEvent::PlatformAligned(summary));
        Some(summary)
    }

    /// Starts a new recording (the old one dropped) of the phone on the platform, in the axes of its
    /// alignment if it has one, or stops the one running.
    pub fn set_recording(&self, on: bool) -> Result<(), Said> {
        let mut state = self.state();
        if !on {
            state.recording.stop();
            return Ok(());
        }
        let Some(phone) = &state.phone else {
            return Err(Said::NoPlatformPhone);
        };
        let rotation = alignment_of(&state, phone.connection).map(|aligned| aligned.phone_to_robot);
        let most = self.inner.config.limits.max_samples_per_s as usize * super::recording::MAX_RECORD_S;
        state.recording = Recording::start(rotation, most);
        Ok(())
    }

    /// The recording as CSV, and the axes of its measured columns.
    pub fn recording_csv(&self) -> (String, PlatformFrame) {
        let state = self.state();
        (state.recording.csv(), state.recording.summary().frame)
    }

    /// Makes `client` the platform phone, or says why not: another phone is (the same device connecting
    /// again replaces its older connection), or with a teacher PIN the teacher designated another device.
    pub fn claim(&self, client: &str, role: Role, simulated: bool) -> Result<Claim, Said> {
        let mut state = self.state();
        let refused = |state: &mut State, said: Said| {
            state.second_phone = state.second_phone.saturating_add(1);
            Err(said)
        };
        if !simulated && role != Role::Demo && state.designated.as_deref() != Some(client) {
            return refused(&mut state, Said::PlatformNotDesignated);
        }
        if let Some(phone) = &state.phone {
            if phone.simulated && !simulated {
                return refused(&mut state, Said::SimulatedPhoneOnPlatform);
            }
            if phone.client != client {
                let client = phone.client.clone();
                return refused(&mut state, Said::PlatformTaken { client });
            }
        }
        if let Some(mut old) = state.phone.take() {
            if let Some(kick) = old.kick.take() {
                let _ = kick.send(Said::PlatformReplaced);
            }
        }
        let stream = PhoneStream::new(&self.inner.config).map_err(|error| Said::Detail {
            text: error.to_string(),
        })?;
        let (kick, kicked) = oneshot::channel();
        state.next_connection += 1;
        let connection = state.next_connection;
        state.phone = Some(Phone {
            connection,
            client: client.to_string(),
            simulated,
            stream,
            kick: Some(kick),
        });
        // A new phone (or the same one reconnecting, perhaps picked up meanwhile) lies some new way.
        state.alignment = None;
        state.recording.stop();
        state.last_heard = Some(Instant::now());
        drop(state);
        tracing::info!(client, simulated, "platform phone connected");
        self.inner.service.handle().publish(MotionEvent::PlatformPhone {
            connected: true,
            client: client.to_string(),
            simulated,
        });
        Ok(Claim { connection, kicked })
    }

    /// The phone of `connection` left: its stream is forgotten (the bumps and the silence watch's clock stay).
    pub fn leave(&self, connection: Connection) {
        let mut state = self.state();
        let Some(phone) = state.phone.take_if(|phone| phone.connection == connection) else {
            return;
        };
        state.alignment = None;
        state.recording.stop();
        drop(state);
        tracing::info!(client = %phone.client, "platform phone left");
        self.inner.service.handle().publish(MotionEvent::PlatformPhone {
            connected: false,
            client: phone.client,
            simulated: phone.simulated,
        });
    }

    /// Validates and keeps the samples of one message, then acts on the edges they caused (the obstacle stop
    /// first, then the event stream and the running program).
    pub async fn receive(&self, connection: Connection, samples: &[MotionSample]) -> Result<Received, NotThePhone> {
        let (received, decided) = {
            let mut state = self.state();
            let state = &mut *state;
            let phone = state
                .phone
                .as_mut()
                .filter(|phone| phone.connection == connection)
                .ok_or(NotThePhone)?;
            let mut accepted = 0;
            let mut refused = Vec::new();
            let mut edges = Vec::new();
            for sample in samples {
                let (now, now_ms) = (Instant::now(), self.now_ms());
                match phone.stream.receive(sample, now_ms) {
                    Ok(signals) => {
                        accepted += 1;
                        state.last_heard = Some(now);
                        if state.recording.on {
                            let at_ms = phone.stream.clock().to_server_ms(sample.t_ms).unwrap_or(now_ms);
                            let reference = phone.stream.detector().reference();
                            if let Some(measured) = sample.dynamic_acceleration(reference.as_ref()) {
                                let commanded = self.inner.service.handle().commanded_at(self.instant_of(at_ms));
                                state.recording.push(at_ms, measured, commanded);
                            }
                        }
                        edges.extend(signals.into_iter().map(|signal| (signal, now_ms, now)));
                    }
                    Err(refusal) => refused.push(refusal),
                }
            }
            let counts = PlatformCounts {
                samples: phone.stream.counts(),
                malformed: state.malformed,
                second_phone: state.second_phone,
            };
            let decided = reaction::decide(&self.inner.service, state.obstacle, &edges);
            for decision in &decided {
                record(&mut state.bumps, decision);
            }
            (
                Received {
                    accepted,
                    refused,
                    counts,
                },
                decided,
            )
        };
        for decision in decided {
            let done = reaction::carry_out(&self.inner.service, &decision).await;
            if let Some(ms) = done.stop_ms {
                let mut state = self.state();
                if let Some(bump) = state.bumps.iter_mut().rev().find(|bump| bump.at_ms == decision.at_ms) {
                    bump.stop_ms = Some(ms);
                }
            }
            let _ = self.inner.edges.send(Edge {
                signal: decision.signal,
                delivered: done.delivered,
            });
        }
        Ok(received)
    }

    /// Counts a message that held no samples; the counters as they are now.
    pub fn malformed(&self, connection: Connection) -> PlatformCounts {
        let mut state = self.state();
        state.malformed = state.malformed.saturating_add(1);
        counts(&state, connection)
    }

    /// With a teacher PIN, the device that may be the platform phone (`None`: none). A connected phone that is
    /// not that device is told to go.
    pub fn designate(&self, client: Option<String>) {
        let mut state = self.state();
        state.designated = client;
        let stays = match &state.phone {
            Some(phone) => phone.simulated || state.designated.as_deref() == Some(phone.client.as_str()),
            None => true,
        };
        if !stays {
            if let Some(mut phone) = state.phone.take() {
                state.alignment = None;
                state.recording.stop();
                drop(state);
                if let Some(kick) = phone.kick.take() {
                    let _ = kick.send(Said::PlatformUndesignated);
                }
                self.inner.service.handle().publish(MotionEvent::PlatformPhone {
                    connected: false,
                    client: phone.client,
                    simulated: false,
                });
            }
        }
    }

    /// The switch "stop the robot on a bump". Switching it on with no phone on the platform is refused: a
    /// safety that is not there must not look switched on.
    pub fn set_obstacle_stop(&self, on: bool) -> Result<(), Said> {
        let mut state = self.state();
        if on && state.phone.is_none() {
            return Err(Said::NoPlatformPhone);
        }
        let changed = state.obstacle != on;
        state.obstacle = on;
        drop(state);
        if changed {
            tracing::info!(on, "obstacle stop switched");
            self.inner.service.handle().publish(MotionEvent::ObstacleStop { on });
        }
        Ok(())
    }

    /// The switch, and how long the platform has been silent (s) — for the silence watch.
    pub fn watch(&self) -> (bool, f64) {
        let state = self.state();
        let silent = state
            .last_heard
            .map_or_else(|| self.inner.epoch.elapsed(), |heard| heard.elapsed());
        (state.obstacle, silent.as_secs_f64())
    }

    /// Every edge from now on.
    pub fn edges(&self) -> broadcast::Receiver<Edge> {
        self.inner.edges.subscribe()
    }

    /// The simulated phone's knock requests, set when it lies on the platform.
    pub fn set_knocks(&self, knocks: Arc<std::sync::atomic::AtomicUsize>) {
        *self
            .inner
            .knocks
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(knocks);
    }

    /// Whether the simulator's virtual phone feeds the hub.
    pub fn has_simulated_phone(&self) -> bool {
        self.inner
            .knocks
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .is_some()
    }

    /// Asks the simulated phone for a knock; false without one.
    pub fn knock(&self) -> bool {
        let knocks = self
            .inner
            .knocks
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        match knocks.as_ref() {
            Some(knocks) => {
                knocks.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                true
            }
            None => false,
        }
    }

    /// What the page shows; the samples after `since_ms` (server clock), or of the last 5 s.
    pub fn snapshot(&self, since_ms: Option<f64>) -> PlatformState {
        let state = self.state();
        let now_ms = self.now_ms();
        let detector = &self.inner.config.detector;
        let mut snapshot = PlatformState {
            now_ms,
            phone: None,
            designated: state.designated.clone(),
            obstacle_stop: state.obstacle,
            counts: counts(&state, 0),
            tilt_deg: None,
            high_pass_m_s2: None,
            shake_rms_m_s2: None,
            thresholds: PlatformThresholds {
                bump_threshold_m_s2: detector.bump_threshold_m_s2,
                tilt_threshold_deg: detector.tilt_threshold_deg,
                shake_rms_m_s2: detector.shake_rms_m_s2,
            },
            bumps: state.bumps.iter().copied().collect(),
            samples: Vec::new(),
            frame: PlatformFrame::Phone,
            alignment: None,
            commanded: Vec::new(),
            recording: state.recording.summary(),
        };
        let since_ms = since_ms.unwrap_or(now_ms - DEFAULT_PLOT_S * 1000.0);
        snapshot.commanded = self
            .inner
            .service
            .handle()
            .commanded_lines(self.instant_of(since_ms))
            .into_iter()
            .map(|line| PlatformCommandedLine {
                start_at_ms: self.ms_of(line.started),
                steps: line.steps(),
            })
            .collect();
        let Some(phone) = &state.phone else {
            return snapshot;
        };
        let rotation = alignment_of(&state, phone.connection).map(|aligned| aligned.phone_to_robot);
        if let Some(aligned) = state.alignment.as_ref().filter(|a| a.connection == phone.connection) {
            snapshot.alignment = Some(summary(aligned));
            snapshot.frame = PlatformFrame::Robot;
        }
        let turn = |axes: Axes| match &rotation {
            Some(rotation) => Axes::from_vector(&(rotation * axes.to_vector())),
            None => axes,
        };
        snapshot.counts = counts(&state, phone.connection);
        let ring = phone.stream.ring();
        snapshot.phone = Some(PlatformPhone {
            client: phone.client.clone(),
            simulated: phone.simulated,
            rate_hz: ring.last_seconds(1.0).count().saturating_sub(1) as f64,
            silent_s: state.last_heard.map_or(0.0, |heard| heard.elapsed().as_secs_f64()),
        });
        if let Some(levels) = phone.stream.detector().levels() {
            snapshot.tilt_deg = levels.tilt_deg;
            snapshot.high_pass_m_s2 = Some(levels.high_pass_m_s2);
            snapshot.shake_rms_m_s2 = Some(levels.shake_rms_m_s2);
        }
        let clock = phone.stream.clock();
        let mut samples: Vec<PlatformSample> = ring
            .last_seconds(self.inner.config.history.span_s)
            .filter_map(|valid| {
                let sample = valid.sample();
                let at_ms = clock.to_server_ms(sample.t_ms)?;
                (at_ms > since_ms).then_some(PlatformSample {
                    at_ms,
                    t_ms: sample.t_ms,
                    acceleration_including_gravity: turn(sample.acceleration_including_gravity),
                    acceleration: sample.acceleration.map(turn),
                })
            })
            .collect();
        let extra = samples.len().saturating_sub(MAX_PLOT_SAMPLES);
        samples.drain(..extra);
        snapshot.samples = samples;
        snapshot
    }
}

/// The alignment of the phone of `connection`, if it has one.
fn alignment_of(state: &State, connection: Connection) -> Option<&Alignment> {
    state
        .alignment
        .as_ref()
        .filter(|aligned| aligned.connection == connection)
        .map(|aligned| &aligned.alignment)
}

/// What the page and the event say of an alignment.
fn summary(aligned: &Aligned) -> PlatformAlignment {
    let a = &aligned.alignment;
    let m = a.phone_to_robot.matrix();
    PlatformAlignment {
        yaw_deg: a.yaw_deg,
        tilt_deg: a.tilt_deg,
        rms_residual_m_s2: a.rms_residual_m_s2,
        relative_residual: a.relative_residual,
        pairs_used: a.pairs_used,
        phone_to_robot: [0, 1, 2].map(|row| [0, 1, 2].map(|column| m[(row, column)])),
        at_ms: aligned.at_ms,
    }
}

/// The counters of the phone of `connection` (zeros for the samples when it is not the platform phone).
fn counts(state: &State, connection: Connection) -> PlatformCounts {
    PlatformCounts {
        samples: state
            .phone
            .as_ref()
            .filter(|phone| connection == 0 || phone.connection == connection)
            .map(|phone| phone.stream.counts())
            .unwrap_or_default(),
        malformed: state.malformed,
        second_phone: state.second_phone,
    }
}

/// Keeps a bump for the page, or the peak of the one that just ended.
fn record(bumps: &mut VecDeque<PlatformBump>, decision: &Decided) {
    match decision.signal {
        Signal::Bump { magnitude_m_s2, .. } => {
            if bumps.len() >= MAX_BUMPS {
                bumps.pop_front();
            }
            bumps.push_back(PlatformBump {
                at_ms: decision.at_ms,
                magnitude_m_s2,
                peak_m_s2: None,
                stopped_motion: decision.stop.is_some(),
                stop_ms: None,
            });
        }
        Signal::BumpEnded { peak_m_s2, .. } => {
            if let Some(last) = bumps.back_mut().filter(|last| last.peak_m_s2.is_none()) {
                last.peak_m_s2 = Some(peak_m_s2);
            }
        }
        _ => {}
    }
}
