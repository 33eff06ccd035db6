//! What the server says to a person — refusals, faults, how a motion or a program ended, what is moving — as a
//! code with its numbers. The page shows it in its own language (`crate::said`, `locales/*.json`); the JSON's
//! English `reason` (and `motion`, `message`, `doing`) is the same text in English, for scripts and logs.

use cablebot_shared::Refusal;

cablebot_shared::tagged_enum! {
    #[serde(tag = "code", rename_all = "snake_case")]
    /// One sentence the server says, with its numbers: `{"code": "coil_not_zeroed", "coil": "B"}`.
    #[derive(Debug, Clone, PartialEq)]
    pub enum Said {
        // Who may do what.
        /// A viewer tried to move the robot.
        Viewer,
        /// The device handed control tried to set the robot up (`path`).
        TeacherOnly {
            path: String,
        },
        /// During a challenge in coils mode, a Cartesian command.
        ChallengeCoilsOnly,
        /// During a challenge in Cartesian mode, a coil command.
        ChallengeCartesianOnly,
        /// During a challenge, a saved position or a program.
        ChallengeOthersOff,
        WrongPin {
            left: u32,
        },
        RateLimited {
            wait_s: u64,
        },
        /// A session command without a teacher PIN.
        Demo,
        NoDevice {
            client: String,
            seen_s: u64,
        },
        DeviceName,

        // The motion lock and the motions.
        Busy {
            moving: MotionName,
        },
        EmergencyStop,
        Unreachable {
            refusal: Refusal,
        },
        /// The computed start is outside the workspace (usually a coil zeroed away from its mark).
        OutsideWorkspace {
            position: [f64; 3],
            refusal: Refusal,
        },
        PositionUnknown,
        /// The position cannot be computed from the lengths.
        PositionUnknownBecause {
            error: cablebot_shared::GeometryError,
        },
        HeartbeatLost {
            silent_s: f64,
            max_s: f64,
        },
        /// A hold-to-jog reached the end of its line: `reach_m` along `axis`, forward or back.
        Boundary {
            reach_m: f64,
            axis: String,
            forward: bool,
            refusal: Refusal,
        },
        HoldNotRunning,
        JogDelta,
        Turns,

        // Coils.
        CoilFault {
            coil: String,
            fault: DriveFault,
        },
        CoilNotReady {
            coil: String,
            fault: DriveFault,
        },
        CoilNotZeroed {
            coil: String,
        },
        /// The coil lost its zero (the status line of an orange coil).
        ZeroLost,
        CoilTurning {
            coil: String,
        },
        NoCoil {
            coil: String,
            coils: String,
        },
        LastLengthsUnknown,
        NothingToRestore,
        /// A coil's fault on its own, as its status shows it.
        Fault {
            fault: DriveFault,
        },

        // Saved positions.
        NoSavedPosition {
            name: String,
        },
        SavedPositionGone {
            name: String,
        },
        SavedName,
        Aborted,

        // Reactive programs.
        /// The program does not compile: its errors (and warnings), each at its line:column.
        ProgramInvalid {
            diagnostics: Vec<cablebot_shared::reactive::Diagnostic>,
        },
        ProgramNotRunning,
        ProgramFinished,
        NoProgram {
            name: String,
        },
        NoSuchButton {
            name: String,
        },
        UnknownSignal {
            name: String,
        },
        /// Something said about one line of a running program.
        InLine {
            line: u32,
            said: Box<Said>,
        },
        WorkspaceRefused {
            refusal: Refusal,
        },
        TensionLimit {
            refusal: Refusal,
        },

        /// A program's name: 1 to 60 characters, no spaces at either end.
        ProgramName,
        // The step editor's rules (`wire::validate_steps`).
        NoSteps,
        NamesNoPosition,
        /// A saved position's name that a program cannot quote (`go "…"`): a double quote or a line end in it, or
        /// spaces at either end.
        UnquotableName {
            name: String,
        },
        NotFiniteMetres,
        WaitSeconds {
            value: f64,
            max: f64,
        },
        NestedRepeat,
        Times {
            value: u32,
            max: u32,
        },
        TooManySteps {
            count: usize,
            max: usize,
        },
        /// `/api/sequences/…`: the sequences became programs (`/api/programs/…`, docs/API.md).
        SequencesGone {
            programs: String,
        },

        // The challenge.
        RadiusRange {
            value: f64,
            min: f64,
            max: f64,
        },
        StudentName,
        TargetWithinRadius {
            distance_m: f64,
            radius_m: f64,
        },
        ChallengeRunning,
        ChallengeNotRunning,
        NoChallengeRound,

        // Coil coordinates and calibration.
        CoilsTooClose {
            coil: String,
            other: String,
            min_cm: f64,
        },
        CoilsOnALine,
        CoilBelowFloor {
            coil: String,
            z_m: f64,
            floor_m: f64,
        },
        RecordTurning {
            coil: String,
        },
        NoFit,
        FitOutdated,
        NoCalibrationHistory,
        NoPoses {
            min: usize,
        },
        DrumRadiusRange {
            value_mm: f64,
            min_mm: f64,
            max_mm: f64,
        },
        /// Fewer well-conditioned reachable poses (σ_min ≥ `min_sigma`) exist than were asked for.
        FewGoodPoses {
            available: usize,
            min_sigma: f64,
        },
        /// The configuration file could not be written, so the change was not made: the system's reason.
        ConfigNotSaved {
            path: String,
            detail: String,
        },

        /// The geometry layer refused (tape distances that cannot be solved, calibration data that cannot determine
        /// the robot).
        Geometry {
            error: cablebot_shared::GeometryError,
        },
        // What the page says itself when no answer it understands came back (never sent by the server).
        /// The request did not reach the robot, or its answer never came (the Wi-Fi lost, the server stopped).
        NoAnswer,
        /// The robot answered something this page does not understand (a page older or newer than the server).
        AnswerNotUnderstood,
        /// An HTTP error without the API's error body (something between the phone and the robot answered).
        HttpStatus {
            status: u16,
        },

        /// A detail in the server's words, not translated: what only a script can cause (a body that is not
        /// JSON, a wrong count, a number that is not finite — the page checks these before it sends) and texts
        /// from outside (a drive library's error, a fault message typed into the simulator).
        Detail {
            text: String,
        },

        // The phone on the platform.
        /// The obstacle stop: a bump of `magnitude_m_s2` during a motion.
        Bump {
            magnitude_m_s2: f64,
        },
        /// The obstacle stop: the platform phone sent nothing for `silent_s` during a motion.
        PlatformPhoneLost {
            silent_s: f64,
            max_s: f64,
        },
        /// Another device is the platform phone.
        PlatformTaken {
            client: String,
        },
        /// The simulator's virtual phone lies on the platform.
        SimulatedPhoneOnPlatform,
        /// With a teacher PIN, a device the teacher did not designate.
        PlatformNotDesignated,
        /// The same device connected again: this older connection ends.
        PlatformReplaced,
        /// The teacher designated another device (or none).
        PlatformUndesignated,
        /// No phone is on the platform: the obstacle stop cannot be switched on, the alignment cannot run.
        NoPlatformPhone,
        /// The alignment's data could not be trusted: which check failed, with its numbers.
        AlignRefused {
            refusal: cablebot_shared::sensors::AlignRefusal,
        },
        /// The platform phone left (or another took its place) during the align run: its samples are gone.
        AlignPhoneChanged,
        /// A running program stopped at a computation (`line 3, column 7: division by zero`).
        ProgramError {
            error: cablebot_shared::reactive::RuntimeError,
        },
        /// Something said about one place (line and column) of a running program: a move built from expressions
        /// that the robot refused when it was attempted.
        AtColumn {
            line: u32,
            column: u32,
            said: Box<Said>,
        },
    }
}

cablebot_shared::tagged_enum! {
    #[serde(tag = "kind", rename_all = "snake_case")]
    /// What went wrong with a coil's drive.
    #[derive(Debug, Clone, PartialEq)]
    pub enum DriveFault {
        NotDetected,
        FailsafeExpired,
        /// The drive took more than `ms` to take an order while a line streamed.
        NoAnswer {
            ms: u64,
        },
        /// The drive did not take the stop within `ms`.
        StopNotTaken {
            ms: u64,
        },
        /// An order beyond a limit (`quantity`: velocity, acceleration, position).
        Limit {
            quantity: String,
            value: f64,
            limit: f64,
        },
        /// The board answered with a failure, in the library's (or the simulator's) words.
        Communication {
            detail: String,
        },
    }
}

cablebot_shared::tagged_enum! {
    #[serde(tag = "kind", rename_all = "snake_case")]
    /// What holds the motion lock: `{"kind": "move_to", "target": [1.9, 1.2, 0.8]}`.
    #[derive(Debug, Clone, PartialEq)]
    pub enum MotionName {
        MoveTo {
            target: [f64; 3],
        },
        Jog {
            axis: String,
            delta_m: f64,
        },
        GoToPosition {
            name: String,
        },
        StepCoil {
            coil: String,
            turns: f64,
        },
        RunCoil {
            coil: String,
            wind: bool,
        },
        ZeroCoil {
            coil: String,
        },
        RestoreLengths,
        HoldJog {
            axis: String,
            forward: bool,
        },
        ChangeCoils,
        ChangeDrum,
        RecordPose,
        ApplyCalibration,
        UndoCalibration,
        ResetSimulator,
        TakeUpSlack,
        BackToStart,
        /// A program; `name` when it was run by the name it is saved under.
        Program {
            #[serde(default, skip_serializing_if = "Option::is_none")]
            name: Option<String>,
        },
        /// The platform phone's align run (small moves along x and y).
        AlignPlatform,
    }
}

impl From<String> for Said {
    fn from(text: String) -> Self {
        Said::Detail { text }
    }
}

impl From<&str> for Said {
    fn from(text: &str) -> Self {
        Said::Detail { text: text.into() }
    }
}

impl std::fmt::Display for Said {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&crate::said::said(crate::i18n::Locale::en, self))
    }
}

impl std::fmt::Display for MotionName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&crate::said::motion(crate::i18n::Locale::en, self))
    }
}

impl std::fmt::Display for DriveFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&crate::said::fault(crate::i18n::Locale::en, self))
    }
}
