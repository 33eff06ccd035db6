//! The robot as this browser sees it: one reactive copy of the server's state, kept fresh by the event
//! stream, shared by every block of every page.

mod commands;
pub mod form_stop;
mod notice;
mod session;
pub mod snapshot;
mod stream;

pub use notice::Notice;
pub use session::{ControlKind, Lock};
pub use snapshot::initial_snapshot;

use crate::wire::{RobotInfo, RobotState, SavedPosition, SessionInfo, Snapshot};
use cablebot_shared::{SuspendedDesign, Vec3};
use leptos::prelude::*;

/// How many of a program's instants the page keeps for its chronogram.
pub const TRACE_LIMIT: usize = 600;

#[derive(Clone, Copy)]
pub struct Live {
    pub state: RwSignal<RobotState>,
    pub robot: RwSignal<RobotInfo>,
    pub positions: RwSignal<Vec<SavedPosition>>,
    /// The event stream is open.
    pub connected: RwSignal<bool>,
    /// The last thing worth telling: busy, refused, failed, stopped.
    pub notice: RwSignal<Option<Notice>>,
    /// The target typed in "Go to", drawn as a ghost before it is sent.
    pub ghost: RwSignal<Option<Vec3>>,
    /// Who this device is for the server (demo, teacher, driver, viewer); `None` until it answered.
    pub session: RwSignal<Option<SessionInfo>>,
    /// The running program's instants in which something happened, newest last (the chronogram's marks).
    pub program_trace: RwSignal<Vec<crate::wire::ProgramInstant>>,
    /// Where the program in the editor would take the platform, as its dry run found: the start, then the end
    /// of each move; drawn on the picture, nothing sent.
    pub dry_run_path: RwSignal<Vec<Vec3>>,
}

impl Live {
    /// Makes the context for this page from the first snapshot and, in the browser, opens the event stream.
    pub fn provide(snapshot: Snapshot) -> Self {
        // A form's STOP that did not reach every coil comes back saying so in the address.
        let stop_failed = form_stop::notice_from_address(snapshot.robot.robot.coils.len());
        let live = Self {
            state: RwSignal::new(snapshot.state),
            robot: RwSignal::new(snapshot.robot),
            positions: RwSignal::new(snapshot.positions),
            connected: RwSignal::new(false),
            notice: RwSignal::new(stop_failed),
            ghost: RwSignal::new(None),
            session: RwSignal::new(None),
            program_trace: RwSignal::new(Vec::new()),
            dry_run_path: RwSignal::new(Vec::new()),
        };
        provide_context(live);
        Effect::new(|_| form_stop::forget_in_address());
        stream::follow(live);
        session::follow(live);
        live
    }

    /// The robot's geometry, for previews; `None` if the server's config is not a valid design.
    pub fn design(&self) -> Option<SuspendedDesign> {
        SuspendedDesign::new(self.robot.with(|info| info.robot.clone())).ok()
    }

    /// Current platform position, if every length is known.
    pub fn position(&self) -> Option<Vec3> {
        self.state
            .with(|state| state.position.map(|[x, y, z]| Vec3::new(x, y, z)))
    }
}

pub fn use_live() -> Live {
    expect_context::<Live>()
}
