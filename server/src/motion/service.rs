//! The motion service: the only owner of the drives, and a thin façade. It builds the core behind a
//! [`MotionHandle`], registers what each kind of motion shows in the state, and hands out one value per kind
//! (`service.programs().run(…)`). Each kind checks its input and the workspace, then takes the one motion lock
//! without waiting ([`MotionHandle::begin`]), then runs in its own task; reading state and stopping never take
//! the lock. Nothing in `motion/` imports this file.

use super::calibration::Calibration;
use super::challenge::Challenge;
use super::coil_moves::CoilMoves;
use super::coils::Coil;
use super::coordinates::Coordinates;
use super::drum::Drum;
use super::handle::MotionHandle;
use super::hold::HoldJog;
use super::moves::Moves;
use super::program::Programs;
use crate::config::ConfigStore;
use cablebot_shared::{MotionLimits, SuspendedDesign};

#[derive(Clone)]
pub struct MotionService {
    handle: MotionHandle,
    moves: Moves,
    coil_moves: CoilMoves,
    hold: HoldJog,
    programs: Programs,
    challenge: Challenge,
    calibration: Calibration,
    coordinates: Coordinates,
    drum: Drum,
}

impl MotionService {
    /// Takes ownership of the drives (one per coil, in config order) and starts the state monitor.
    pub fn start(coils: Vec<Coil>, design: SuspendedDesign, limits: MotionLimits, config: ConfigStore) -> Self {
        let handle = MotionHandle::start(coils, design, limits, config);
        let service = Self {
            moves: Moves::new(handle.clone()),
            coil_moves: CoilMoves::new(handle.clone()),
            hold: HoldJog::new(handle.clone()),
            programs: Programs::new(handle.clone()),
            challenge: Challenge::new(handle.clone()),
            calibration: Calibration::new(handle.clone()),
            coordinates: Coordinates::new(handle.clone()),
            drum: Drum::new(handle.clone()),
            handle,
        };
        service.handle.show(service.programs.panel());
        service.handle.show(service.challenge.panel());
        service
    }

    /// The state, the events, the emergency stop, the geometry and the configuration; and `begin`, for a
    /// motion run from outside `motion/` (the platform phone's align run).
    pub fn handle(&self) -> &MotionHandle {
        &self.handle
    }

    /// Going to a point, by a shift, along an axis, to a saved position; the saved positions.
    pub fn moves(&self) -> &Moves {
        &self.moves
    }

    /// One coil at a time: turns, running until STOP, zeroing, restoring the last lengths.
    pub fn coil_moves(&self) -> &CoilMoves {
        &self.coil_moves
    }

    pub fn hold(&self) -> &HoldJog {
        &self.hold
    }

    /// Reactive programs, the step editor's among them: the store (`[[programs]]`) and the one runner.
    pub fn programs(&self) -> &Programs {
        &self.programs
    }

    pub fn challenge(&self) -> &Challenge {
        &self.challenge
    }

    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    pub fn coordinates(&self) -> &Coordinates {
        &self.coordinates
    }

    pub fn drum(&self) -> &Drum {
        &self.drum
    }
}
