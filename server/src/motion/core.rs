//! The core: what every motion shares and nothing but the engine touches — the drives, the geometry, the
//! limits, the configuration, the one motion lock, the emergency stop's counter and reason, the published
//! state and events, the running motion's line, the last lengths and the commanded log. No kind of motion has
//! a slot here: each keeps its own state, and shows it through a [`Panel`].

use super::coils::Coil;
use super::commanded_log::CommandedLog;
use super::lock::MotionLock;
use super::panel::Panel;
use crate::config::ConfigStore;
use cablebot_app::wire::{MotionEvent, RobotState, Said};
use cablebot_shared::{MotionLimits, SuspendedDesign, Vec3};
use std::sync::{Arc, Mutex, MutexGuard, RwLock};
use std::time::Instant;
use tokio::sync::{broadcast, watch};

/// What the state tells every client about the running motion.
#[derive(Debug, Clone, Copy)]
pub(super) struct Running {
    pub started: Instant,
    /// Planned duration, seconds (0 for "until stopped").
    pub duration_s: f64,
    /// Start and target of a straight-line motion.
    pub line: Option<(Vec3, Vec3)>,
}

pub(super) struct Core {
    pub coils: Vec<Coil>,
    /// The geometry every motion and the monitor use; replaced (under the motion lock) when the coil
    /// coordinates change. Readers clone the `Arc` and never hold the lock across an await.
    pub design: RwLock<Arc<SuspendedDesign>>,
    pub limits: MotionLimits,
    pub config: ConfigStore,
    pub lock: MotionLock,
    /// Bumped by every emergency stop; running motions watch it.
    pub stops: watch::Sender<u64>,
    /// Why the last emergency stop came (the STOP button, a bump on the platform…): what a stopped motion says.
    pub stop_reason: Mutex<Said>,
    pub state: watch::Sender<RobotState>,
    pub events: broadcast::Sender<MotionEvent>,
    /// The running motion's start, planned duration and line, for its progress and every client's preview.
    pub running: Mutex<Option<Running>>,
    /// The configuration's `last_lengths`, kept here too so the monitor never waits for a file write.
    pub last_lengths: Mutex<Option<Vec<f64>>>,
    /// The commanded acceleration of the recent lines (the platform phone compares with it).
    pub commanded: Mutex<CommandedLog>,
    /// What the kinds of motion add to the published state.
    pub panels: RwLock<Vec<Arc<dyn Panel>>>,
}

impl Core {
    pub fn new(coils: Vec<Coil>, design: SuspendedDesign, limits: MotionLimits, config: ConfigStore) -> Self {
        let last_lengths = config.get().last_lengths;
        Self {
            coils,
            design: RwLock::new(Arc::new(design)),
            limits,
            config,
            lock: MotionLock::default(),
            stops: watch::channel(0).0,
            stop_reason: Mutex::new(Said::EmergencyStop),
            state: watch::channel(RobotState::default()).0,
            events: broadcast::channel(256).0,
            running: Mutex::new(None),
            last_lengths: Mutex::new(last_lengths),
            commanded: Mutex::new(CommandedLog::default()),
            panels: RwLock::new(Vec::new()),
        }
    }

    /// Why the last emergency stop came, as every motion it ended says it.
    pub fn stop_said(&self) -> Said {
        lock(&self.stop_reason).clone()
    }

    pub fn design(&self) -> Arc<SuspendedDesign> {
        self.design
            .read()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .clone()
    }

    /// Replaces the geometry (the caller holds the motion lock).
    pub fn set_design(&self, design: SuspendedDesign) {
        *self.design.write().unwrap_or_else(|poisoned| poisoned.into_inner()) = Arc::new(design);
    }

    pub fn set_running(&self, running: Option<Running>) {
        *lock(&self.running) = running;
    }

    pub fn commanded(&self) -> MutexGuard<'_, CommandedLog> {
        lock(&self.commanded)
    }

    pub fn panels(&self) -> Vec<Arc<dyn Panel>> {
        self.panels
            .read()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .clone()
    }
}

/// A mutex's content, even after a panic elsewhere poisoned it (the data stays valid: every write is whole).
pub(super) fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}
