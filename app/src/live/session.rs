//! Who this device is for the server (`GET /api/session`) and what that allows on screen. The server decides
//! and enforces; the page only follows, so a viewer sees disabled controls with the reason instead of a 403.

use super::Live;
use crate::wire::{ChallengeMode, Role};
use leptos::prelude::*;

/// Which kind of control a button is, as the server's access layer sorts them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlKind {
    /// Go to, jog, hold-to-jog.
    Cartesian,
    /// One coil's step or run.
    Coils,
    /// Going to a saved position, running a program.
    Other,
}

/// Why a control is off for this device now.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lock {
    /// A teacher PIN is set and this device was not handed control.
    Viewer,
    /// A challenge runs in this mode and this control does not belong to it.
    Challenge(ChallengeMode),
}

impl Live {
    /// This device's role, once the server told it (`None` before the first answer).
    pub fn role(&self) -> Option<Role> {
        self.session.with(|session| session.as_ref().map(|s| s.role))
    }

    /// Why a control of `kind` is off, if it is. Before the first answer nothing is locked: the server checks
    /// anyway, and a demo robot should not start with grey buttons.
    pub fn lock(&self, kind: ControlKind) -> Option<Lock> {
        let role = self.role();
        if role == Some(Role::Viewer) {
            return Some(Lock::Viewer);
        }
        // The teacher is not bound by the challenge's mode; everyone else (demo devices too) is.
        if role == Some(Role::Teacher) {
            return None;
        }
        let mode = self.state.with(|state| state.challenge.as_ref().map(|c| c.mode))?;
        match (mode, kind) {
            (ChallengeMode::Coils, ControlKind::Coils) | (ChallengeMode::Cartesian, ControlKind::Cartesian) => None,
            _ => Some(Lock::Challenge(mode)),
        }
    }

    /// The control of `kind` is not part of the running challenge: hidden, so a student sees only the mode's.
    pub fn hidden_by_challenge(&self, kind: ControlKind) -> bool {
        matches!(self.lock(kind), Some(Lock::Challenge(_)))
    }

    /// May set the robot up (save positions and sequences, start a challenge, hand control over).
    pub fn may_set_up(&self) -> bool {
        matches!(self.role(), None | Some(Role::Demo | Role::Teacher))
    }

    /// Asks the server again who this device is.
    pub fn refresh_session(self) {
        #[cfg(feature = "hydrate")]
        leptos::task::spawn_local(async move {
            if let Ok(info) = crate::client::get::<crate::wire::SessionInfo>("/api/session").await {
                self.session.set(Some(info));
            }
        });
    }
}

/// In the browser: asks at once, then every 2 s while the page lives (a hand-off or a take-back shows within
/// that time).
pub fn follow(live: Live) {
    #[cfg(feature = "hydrate")]
    {
        Effect::new(move |_| {
            live.refresh_session();
            let every = std::time::Duration::from_secs(2);
            if let Ok(handle) = set_interval_with_handle(move || live.refresh_session(), every) {
                on_cleanup(move || handle.clear());
            }
        });
    }
    #[cfg(not(feature = "hydrate"))]
    let _ = live;
}
