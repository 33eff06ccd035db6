//! Discrete events pushed to every client next to the periodic state.

cablebot_shared::tagged_enum! {
    #[serde(tag = "event", rename_all = "snake_case")]
    #[derive(Debug, Clone, PartialEq)]
    pub enum MotionEvent {
        MotionStarted {
            motion: String,
            duration_s: f64,
        },
        MotionFinished {
            motion: String,
        },
        /// The motion ended early: the emergency stop, or a drive fault.
        MotionStopped {
            motion: Option<String>,
            reason: String,
            /// `reason` as a code with its numbers, which the page shows in its language.
            said: super::Said,
        },
        /// A challenge ended: success detected by the server, or stopped by the teacher.
        ChallengeEnded {
            result: super::ChallengeResult,
        },
        /// An instant of the running program in which something happened.
        /// Its fields beside the tag: `{"event": "program_instant", "instant": 3, …}`.
        ProgramInstant(super::ProgramInstant),
        CoilStatusChanged {
            coil: String,
            status: super::CoilStatus,
            message: Option<String>,
        },
        /// An edge of the platform phone's signals (`bump`, `bump_ended`, `tilt_entered`, …) with its numbers,
        /// `at_ms` on the server's clock: `{"event": "platform_signal", "signal": "bump", "t_ms": 1520.0,
        /// "magnitude_m_s2": 4.2, "at_ms": 81234.0}`.
        PlatformSignal(super::SignalAt),
        /// A phone became the platform phone (`connected`), or left it.
        PlatformPhone {
            connected: bool,
            client: String,
            simulated: bool,
        },
        /// The switch "stop the robot on a bump" changed.
        ObstacleStop {
            on: bool,
        },
        /// The align run found how the phone lies on the platform.
        /// Its fields beside the tag.
        PlatformAligned(super::PlatformAlignment),
        /// The align run's data could not be trusted (or the run was stopped): why.
        PlatformAlignRefused {
            said: super::Said,
        },
    }
}
