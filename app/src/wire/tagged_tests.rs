//! The wire's tagged enums read back what the server's serde writes: every variant, the tag anywhere in the
//! object; a wrongly shaped object is refused with serde's words, naming what is wrong. The browser reads
//! through the same `Deserialize` (`cablebot_shared::tagged`), only from the browser's own JSON value.

use super::*;
use cablebot_shared::reactive::ast::{Pos, Span};
use cablebot_shared::reactive::diagnostic::{Code, Severity};
use cablebot_shared::reactive::{Diagnostic, RuntimeError, SignalValue, VariableValue};
use cablebot_shared::sensors::{AlignRefusal, SampleCounts, Signal};
use cablebot_shared::tagged::round_trip_tags;
use cablebot_shared::{GeometryError, Refusal};
use proptest::prelude::*;

/// Every variant has a sample, and each reads back equal.
fn covers<T>(samples: &[T], tag: &str, variants: usize)
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let tags = round_trip_tags(samples, tag).unwrap_or_else(|why| panic!("{why}"));
    assert_eq!(tags.len(), variants, "a sample for every variant: {tags:?}");
}

fn sample_motionname() -> MotionName {
    MotionName::Jog {
        axis: "x".into(),
        delta_m: 0.05,
    }
}

fn sample_refusal() -> Refusal {
    Refusal::BelowFloor {
        z_m: -0.1,
        floor_m: 0.0,
    }
}

fn sample_geometryerror() -> GeometryError {
    GeometryError::NonFinite {
        field: "length C".into(),
    }
}

fn sample_drivefault() -> DriveFault {
    DriveFault::Limit {
        quantity: "velocity".into(),
        value: 9.0,
        limit: 5.0,
    }
}

fn span() -> Span {
    let at = |column| Pos {
        line: 2,
        column,
        offset: 10 + column as usize,
    };
    Span {
        start: at(3),
        end: at(7),
    }
}

fn sample_diagnostic() -> Vec<Diagnostic> {
    vec![Diagnostic {
        severity: Severity::Warning,
        span: span(),
        code: Code::NeverEmitted { name: "done".into() },
    }]
}

fn sample_boxsaid() -> Box<Said> {
    Box::new(Said::CoilNotZeroed { coil: "B".into() })
}

fn sample_alignrefusal() -> AlignRefusal {
    AlignRefusal::TooFewPairs { got: 2, min: 6 }
}

fn sample_runtimeerror() -> RuntimeError {
    RuntimeError::DivisionByZero { at: span() }
}

fn sample_optionstring() -> Option<String> {
    Some("square".into())
}

fn sample_said() -> Said {
    Said::Bump { magnitude_m_s2: 4.2 }
}

fn sample_challengeresult() -> ChallengeResult {
    ChallengeResult {
        student: Some("Zoé".into()),
        mode: ChallengeMode::Coils,
        time_s: 42.5,
        success: true,
        target: [1.0, 1.2, 0.8],
        radius_m: 0.05,
        distance_m: None,
        judged: false,
        start: Some([0.5, 0.5, 0.5]),
    }
}

fn sample_programinstant() -> ProgramInstant {
    ProgramInstant {
        instant: 3,
        present: vec![cablebot_shared::reactive::ast::Signal::Emitted("go".into())],
        active: vec![span()],
        values: vec![SignalValue {
            name: "height".into(),
            value: 0.8,
        }],
        variables: vec![VariableValue {
            name: "n".into(),
            value: 2.0,
        }],
    }
}

fn sample_coilstatus() -> CoilStatus {
    CoilStatus::Error
}

fn sample_signalat() -> SignalAt {
    SignalAt {
        signal: Signal::Bump {
            t_ms: 1520.0,
            magnitude_m_s2: 4.2,
        },
        at_ms: 81234.0,
    }
}

fn sample_platformalignment() -> PlatformAlignment {
    PlatformAlignment {
        yaw_deg: 30.0,
        tilt_deg: 2.0,
        rms_residual_m_s2: 0.1,
        relative_residual: 0.2,
        pairs_used: 12,
        phone_to_robot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        at_ms: 5000.0,
    }
}

#[test]
fn every_said_reads_back_what_the_server_writes() {
    let samples = [
        Said::Viewer,
        Said::TeacherOnly { path: "A".into() },
        Said::ChallengeCoilsOnly,
        Said::ChallengeCartesianOnly,
        Said::ChallengeOthersOff,
        Said::WrongPin { left: 3 },
        Said::RateLimited { wait_s: 4 },
        Said::Demo,
        Said::NoDevice {
            client: "A".into(),
            seen_s: 4,
        },
        Said::DeviceName,
        Said::Busy {
            moving: sample_motionname(),
        },
        Said::EmergencyStop,
        Said::Unreachable {
            refusal: sample_refusal(),
        },
        Said::OutsideWorkspace {
            position: [1.0, 2.0, 0.5],
            refusal: sample_refusal(),
        },
        Said::PositionUnknown,
        Said::PositionUnknownBecause {
            error: sample_geometryerror(),
        },
        Said::HeartbeatLost {
            silent_s: 1.5,
            max_s: 1.5,
        },
        Said::Boundary {
            reach_m: 1.5,
            axis: "A".into(),
            forward: true,
            refusal: sample_refusal(),
        },
        Said::HoldNotRunning,
        Said::JogDelta,
        Said::Turns,
        Said::CoilFault {
            coil: "A".into(),
            fault: sample_drivefault(),
        },
        Said::CoilNotReady {
            coil: "A".into(),
            fault: sample_drivefault(),
        },
        Said::CoilNotZeroed { coil: "A".into() },
        Said::ZeroLost,
        Said::CoilTurning { coil: "A".into() },
        Said::NoCoil {
            coil: "A".into(),
            coils: "A".into(),
        },
        Said::LastLengthsUnknown,
        Said::NothingToRestore,
        Said::Fault {
            fault: sample_drivefault(),
        },
        Said::NoSavedPosition { name: "A".into() },
        Said::SavedPositionGone { name: "A".into() },
        Said::SavedName,
        Said::Aborted,
        Said::ProgramInvalid {
            diagnostics: sample_diagnostic(),
        },
        Said::ProgramNotRunning,
        Said::ProgramFinished,
        Said::NoProgram { name: "A".into() },
        Said::NoSuchButton { name: "A".into() },
        Said::UnknownSignal { name: "A".into() },
        Said::InLine {
            line: 3,
            said: sample_boxsaid(),
        },
        Said::WorkspaceRefused {
            refusal: sample_refusal(),
        },
        Said::TensionLimit {
            refusal: sample_refusal(),
        },
        Said::ProgramName,
        Said::NoSteps,
        Said::NamesNoPosition,
        Said::UnquotableName { name: "A".into() },
        Said::NotFiniteMetres,
        Said::WaitSeconds { value: 1.5, max: 1.5 },
        Said::NestedRepeat,
        Said::Times { value: 3, max: 3 },
        Said::TooManySteps { count: 5, max: 5 },
        Said::SequencesGone { programs: "A".into() },
        Said::RadiusRange {
            value: 1.5,
            min: 1.5,
            max: 1.5,
        },
        Said::StudentName,
        Said::TargetWithinRadius {
            distance_m: 1.5,
            radius_m: 1.5,
        },
        Said::ChallengeRunning,
        Said::ChallengeNotRunning,
        Said::NoChallengeRound,
        Said::CoilsTooClose {
            coil: "A".into(),
            other: "A".into(),
            min_cm: 1.5,
        },
        Said::CoilsOnALine,
        Said::CoilBelowFloor {
            coil: "A".into(),
            z_m: 1.5,
            floor_m: 1.5,
        },
        Said::RecordTurning { coil: "A".into() },
        Said::NoFit,
        Said::FitOutdated,
        Said::NoCalibrationHistory,
        Said::NoPoses { min: 5 },
        Said::DrumRadiusRange {
            value_mm: 1.5,
            min_mm: 1.5,
            max_mm: 1.5,
        },
        Said::FewGoodPoses {
            available: 5,
            min_sigma: 1.5,
        },
        Said::ConfigNotSaved {
            path: "A".into(),
            detail: "A".into(),
        },
        Said::Geometry {
            error: sample_geometryerror(),
        },
        Said::NoAnswer,
        Said::AnswerNotUnderstood,
        Said::HttpStatus { status: 503 },
        Said::Detail { text: "A".into() },
        Said::Bump { magnitude_m_s2: 1.5 },
        Said::PlatformPhoneLost {
            silent_s: 1.5,
            max_s: 1.5,
        },
        Said::PlatformTaken { client: "A".into() },
        Said::SimulatedPhoneOnPlatform,
        Said::PlatformNotDesignated,
        Said::PlatformReplaced,
        Said::PlatformUndesignated,
        Said::NoPlatformPhone,
        Said::AlignRefused {
            refusal: sample_alignrefusal(),
        },
        Said::AlignPhoneChanged,
        Said::ProgramError {
            error: sample_runtimeerror(),
        },
        Said::AtColumn {
            line: 3,
            column: 3,
            said: sample_boxsaid(),
        },
    ];
    covers(&samples, "code", Said::VARIANT_COUNT);
}

#[test]
fn every_motion_name_and_drive_fault_reads_back() {
    let names = [
        MotionName::MoveTo {
            target: [1.0, 2.0, 0.5],
        },
        MotionName::Jog {
            axis: "A".into(),
            delta_m: 1.5,
        },
        MotionName::GoToPosition { name: "A".into() },
        MotionName::StepCoil {
            coil: "A".into(),
            turns: 1.5,
        },
        MotionName::RunCoil {
            coil: "A".into(),
            wind: true,
        },
        MotionName::ZeroCoil { coil: "A".into() },
        MotionName::RestoreLengths,
        MotionName::HoldJog {
            axis: "A".into(),
            forward: true,
        },
        MotionName::ChangeCoils,
        MotionName::ChangeDrum,
        MotionName::RecordPose,
        MotionName::ApplyCalibration,
        MotionName::UndoCalibration,
        MotionName::ResetSimulator,
        MotionName::TakeUpSlack,
        MotionName::BackToStart,
        MotionName::Program {
            name: sample_optionstring(),
        },
        MotionName::AlignPlatform,
        MotionName::Program { name: None },
    ];
    covers(&names, "kind", MotionName::VARIANT_COUNT);
    let faults = [
        DriveFault::NotDetected,
        DriveFault::FailsafeExpired,
        DriveFault::NoAnswer { ms: 4 },
        DriveFault::StopNotTaken { ms: 4 },
        DriveFault::Limit {
            quantity: "A".into(),
            value: 1.5,
            limit: 1.5,
        },
        DriveFault::Communication { detail: "A".into() },
    ];
    covers(&faults, "kind", DriveFault::VARIANT_COUNT);
}

#[test]
fn every_motion_event_reads_back_its_flattened_fields_too() {
    let events = [
        MotionEvent::MotionStarted {
            motion: "A".into(),
            duration_s: 1.5,
        },
        MotionEvent::MotionFinished { motion: "A".into() },
        MotionEvent::MotionStopped {
            motion: sample_optionstring(),
            reason: "A".into(),
            said: sample_said(),
        },
        MotionEvent::ChallengeEnded {
            result: sample_challengeresult(),
        },
        MotionEvent::ProgramInstant(sample_programinstant()),
        MotionEvent::CoilStatusChanged {
            coil: "A".into(),
            status: sample_coilstatus(),
            message: sample_optionstring(),
        },
        MotionEvent::PlatformSignal(sample_signalat()),
        MotionEvent::PlatformPhone {
            connected: true,
            client: "A".into(),
            simulated: true,
        },
        MotionEvent::ObstacleStop { on: true },
        MotionEvent::PlatformAligned(sample_platformalignment()),
        MotionEvent::PlatformAlignRefused { said: sample_said() },
    ];
    covers(&events, "event", MotionEvent::VARIANT_COUNT);
    // The JSON is the one docs/API.md shows: the inner fields beside the tag.
    let text = serde_json::to_string(&MotionEvent::PlatformSignal(sample_signalat())).expect("written");
    assert_eq!(
        text,
        r#"{"event":"platform_signal","signal":"bump","t_ms":1520.0,"magnitude_m_s2":4.2,"at_ms":81234.0}"#
    );
    let text = serde_json::to_string(&MotionEvent::ProgramInstant(sample_programinstant())).expect("written");
    assert!(
        text.starts_with(r#"{"event":"program_instant","instant":3,"present":"#),
        "{text}"
    );
}

#[test]
fn platform_counts_read_back_with_the_sample_counts_beside_their_own() {
    let counts = PlatformCounts {
        samples: SampleCounts {
            accepted: 120,
            non_finite: 1,
            out_of_range: 2,
            not_after_previous: 3,
            flood: 4,
        },
        malformed: 5,
        second_phone: 6,
    };
    let text = serde_json::to_string(&counts).expect("written");
    assert_eq!(
        text,
        r#"{"accepted":120,"non_finite":1,"out_of_range":2,"not_after_previous":3,"flood":4,"malformed":5,"second_phone":6}"#
    );
    assert_eq!(serde_json::from_str::<PlatformCounts>(&text).expect("read"), counts);
    let missing = serde_json::from_str::<PlatformCounts>(r#"{"accepted":1,"malformed":0,"second_phone":0}"#)
        .expect_err("no refusal counts");
    assert_eq!(missing.to_string(), "missing field `non_finite`");
}

/// The error of reading `text` as `T`.
fn refusal<T: serde::de::DeserializeOwned + std::fmt::Debug>(text: &str) -> String {
    serde_json::from_str::<T>(text).expect_err(text).to_string()
}

#[test]
fn a_wrongly_shaped_said_or_event_is_refused_naming_what_is_wrong() {
    assert_eq!(refusal::<Said>(r#"{"coil": "B"}"#), "missing field `code`");
    let unknown = refusal::<Said>(r#"{"code": "coil_not_zeroe", "coil": "B"}"#);
    assert!(
        unknown.starts_with("unknown variant `coil_not_zeroe`, expected one of `viewer`, `teacher_only`"),
        "{unknown}"
    );
    assert_eq!(
        refusal::<Said>(r#"{"code": "coil_not_zeroed"}"#),
        "missing field `coil`"
    );
    assert_eq!(
        refusal::<Said>(r#"{"code": "busy", "moving": {"kind": "jog", "axis": "x"}}"#),
        "missing field `delta_m`"
    );
    assert_eq!(
        refusal::<MotionEvent>(r#"{"event": "platform_signal", "signal": "bump", "t_ms": 1.0, "magnitude_m_s2": 2.0}"#),
        "missing field `at_ms`"
    );
    assert_eq!(
        refusal::<MotionEvent>("null"),
        "invalid type: null, expected internally tagged enum MotionEvent"
    );
    // Inside an answer, the error still names the field.
    let body = refusal::<ErrorBody>(r#"{"error": "busy", "reason": "x", "said": {"code": "busy"}}"#);
    assert!(body.contains("missing field `moving`"), "{body}");
}

fn text() -> impl Strategy<Value = String> {
    "\\PC{0,12}"
}

proptest! {
    /// Any text and numbers, written by serde and read back (escapes, quotes, non-ASCII).
    #[test]
    fn said_with_any_words_and_numbers_reads_back(
        coil in text(), detail in text(), line in any::<u32>(), ms in any::<u64>(), x in -1.0e9..1.0e9f64
    ) {
        let samples = [
            Said::NoCoil { coil: coil.clone(), coils: detail.clone() },
            Said::CoilFault { coil: coil.clone(), fault: DriveFault::NoAnswer { ms } },
            Said::InLine { line, said: Box::new(Said::Detail { text: detail.clone() }) },
            Said::Busy { moving: MotionName::StepCoil { coil, turns: x } },
            Said::Bump { magnitude_m_s2: x },
            Said::Busy { moving: MotionName::Program { name: Some(detail) } },
        ];
        round_trip_tags(&samples, "code").map_err(TestCaseError::fail)?;
    }

    #[test]
    fn an_event_with_any_numbers_reads_back(at_ms in -1.0e9..1.0e9f64, t_ms in -1.0e9..1.0e9f64, instant in any::<u64>()) {
        let events = [
            MotionEvent::PlatformSignal(SignalAt { signal: Signal::TiltEntered { t_ms, tilt_deg: at_ms }, at_ms }),
            MotionEvent::ProgramInstant(ProgramInstant { instant, ..sample_programinstant() }),
            MotionEvent::MotionStarted { motion: "move".into(), duration_s: t_ms },
        ];
        round_trip_tags(&events, "event").map_err(TestCaseError::fail)?;
    }
}
