//! Both languages say everything: the two locale files have the same keys with the same numbers in them, no
//! French sentence is left in English, and every code the server can say comes out in French on the page.

use cablebot_app::i18n::Locale;
use cablebot_app::said::{fault, geometry, motion, said, step};
use cablebot_app::wire::{DriveFault, MotionName, Said, Step};
use cablebot_shared::sensors::AlignRefusal;
use cablebot_shared::{vec3, GeometryError, Refusal, TetraDistances, TrilaterationOptions, WinchModel};
use serde_json::Value;
use std::collections::BTreeMap;

fn locale(name: &str) -> Value {
    let path = format!("{}/locales/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Every text of a locale file by its dotted key.
fn flatten(value: &Value, prefix: &str, out: &mut BTreeMap<String, String>) {
    match value {
        Value::Object(map) => {
            for (key, value) in map {
                let key = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                flatten(value, &key, out);
            }
        }
        Value::String(text) => {
            out.insert(prefix.to_string(), text.clone());
        }
        other => panic!("{prefix}: not a text: {other}"),
    }
}

fn texts(name: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    flatten(&locale(name), "", &mut out);
    out
}

/// The `{{ name }}` placeholders of a text, sorted.
fn placeholders(text: &str) -> Vec<String> {
    let mut names: Vec<String> = text
        .split("{{")
        .skip(1)
        .filter_map(|rest| rest.split_once("}}"))
        .map(|(name, _)| name.trim().to_string())
        .collect();
    names.sort();
    names
}

#[test]
fn english_and_french_have_the_same_keys_and_the_same_numbers_in_each() {
    let (en, fr) = (texts("en"), texts("fr"));
    let only_en: Vec<_> = en.keys().filter(|k| !fr.contains_key(*k)).collect();
    let only_fr: Vec<_> = fr.keys().filter(|k| !en.contains_key(*k)).collect();
    assert!(only_en.is_empty(), "missing in fr.json: {only_en:?}");
    assert!(only_fr.is_empty(), "missing in en.json: {only_fr:?}");
    for (key, english) in &en {
        assert_eq!(
            placeholders(english),
            placeholders(&fr[key]),
            "{key}: the two languages interpolate different values"
        );
    }
}

/// Texts of two words or more that French writes the same way.
const SAME_IN_BOTH: &[&str] = &[
    "challenge.distance_col",
    "goto.tension",
    "selfcal.picture_scale",
    "selfcal.pose",
];

#[test]
fn no_french_sentence_is_left_in_english() {
    let (en, fr) = (texts("en"), texts("fr"));
    let untranslated: Vec<_> = en
        .iter()
        .filter(|(key, english)| {
            let words = english
                .split_whitespace()
                .filter(|w| w.chars().any(char::is_alphabetic))
                .count();
            fr[*key] == **english && words >= 2 && !SAME_IN_BOTH.contains(&key.as_str())
        })
        .map(|(key, english)| format!("{key}: {english}"))
        .collect();
    assert!(
        untranslated.is_empty(),
        "French texts still in English: {untranslated:#?}"
    );
}

/// The refusal a geometry call must give (a call it accepts fails the test).
trait Refused {
    fn refused(self) -> GeometryError;
}
impl<T> Refused for Result<T, GeometryError> {
    fn refused(self) -> GeometryError {
        match self {
            Err(error) => error,
            Ok(_) => panic!("the geometry layer accepted what it must refuse"),
        }
    }
}

/// The index of each kind of [`Said`]: this match must name every kind, so a new one cannot be left out of
/// [`examples`] (the test below checks that each index has an example).
fn kind(said: &Said) -> usize {
    match said {
        Said::Viewer => 0,
        Said::TeacherOnly { .. } => 1,
        Said::ChallengeCoilsOnly => 2,
        Said::ChallengeCartesianOnly => 3,
        Said::ChallengeOthersOff => 4,
        Said::WrongPin { .. } => 5,
        Said::RateLimited { .. } => 6,
        Said::Demo => 7,
        Said::NoDevice { .. } => 8,
        Said::DeviceName => 9,
        Said::Busy { .. } => 10,
        Said::EmergencyStop => 11,
        Said::Unreachable { .. } => 12,
        Said::OutsideWorkspace { .. } => 13,
        Said::PositionUnknown => 14,
        Said::PositionUnknownBecause { .. } => 15,
        Said::HeartbeatLost { .. } => 16,
        Said::Boundary { .. } => 17,
        Said::HoldNotRunning => 18,
        Said::JogDelta => 19,
        Said::Turns => 20,
        Said::CoilFault { .. } => 21,
        Said::CoilNotReady { .. } => 22,
        Said::CoilNotZeroed { .. } => 23,
        Said::ZeroLost => 24,
        Said::CoilTurning { .. } => 25,
        Said::NoCoil { .. } => 26,
        Said::LastLengthsUnknown => 27,
        Said::NothingToRestore => 28,
        Said::Fault { .. } => 29,
        Said::NoSavedPosition { .. } => 30,
        Said::SavedPositionGone { .. } => 31,
        Said::SavedName => 32,
        Said::Aborted => 33,
        Said::WorkspaceRefused { .. } => 34,
        Said::TensionLimit { .. } => 35,
        Said::ProgramName => 36,
        Said::NoSteps => 37,
        Said::NamesNoPosition => 38,
        Said::NotFiniteMetres => 39,
        Said::WaitSeconds { .. } => 40,
        Said::NestedRepeat => 41,
        Said::Times { .. } => 42,
        Said::TooManySteps { .. } => 43,
        Said::RadiusRange { .. } => 44,
        Said::StudentName => 45,
        Said::TargetWithinRadius { .. } => 46,
        Said::ChallengeRunning => 47,
        Said::ChallengeNotRunning => 48,
        Said::CoilsTooClose { .. } => 49,
        Said::CoilsOnALine => 50,
        Said::CoilBelowFloor { .. } => 51,
        Said::RecordTurning { .. } => 52,
        Said::NoFit => 53,
        Said::FitOutdated => 54,
        Said::NoCalibrationHistory => 55,
        Said::NoPoses { .. } => 56,
        Said::Geometry { .. } => 57,
        Said::Detail { .. } => 58,
        Said::DrumRadiusRange { .. } => 59,
        Said::NoChallengeRound => 60,
        Said::ProgramInvalid { .. } => 61,
        Said::ProgramNotRunning => 62,
        Said::ProgramFinished => 63,
        Said::NoSuchButton { .. } => 64,
        Said::UnknownSignal { .. } => 65,
        Said::InLine { .. } => 66,
        Said::Bump { .. } => 67,
        Said::PlatformPhoneLost { .. } => 68,
        Said::PlatformTaken { .. } => 69,
        Said::SimulatedPhoneOnPlatform => 70,
        Said::PlatformNotDesignated => 71,
        Said::PlatformReplaced => 72,
        Said::PlatformUndesignated => 73,
        Said::NoPlatformPhone => 74,
        Said::NoProgram { .. } => 75,
        Said::FewGoodPoses { .. } => 76,
        Said::ConfigNotSaved { .. } => 77,
        Said::NoAnswer => 78,
        Said::AnswerNotUnderstood => 79,
        Said::HttpStatus { .. } => 80,
        Said::AlignRefused { .. } => 81,
        Said::AlignPhoneChanged => 82,
        Said::UnquotableName { .. } => 83,
        Said::SequencesGone { .. } => 84,
        Said::ProgramError { .. } => 85,
        Said::AtColumn { .. } => 86,
    }
}
const KINDS: usize = 87;

fn below_floor() -> Refusal {
    Refusal::BelowFloor {
        z_m: -0.2,
        floor_m: 0.0,
    }
}

/// One of each kind (and of each fault, motion and step inside them).
fn examples() -> Vec<Said> {
    let coil = || "B".to_string();
    let name = || "desk".to_string();
    let mut all = vec![
        Said::Viewer,
        Said::TeacherOnly {
            path: "/api/robot/coils".into(),
        },
        Said::ChallengeCoilsOnly,
        Said::ChallengeCartesianOnly,
        Said::ChallengeOthersOff,
        Said::WrongPin { left: 1 },
        Said::WrongPin { left: 4 },
        Said::RateLimited { wait_s: 42 },
        Said::Demo,
        Said::NoDevice {
            client: "c-1".into(),
            seen_s: 10,
        },
        Said::DeviceName,
        Said::EmergencyStop,
        Said::Unreachable { refusal: below_floor() },
        Said::OutsideWorkspace {
            position: [1.0, 1.0, -0.2],
            refusal: below_floor(),
        },
        Said::PositionUnknown,
        Said::PositionUnknownBecause {
            error: cablebot_shared::lowest_point_in_balls(
                &[
                    cablebot_shared::vec3(0.0, 0.0, 2.0),
                    cablebot_shared::vec3(3.0, 0.0, 2.0),
                    cablebot_shared::vec3(3.0, 3.0, 2.0),
                ],
                &[0.5; 3],
            )
            .refused(),
        },
        Said::HeartbeatLost {
            silent_s: 0.52,
            max_s: 0.5,
        },
        Said::Boundary {
            reach_m: 0.1,
            axis: "z".into(),
            forward: false,
            refusal: below_floor(),
        },
        Said::Boundary {
            reach_m: 0.1,
            axis: "x".into(),
            forward: true,
            refusal: below_floor(),
        },
        Said::HoldNotRunning,
        Said::JogDelta,
        Said::Turns,
        Said::CoilNotZeroed { coil: coil() },
        Said::ZeroLost,
        Said::CoilTurning { coil: coil() },
        Said::NoCoil {
            coil: "E".into(),
            coils: "A, B, C, D".into(),
        },
        Said::LastLengthsUnknown,
        Said::NothingToRestore,
        Said::NoSavedPosition { name: name() },
        Said::SavedPositionGone { name: name() },
        Said::SavedName,
        Said::Aborted,
        Said::WorkspaceRefused { refusal: below_floor() },
        Said::TensionLimit {
            refusal: Refusal::TensionTooHigh {
                cable: 'A',
                needed_n: 3.5,
                max_n: 2.0,
            },
        },
        Said::ProgramName,
        Said::NoSteps,
        Said::NamesNoPosition,
        Said::UnquotableName {
            name: "le \"bureau\"".into(),
        },
        Said::NotFiniteMetres,
        Said::WaitSeconds {
            value: -1.0,
            max: 86_400.0,
        },
        Said::NestedRepeat,
        Said::Times {
            value: 0,
            max: 1_000_000,
        },
        Said::TooManySteps {
            count: 2_001,
            max: 2_000,
        },
        Said::SequencesGone {
            programs: "/api/programs".into(),
        },
        Said::RadiusRange {
            value: 2.0,
            min: 0.001,
            max: 1.0,
        },
        Said::StudentName,
        Said::TargetWithinRadius {
            distance_m: 0.01,
            radius_m: 0.05,
        },
        Said::ChallengeRunning,
        Said::ChallengeNotRunning,
        Said::NoChallengeRound,
        Said::ProgramInvalid {
            diagnostics: program_diagnostics("abort { move to (1, 1, 1) } whne bump\nloop { emit x }"),
        },
        Said::ProgramNotRunning,
        Said::ProgramFinished,
        Said::NoProgram { name: "square".into() },
        Said::NoSuchButton { name: "red".into() },
        Said::UnknownSignal { name: "wobble".into() },
        Said::ProgramError {
            error: cablebot_shared::reactive::RuntimeError::DivisionByZero {
                at: cablebot_shared::reactive::Span::default(),
            },
        },
        Said::ProgramError {
            error: cablebot_shared::reactive::RuntimeError::NotConstructive,
        },
        Said::AtColumn {
            line: 3,
            column: 7,
            said: Box::new(Said::WorkspaceRefused { refusal: below_floor() }),
        },
        Said::InLine {
            line: 3,
            said: Box::new(Said::NoSavedPosition { name: "desk".into() }),
        },
        Said::Bump { magnitude_m_s2: 4.2 },
        Said::PlatformPhoneLost {
            silent_s: 0.52,
            max_s: 0.5,
        },
        Said::PlatformTaken { client: "c-1".into() },
        Said::SimulatedPhoneOnPlatform,
        Said::PlatformNotDesignated,
        Said::PlatformReplaced,
        Said::PlatformUndesignated,
        Said::NoPlatformPhone,
        Said::AlignPhoneChanged,
        Said::AlignRefused {
            refusal: AlignRefusal::NonFinite { index: 12 },
        },
        Said::AlignRefused {
            refusal: AlignRefusal::TooSmall {
                largest_m_s2: 0.01,
                min_m_s2: 0.05,
            },
        },
        Said::AlignRefused {
            refusal: AlignRefusal::TooFewPairs { got: 3, min: 20 },
        },
        Said::AlignRefused {
            refusal: AlignRefusal::BadVertical { magnitude_m_s2: 4.0 },
        },
        Said::AlignRefused {
            refusal: AlignRefusal::Collinear {
                spread: 0.01,
                min_spread: 0.2,
            },
        },
        Said::AlignRefused {
            refusal: AlignRefusal::NotFollowing {
                relative_residual: 0.9,
                max: 0.5,
            },
        },
        Said::CoilsTooClose {
            coil: "D".into(),
            other: "C".into(),
            min_cm: 1.0,
        },
        Said::CoilsOnALine,
        Said::CoilBelowFloor {
            coil: coil(),
            z_m: -2.0,
            floor_m: 0.0,
        },
        Said::RecordTurning { coil: coil() },
        Said::NoFit,
        Said::FitOutdated,
        Said::NoCalibrationHistory,
        Said::NoPoses { min: 6 },
        Said::DrumRadiusRange {
            value_mm: 500.0,
            min_mm: 2.0,
            max_mm: 200.0,
        },
        Said::FewGoodPoses {
            available: 12,
            min_sigma: 0.4,
        },
        Said::ConfigNotSaved {
            path: "/var/lib/cablebot/cablebot.toml".into(),
            detail: "No space left on device (os error 28)".into(),
        },
        Said::Geometry {
            error: GeometryError::TriangleInequality {
                face: "ABD".into(),
                longest_m: 5.0,
                other_sum_m: 4.0,
            },
        },
        Said::Geometry {
            error: GeometryError::CayleyMenger {
                z_d_squared_m2: -0.5,
                tolerance_m2: 0.01,
            },
        },
        Said::Geometry {
            error: GeometryError::DistanceBelowHeightDifference {
                pair: "AC".into(),
                distance_m: 0.1,
                height_difference_m: 0.5,
            },
        },
        Said::Geometry {
            error: GeometryError::TooFewPoses { needed: 6, given: 2 },
        },
        Said::Geometry {
            error: GeometryError::PosesBunched {
                spread_m: 0.05,
                needed_m: 0.3,
            },
        },
        Said::Geometry {
            error: GeometryError::non_finite("target.x"),
        },
        Said::Geometry {
            error: GeometryError::Refused(below_floor()),
        },
    ];
    for fault in faults() {
        all.push(Said::CoilFault {
            coil: coil(),
            fault: fault.clone(),
        });
        all.push(Said::CoilNotReady {
            coil: coil(),
            fault: fault.clone(),
        });
        all.push(Said::Fault { fault });
    }
    for moving in motions() {
        all.push(Said::Busy { moving });
    }
    // The page's own, when no answer it understands came back.
    all.extend([
        Said::NoAnswer,
        Said::AnswerNotUnderstood,
        Said::HttpStatus { status: 502 },
    ]);
    all
}

fn faults() -> Vec<DriveFault> {
    vec![
        DriveFault::NotDetected,
        DriveFault::FailsafeExpired,
        DriveFault::NoAnswer { ms: 100 },
        DriveFault::StopNotTaken { ms: 250 },
        DriveFault::Limit {
            quantity: "velocity".into(),
            value: 9000.0,
            limit: 8000.0,
        },
        DriveFault::Communication {
            detail: "cable snagged".into(),
        },
    ]
}

fn motions() -> Vec<MotionName> {
    let coil = || "A".to_string();
    vec![
        MotionName::MoveTo {
            target: [1.9, 1.2, 0.8],
        },
        MotionName::Jog {
            axis: "z".into(),
            delta_m: -0.05,
        },
        MotionName::GoToPosition { name: "desk".into() },
        MotionName::StepCoil {
            coil: coil(),
            turns: 0.5,
        },
        MotionName::StepCoil {
            coil: coil(),
            turns: -0.5,
        },
        MotionName::RunCoil {
            coil: coil(),
            wind: true,
        },
        MotionName::RunCoil {
            coil: coil(),
            wind: false,
        },
        MotionName::ZeroCoil { coil: coil() },
        MotionName::RestoreLengths,
        MotionName::HoldJog {
            axis: "x".into(),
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
        MotionName::Program { name: None },
        MotionName::Program {
            name: Some("square".into()),
        },
        MotionName::AlignPlatform,
    ]
}

#[test]
fn every_code_the_server_can_say_comes_out_in_french() {
    let examples = examples();
    let mut covered = [false; KINDS];
    for example in &examples {
        covered[kind(example)] = true;
    }
    // `Detail` is the one kind left in the server's words (what only a script can cause).
    covered[kind(&Said::Detail { text: String::new() })] = true;
    let missing: Vec<usize> = (0..KINDS).filter(|&k| !covered[k]).collect();
    assert!(missing.is_empty(), "kinds without an example: {missing:?}");
    for example in &examples {
        let (en, fr) = (said(Locale::en, example), said(Locale::fr, example));
        assert!(!en.is_empty() && !en.contains("{{"), "{example:?}: {en}");
        assert_ne!(en, fr, "{example:?} is not translated");
        // A Display of the geometry layer (its own English) would show up as the same text in both.
        assert!(
            !fr.contains(" is ") && !fr.contains(" the "),
            "{example:?} is partly English: {fr}"
        );
    }
    for m in motions() {
        assert_ne!(motion(Locale::en, &m), motion(Locale::fr, &m), "{m:?}");
    }
    for f in faults()
        .iter()
        .filter(|f| !matches!(f, DriveFault::Communication { .. }))
    {
        assert_ne!(fault(Locale::en, f), fault(Locale::fr, f), "{f:?}");
    }
}

/// The index of each kind of [`GeometryError`]: no `_` arm, so a new kind cannot be left out of
/// [`geometry_examples`] (nor, since `said::geometry` matches the same way, out of the translations).
fn geometry_kind(error: &GeometryError) -> usize {
    match error {
        GeometryError::NonFinite { .. } => 0,
        GeometryError::NonPositive { .. } => 1,
        GeometryError::OutOfRange { .. } => 2,
        GeometryError::CoilCount { .. } => 3,
        GeometryError::WrongCount { .. } => 4,
        GeometryError::DegenerateLayout { .. } => 5,
        GeometryError::TriangleInequality { .. } => 6,
        GeometryError::CayleyMenger { .. } => 7,
        GeometryError::DistanceBelowHeightDifference { .. } => 8,
        GeometryError::NoCommonPoint { .. } => 9,
        GeometryError::NotConverged { .. } => 10,
        GeometryError::TooFewPoses { .. } => 11,
        GeometryError::PosesBunched { .. } => 12,
        GeometryError::PoorlyDetermined { .. } => 13,
        GeometryError::Refused(_) => 14,
    }
}
const GEOMETRY_KINDS: usize = 15;

/// Refusals made by the geometry layer itself where a page can cause them, so their field names, counts and
/// reasons are the words it really writes (a change of wording there shows up here, not on a French page).
fn geometry_examples() -> Vec<GeometryError> {
    let square = [
        vec3(0.0, 0.0, 2.0),
        vec3(3.0, 0.0, 2.0),
        vec3(3.0, 3.0, 2.0),
        vec3(0.0, 3.0, 2.0),
    ];
    let six = TetraDistances::from_coils(&square).to_pairs();
    let heights = [2.0; 4];
    // Setup's trilateration with AB + BC = AC: A, B and C on one line.
    let collinear = TetraDistances {
        ab: 1.0,
        ac: 2.0,
        ad: 1.5,
        bc: 1.0,
        bd: 1.2,
        cd: 1.3,
    };
    let mut errors = vec![
        cablebot_shared::trilaterate(&collinear, &TrilaterationOptions::default()).refused(),
        // Setup's coordinate check with every coil on one line.
        cablebot_shared::spheres::ThreeSphereFrame::best(&[
            vec3(0.0, 0.0, 2.0),
            vec3(1.0, 0.0, 2.0),
            vec3(2.0, 0.0, 2.0),
        ])
        .refused(),
        cablebot_shared::trilaterate_with_heights(&six, &[f64::NAN, 2.0, 2.0, 2.0]).refused(),
        cablebot_shared::trilaterate_with_heights(&six, &[2.0e7, 2.0, 2.0, 2.0]).refused(),
        cablebot_shared::trilaterate_with_heights(&[1.0, 1.0, 1.0, 1.0, 1.0, -1.0], &heights).refused(),
        cablebot_shared::trilaterate_with_heights(&six, &heights[..3]).refused(),
        cablebot_shared::trilaterate_with_heights(&six[..5], &heights).refused(),
        cablebot_shared::forward_kinematics(&square, &[1.0; 3]).refused(),
        cablebot_shared::forward_kinematics(&square, &[1.0, -1.0, 1.0, 1.0]).refused(),
        cablebot_shared::forward_kinematics(&square, &[1.0, 1.0, f64::NAN, 1.0]).refused(),
        cablebot_shared::point::check_coils(&square[..2]).refused(),
        cablebot_shared::point::check_coils(&[square[0], square[1], vec3(0.0, f64::NAN, 2.0)]).refused(),
        WinchModel {
            drum_radius_m: -0.01,
            ..WinchModel::default()
        }
        .validate(1)
        .refused(),
        cablebot_shared::lowest_point_in_balls(&square, &[0.5; 4]).refused(),
        GeometryError::NotConverged {
            what: "forward kinematics".into(),
            iterations: 50,
        },
        // The calibration data's own names, as `calibration::data` and `calibration::poses` write them.
        GeometryError::WrongCount {
            what: "motor counts in pose 3".into(),
            expected: 4,
            got: 3,
        },
        GeometryError::WrongCount {
            what: "well-conditioned reachable poses (grid candidates that pass)".into(),
            expected: 12,
            got: 7,
        },
        GeometryError::non_finite("pose 2 counts B"),
        GeometryError::non_finite("pose 4 known position.z"),
        GeometryError::non_finite("pose 1 known position σ"),
        GeometryError::OutOfRange {
            field: "tape distance coil".into(),
            value: 5.0,
            min: 0.0,
            max: 3.0,
        },
        GeometryError::DegenerateLayout {
            reason: "tape distance from coil C to itself".into(),
        },
        // The planner's and the winch's.
        GeometryError::NonPositive {
            field: "direction length".into(),
            value: 0.0,
        },
        GeometryError::OutOfRange {
            field: "cable number".into(),
            value: 4.0,
            min: 0.0,
            max: 3.0,
        },
        GeometryError::OutOfRange {
            field: "cable length (more than the drum holds)".into(),
            value: 7.5,
            min: 0.0,
            max: 6.0,
        },
        GeometryError::OutOfRange {
            field: "motor position (drum would be empty)".into(),
            value: 250000.0,
            min: -10.0,
            max: 200000.0,
        },
        GeometryError::DegenerateLayout {
            reason: "the distances do not fix the horizontal layout (coils on one line?)".into(),
        },
        GeometryError::PoorlyDetermined {
            mode: "a weak shape mode moving coil C.z, offset C, drum radius A together".into(),
            uncertainty_m: 0.02,
            advice: "the coil heights measured from the floor, or tape distances between the coils, or more poses \
                     spread over the workspace (near its edges and at different heights)"
                .into(),
        },
        GeometryError::PoorlyDetermined {
            mode: "a rotation of the whole robot about the vertical".into(),
            uncertainty_m: f64::INFINITY,
            advice: "a known platform position (the home mark)".into(),
        },
    ];
    for example in examples() {
        if let Said::Geometry { error } | Said::PositionUnknownBecause { error } = example {
            errors.push(error);
        }
    }
    errors
}

#[test]
fn every_geometry_refusal_comes_out_in_french_and_in_the_servers_english() {
    let examples = geometry_examples();
    let mut covered = [false; GEOMETRY_KINDS];
    for example in &examples {
        covered[geometry_kind(example)] = true;
    }
    let missing: Vec<usize> = (0..GEOMETRY_KINDS).filter(|&k| !covered[k]).collect();
    assert!(missing.is_empty(), "geometry kinds without an example: {missing:?}");
    // Words of the geometry layer's English that no French sentence has.
    let english = [
        " is ",
        " the ",
        "coil ",
        "coils ",
        "height",
        "length",
        "must",
        "expected",
        "got ",
        "winch",
        "degenerate",
        "converge",
        "reach",
        "lie on",
        "offset",
        "drum radius",
        "shape mode",
        "whole robot",
        "tape",
        "poses spread",
    ];
    for example in &examples {
        let (en, fr) = (geometry(Locale::en, example), geometry(Locale::fr, example));
        // The page in English reads as the server's `reason` does (with a real ² for the reason's `^2`).
        assert_eq!(en, example.to_string().replace("^2", "²"), "{example:?}");
        assert!(!fr.contains("{{"), "{example:?}: {fr}");
        let left: Vec<_> = english.iter().filter(|w| fr.contains(*w)).collect();
        assert!(left.is_empty(), "{example:?} is partly English ({left:?}): {fr}");
    }
}

#[test]
fn the_json_reason_keeps_the_english_words_scripts_know() {
    let busy = Said::Busy {
        moving: MotionName::MoveTo {
            target: [1.9, 1.2, 0.8],
        },
    };
    assert_eq!(
        busy.to_string(),
        "busy: move to (1.900, 1.200, 0.800) is running; press Stop or wait for it to finish"
    );
    assert_eq!(
        Said::HeartbeatLost {
            silent_s: 0.5,
            max_s: 0.5
        }
        .to_string(),
        "heartbeat lost: no heartbeat for 0.50 s (at most 0.5 s allowed)"
    );
    assert_eq!(
        Said::InLine {
            line: 2,
            said: Box::new(Said::WorkspaceRefused { refusal: below_floor() }),
        }
        .to_string(),
        "line 2: refused by the workspace check: the target is -0.200 m high, below the floor at 0.000 m"
    );
    assert_eq!(
        cablebot_app::said::step_label(Locale::en, "2.1", &Step::MoveBy { delta: [0.3, 0.0, 0.0] }),
        "step 2.1 (move by (+0.300, +0.000, +0.000))"
    );
    assert_eq!(
        Said::Bump { magnitude_m_s2: 4.2 }.to_string(),
        "bump: 4.2 m/s² measured on the platform"
    );
    assert_eq!(step(Locale::en, &Step::Wait { seconds: 1.5 }), "wait 1.5 s");
    assert_eq!(step(Locale::fr, &Step::Wait { seconds: 1.5 }), "attendre 1.5 s");
}

#[test]
fn a_said_reads_back_from_its_json() {
    for example in examples() {
        let json = serde_json::to_string(&example).expect("serialises");
        let back: Said = serde_json::from_str(&json).unwrap_or_else(|e| panic!("{json}: {e}"));
        assert_eq!(back, example, "{json}");
    }
}

fn program_diagnostics(source: &str) -> Vec<cablebot_shared::reactive::Diagnostic> {
    cablebot_shared::reactive::compile(source).err().unwrap_or_default()
}

/// Every message of the program checker, in both languages: a program that makes each one, and the words the
/// page shows for it.
#[test]
fn every_program_checker_message_comes_out_in_french_with_its_place() {
    use cablebot_app::program_said::diagnostic;
    let programs = [
        "move to (1, 1)",
        "go \"home",
        "loop {",
        "wait 1e999 s",
        "repeat 2.5 { wait 1 s }",
        "repeat 2000000 { wait 1 s }",
        "wait -1 s",
        "coil Z wind 1",
        "go \"\"",
        "emit bump",
        "loop { emit x }",
        "par { move to (1, 1, 1) } and { move to (2, 2, 1) }",
        "par { abort { wait 1 s; emit x } when y } and { await x; emit y }",
        "await lonely",
        "move sideways",
        "abort { wait 1 s } whne bump",
        "await 0 bump",
        "trap t { pause }\nexit t",
        "emit x(n)",
        "emit x(foo(1))",
        "emit x(?bump)",
        "move to (1 / 0, 1, 1)",
        "move to (√-1, 1, 1)",
        "var n = 0\npar { n = 1; pause } and { emit x(n) }",
        "var n = 0\nif n { pause }",
        "emit x(1 +)",
        "if { pause }",
        "var n 0",
        "emit s(?s + 1)",
    ];
    let mut codes = std::collections::BTreeSet::new();
    for program in programs {
        let diagnostics = program_diagnostics(program);
        let found = match cablebot_shared::reactive::compile(program) {
            Ok(checked) => checked.warnings().to_vec(),
            Err(_) => diagnostics,
        };
        assert!(!found.is_empty(), "{program}: no diagnostic");
        for d in &found {
            let (en, fr) = (diagnostic(Locale::en, d), diagnostic(Locale::fr, d));
            let place = (d.span.start.line, d.span.start.column);
            assert!(
                en.starts_with(&format!("line {}, column {}: ", place.0, place.1)),
                "{program}: {en}"
            );
            assert!(
                fr.starts_with(&format!("ligne {}, colonne {} : ", place.0, place.1)),
                "{program}: {fr}"
            );
            assert!(!en.contains("{{") && !fr.contains("{{"), "{en} / {fr}");
            assert_ne!(en, fr, "{program}: {en}");
            assert!(
                !fr.contains(" the ") && !fr.contains("expected"),
                "{program}: partly English: {fr}"
            );
            codes.insert(
                serde_json::to_value(&d.code).unwrap()["code"]
                    .as_str()
                    .unwrap()
                    .to_string(),
            );
        }
    }
    for code in [
        "expected",
        "unclosed_string",
        "unclosed_brace",
        "number_not_finite",
        "not_a_whole_number",
        "number_too_large",
        "negative",
        "unknown_coil",
        "empty_name",
        "emit_input",
        "instantaneous_loop",
        "concurrent_motions",
        "causality_cycle",
        "never_emitted",
        "count_zero",
        "unknown_trap",
        "unknown_variable",
        "unknown_function",
        "input_value",
        "division_by_zero",
        "square_root_of_negative",
        "shared_variable",
        "variable_not_signal",
        "value_cycle",
    ] {
        assert!(codes.contains(code), "no program above says {code}: {codes:?}");
    }
}

/// Every run-time error of a program, in both languages, with its place.
#[test]
fn every_program_runtime_error_comes_out_in_french_with_its_place() {
    use cablebot_app::program_said::runtime;
    use cablebot_shared::reactive::{Pos, RuntimeError, Span};
    let at = Span {
        start: Pos {
            line: 3,
            column: 7,
            offset: 20,
        },
        end: Pos::default(),
    };
    let errors = [
        RuntimeError::NotConstructive,
        RuntimeError::DivisionByZero { at },
        RuntimeError::SquareRootOfNegative { at },
        RuntimeError::TooLarge { at },
        RuntimeError::NoValue { signal: "h".into(), at },
        RuntimeError::UnknownVariable { name: "n".into(), at },
        RuntimeError::ValueConflict { signal: "h".into(), at },
        RuntimeError::CoordinateTooLarge { at },
    ];
    for error in errors {
        let (en, fr) = (runtime(Locale::en, &error), runtime(Locale::fr, &error));
        assert_ne!(en, fr);
        assert!(!en.contains("{{") && !fr.contains("{{"), "{en} / {fr}");
        if error.span().is_some() {
            assert!(en.starts_with("line 3, column 7: "), "{en}");
            assert!(fr.starts_with("ligne 3, colonne 7 : "), "{fr}");
        }
    }
}

/// A causality refusal explains, in both languages: the signals, what goes wrong, the lines that test and emit
/// them, and an instant in which it happens (where the program waits, how it gets there, the inputs).
#[test]
fn a_causality_refusal_explains_in_both_languages() {
    use cablebot_app::program_said::{diagnostic, message};
    use cablebot_shared::reactive::Code;
    let first = &program_diagnostics("present s { } else { emit s }")[0];
    assert_eq!(
        diagnostic(Locale::en, first),
        "line 1, column 9: whether s is present cannot be settled in the instant without guessing: no answer holds \
         (present only if absent). s, tested at line 1, decides whether s is emitted at line 1. It happens in the \
         first instant, with no input"
    );
    assert_eq!(
        diagnostic(Locale::fr, first),
        "ligne 1, colonne 9 : on ne peut pas savoir sans deviner si s est présent dans l'instant : aucune réponse ne \
         tient (présent seulement s'il est absent). s, testé ligne 1, décide si s est émis ligne 1. Cela arrive au \
         premier instant, avec aucune entrée"
    );
    let later = &program_diagnostics(
        "await bump\nwait 1 s\npar {\n  loop { await a; emit b }\n} and {\n  loop { await b; present button go { emit a } }\n}",
    )[0];
    assert_eq!(
        diagnostic(Locale::en, later),
        "line 4, column 16: whether a and b are present cannot be settled in the instant without guessing: more \
         than one answer holds (present, or absent), and nothing decides between them. a, tested at line 4, \
         decides whether b is emitted at line 4, and b, tested at line 6, decides whether a is emitted at line 6. \
         It happens when the program waits at line 4 and line 6 (after an instant with no input, then an instant \
         with bump, then an instant with the wait of line 2 ending), in an instant with button go"
    );
    assert_eq!(
        diagnostic(Locale::fr, later),
        "ligne 4, colonne 16 : on ne peut pas savoir sans deviner si a et b sont présents dans l'instant : \
         plusieurs réponses tiennent (présent, ou absent), et rien ne les départage. a, testé ligne 4, décide si b \
         est émis ligne 4, et b, testé ligne 6, décide si a est émis ligne 6. Cela arrive quand le programme \
         attend à la ligne 4 et à la ligne 6 (après un instant sans entrée, puis un instant avec choc, puis un \
         instant avec la fin de l'attente de la ligne 2), dans un instant avec bouton go"
    );
    // The refusal quoted in docs/REACTIVE.md ("Causality").
    let doc = &program_diagnostics("par { loop { await a; emit b } } and { loop { await b; emit a } }")[0];
    assert_eq!(
        diagnostic(Locale::en, doc),
        "line 1, column 20: whether a and b are present cannot be settled in the instant without guessing: more \
         than one answer holds (present, or absent), and nothing decides between them. a, tested at line 1, \
         decides whether b is emitted at line 1, and b, tested at line 1, decides whether a is emitted at line 1. \
         It happens when the program waits at line 1 (after an instant with no input), in an instant with no input"
    );
    let too_large = Code::CausalityTooLarge {
        states: 4000,
        signals: vec!["o".into(), "p".into()],
    };
    assert_eq!(
        message(Locale::en, &too_large),
        "the program is too large for the causality check: it stopped after 4000 situations of the program, before \
         it could settle o and p. Make it smaller (fewer par branches waiting at once)"
    );
    assert!(message(Locale::fr, &too_large).starts_with("le programme est trop grand"));
}
