//! The tagged enums of this crate read back what serde's derive writes, every variant, the tag anywhere; and a
//! wrongly shaped object is refused with serde's words, naming what is wrong.

use super::{round_trip_tags, Value};
use crate::reactive::ast::{Pos, Signal as ProgramSignal, Span};
use crate::reactive::diagnostic::{
    Code, Cycle, CycleKind, CycleLink, ExampleEvent, ExampleInstant, Expected, Found, LoopKind,
};
use crate::reactive::{Builtin, Keyword, RuntimeError};
use crate::sensors::{AlignRefusal, Signal};
use crate::{GeometryError, Refusal};

/// Every variant has a sample, and each reads back equal.
fn covers<T>(samples: &[T], tag: &str, variants: usize)
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let tags = round_trip_tags(samples, tag).unwrap_or_else(|why| panic!("{why}"));
    assert_eq!(tags.len(), variants, "a sample for every variant: {tags:?}");
}

fn pos(line: u32) -> Pos {
    Pos {
        line,
        column: 2,
        offset: 17,
    }
}

/// Property tests run natively (proptest is not built for WASM).
#[cfg(not(target_arch = "wasm32"))]
mod properties {
    use super::round_trip_tags;
    use crate::sensors::{AlignRefusal, Signal};
    use proptest::prelude::*;

    fn signal_strategy() -> impl Strategy<Value = Signal> {
        let f = || -1.0e6..1.0e6f64;
        prop_oneof![
            (f(), f()).prop_map(|(t_ms, magnitude_m_s2)| Signal::Bump { t_ms, magnitude_m_s2 }),
            (f(), f(), f()).prop_map(|(t_ms, peak_m_s2, duration_ms)| Signal::BumpEnded {
                t_ms,
                peak_m_s2,
                duration_ms
            }),
            (f(), f()).prop_map(|(t_ms, tilt_deg)| Signal::TiltEntered { t_ms, tilt_deg }),
            (f(), f()).prop_map(|(t_ms, tilt_deg)| Signal::TiltLeft { t_ms, tilt_deg }),
            (f(), f()).prop_map(|(t_ms, rms_m_s2)| Signal::ShakeStarted { t_ms, rms_m_s2 }),
            (f(), f()).prop_map(|(t_ms, rms_m_s2)| Signal::ShakeEnded { t_ms, rms_m_s2 }),
        ]
    }

    proptest! {
        #[test]
        fn a_signal_reads_back_what_serde_writes(signal in signal_strategy()) {
            let tags = round_trip_tags(&[signal], "signal").map_err(TestCaseError::fail)?;
            prop_assert_eq!(tags.len(), 1);
        }

        #[test]
        fn an_align_refusal_reads_back_what_serde_writes(
            index in 0usize..1000, a in -1.0e3..1.0e3f64, b in -1.0e3..1.0e3f64, n in 0usize..100
        ) {
            let samples = [
                AlignRefusal::NonFinite { index },
                AlignRefusal::TooSmall { largest_m_s2: a, min_m_s2: b },
                AlignRefusal::TooFewPairs { got: index, min: n },
                AlignRefusal::BadVertical { magnitude_m_s2: a },
                AlignRefusal::Collinear { spread: a, min_spread: b },
                AlignRefusal::NotFollowing { relative_residual: a, max: b },
            ];
            let tags = round_trip_tags(&samples, "code").map_err(TestCaseError::fail)?;
            prop_assert_eq!(tags.len(), AlignRefusal::VARIANT_COUNT);
        }
    }
}

#[test]
fn every_signal_has_a_sample() {
    let samples = [
        Signal::Bump {
            t_ms: 1520.0,
            magnitude_m_s2: 4.2,
        },
        Signal::BumpEnded {
            t_ms: 1600.0,
            peak_m_s2: 6.0,
            duration_ms: 80.0,
        },
        Signal::TiltEntered {
            t_ms: 1.0,
            tilt_deg: 12.5,
        },
        Signal::TiltLeft {
            t_ms: 2.0,
            tilt_deg: 3.0,
        },
        Signal::ShakeStarted {
            t_ms: 3.0,
            rms_m_s2: 1.5,
        },
        Signal::ShakeEnded {
            t_ms: 4.0,
            rms_m_s2: 0.5,
        },
    ];
    covers(&samples, "signal", Signal::VARIANT_COUNT);
}

#[test]
fn every_align_refusal_has_a_sample() {
    let samples = [
        AlignRefusal::NonFinite { index: 3 },
        AlignRefusal::TooSmall {
            largest_m_s2: 0.01,
            min_m_s2: 0.05,
        },
        AlignRefusal::TooFewPairs { got: 2, min: 6 },
        AlignRefusal::BadVertical { magnitude_m_s2: 7.5 },
        AlignRefusal::Collinear {
            spread: 0.01,
            min_spread: 0.2,
        },
        AlignRefusal::NotFollowing {
            relative_residual: 0.9,
            max: 0.5,
        },
    ];
    covers(&samples, "code", AlignRefusal::VARIANT_COUNT);
}

#[test]
fn every_expected_and_found_reads_back() {
    let expected = [
        Expected::Statement,
        Expected::Keyword(Keyword::MoveTo),
        Expected::Number,
        Expected::Signal,
        Expected::Name,
        Expected::QuotedName,
        Expected::TimeUnit,
        Expected::CoilLetter,
        Expected::WindOrUnwind,
        Expected::ToOrBy,
        Expected::OpenBrace,
        Expected::CloseBrace,
        Expected::OpenParen,
        Expected::CloseParen,
        Expected::Comma,
        Expected::StatementEnd,
        Expected::At,
        Expected::Expression,
        Expected::Condition,
        Expected::Equals,
    ];
    covers(&expected, "kind", Expected::VARIANT_COUNT);
    covers(
        &[Found::EndOfProgram, Found::Text("{".into())],
        "kind",
        Found::VARIANT_COUNT,
    );
}

#[test]
fn every_example_event_and_code_reads_back() {
    let events = [
        ExampleEvent::Arrives { at: pos(1) },
        ExampleEvent::WaitEnds { at: pos(2) },
        ExampleEvent::CountReached { at: pos(3) },
        ExampleEvent::TimesOut { at: pos(4) },
        ExampleEvent::LastRound { at: pos(5) },
        ExampleEvent::Holds { at: pos(6) },
    ];
    covers(&events, "event", ExampleEvent::VARIANT_COUNT);

    let instant = ExampleInstant {
        inputs: vec![
            ProgramSignal::Builtin(Builtin::Arrived),
            ProgramSignal::Button("red".into()),
        ],
        events: events.to_vec(),
    };
    let name = || "s".to_string();
    let codes = [
        Code::Expected {
            expected: Expected::Keyword(Keyword::MoveTo),
            found: Found::Text("x".into()),
        },
        Code::UnclosedString,
        Code::UnclosedBrace,
        Code::NumberNotFinite,
        Code::NotAWholeNumber,
        Code::CountZero,
        Code::NumberTooLarge { max: 1000.0 },
        Code::Negative,
        Code::UnknownCoil { name: "Z".into() },
        Code::EmptyName,
        Code::SourceTooLong { max_bytes: 20_000 },
        Code::TooDeep { max: 32 },
        Code::TooManyStatements { max: 2000 },
        Code::NotAnInput { name: name() },
        Code::EmitInput {
            signal: ProgramSignal::Builtin(Builtin::Arrived),
        },
        Code::InstantaneousLoop { kind: LoopKind::Repeat },
        Code::UnknownTrap { name: name() },
        Code::ConcurrentMotions { other: pos(9) },
        Code::CausalityCycle(Box::new(Cycle {
            signal: name(),
            through: vec![name()],
            kind: CycleKind::SeveralAnswers,
            links: vec![CycleLink {
                tested: name(),
                test_at: pos(1),
                emitted: name(),
                emit_at: pos(2),
            }],
            waiting_at: vec![pos(3)],
            before: vec![ExampleInstant::default()],
            instant,
        })),
        Code::CausalityTooLarge {
            states: 5000,
            signals: vec![name()],
        },
        Code::NeverEmitted { name: name() },
        Code::UnknownVariable { name: name() },
        Code::UnknownFunction { name: name() },
        Code::InputValue {
            signal: ProgramSignal::Emitted(name()),
        },
        Code::DivisionByZero,
        Code::SquareRootOfNegative,
        Code::SharedVariable {
            name: name(),
            other: pos(4),
        },
        Code::VariableNotSignal { name: name() },
        Code::ValueCycle {
            signal: name(),
            through: vec![name(), name()],
        },
    ];
    covers(&codes, "code", Code::VARIANT_COUNT);
    // Inside a diagnostic, as `/api/programs/check` answers.
    let diagnostic = crate::reactive::Diagnostic {
        severity: crate::reactive::diagnostic::Severity::Error,
        span: Span {
            start: pos(1),
            end: pos(2),
        },
        code: codes[0].clone(),
    };
    let text = serde_json::to_string(&diagnostic).expect("written");
    assert_eq!(
        serde_json::from_str::<crate::reactive::Diagnostic>(&text).expect("read"),
        diagnostic
    );
}

/// The error serde's derive gives, or ours: the message of reading `text` as `T`.
fn refusal<T: serde::de::DeserializeOwned + std::fmt::Debug>(text: &str) -> String {
    serde_json::from_str::<T>(text).expect_err(text).to_string()
}

#[test]
fn a_wrongly_shaped_object_is_refused_naming_what_is_wrong() {
    assert_eq!(
        refusal::<Signal>(r#"{"t_ms": 1.0, "magnitude_m_s2": 2.0}"#),
        "missing field `signal`"
    );
    let unknown = refusal::<Signal>(r#"{"signal": "knock", "t_ms": 1.0}"#);
    assert!(
        unknown.starts_with("unknown variant `knock`, expected one of `bump`, `bump_ended`"),
        "{unknown}"
    );
    assert_eq!(
        refusal::<Signal>(r#"{"signal": "bump", "t_ms": 1.0}"#),
        "missing field `magnitude_m_s2`"
    );
    assert_eq!(
        refusal::<Signal>(r#"{"signal": "bump", "t_ms": "soon", "magnitude_m_s2": 2.0}"#),
        "invalid type: string \"soon\", expected f64"
    );
    assert_eq!(
        refusal::<Signal>(r#""bump""#),
        "invalid type: string \"bump\", expected internally tagged enum Signal"
    );
    assert_eq!(
        refusal::<Signal>(r#"{"signal": 3}"#),
        "invalid type: integer `3`, expected variant identifier"
    );
    assert_eq!(refusal::<Expected>(r#"{"kind": "keyword"}"#), "missing field `keyword`");
    assert_eq!(
        refusal::<Expected>("[]"),
        "invalid type: sequence, expected adjacently tagged enum Expected"
    );
    assert_eq!(refusal::<Found>(r#"{"text": "x"}"#), "missing field `kind`");
}

#[test]
fn fields_beyond_the_variant_are_ignored_as_serde_does() {
    let read: Signal =
        serde_json::from_str(r#"{"t_ms": 1.0, "extra": [1], "signal": "tilt_left", "tilt_deg": 2.0}"#).expect("read");
    assert_eq!(
        read,
        Signal::TiltLeft {
            t_ms: 1.0,
            tilt_deg: 2.0
        }
    );
    let unit: Found = serde_json::from_str(r#"{"kind": "end_of_program", "text": null}"#).expect("read");
    assert_eq!(unit, Found::EndOfProgram);
}

#[test]
fn a_field_is_taken_by_its_name_and_a_missing_option_is_none() {
    let Value::Object(mut object) = serde_json::json!({"t_ms": 2.5, "note": null}) else {
        unreachable!("an object")
    };
    assert_eq!(
        super::field::<Option<String>>(&mut object, "name").expect("absent"),
        None
    );
    assert_eq!(super::field::<Option<String>>(&mut object, "note").expect("null"), None);
    assert_eq!(
        super::field::<String>(&mut object, "name")
            .expect_err("absent")
            .to_string(),
        "missing field `name`"
    );
    assert_eq!(super::field::<f64>(&mut object, "t_ms").expect("present"), 2.5);
    // Taken out: the same field cannot be read twice.
    assert_eq!(
        super::field::<f64>(&mut object, "t_ms").expect_err("taken").to_string(),
        "missing field `t_ms`"
    );
}

/// Every variant of the externally tagged enums has a sample, and each reads back equal.
fn covers_names<T>(samples: &[T], variants: usize)
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let names = super::round_trip_names(samples).unwrap_or_else(|why| panic!("{why}"));
    assert_eq!(names.len(), variants, "a sample for every variant: {names:?}");
}

fn refusals() -> Vec<Refusal> {
    vec![
        Refusal::InvalidTarget {
            reason: "target.x is NaN".into(),
        },
        Refusal::BelowFloor {
            z_m: -0.25,
            floor_m: 0.0,
        },
        Refusal::TooCloseToCoils {
            cable: 'B',
            below_m: 0.05,
            min_m: 0.2,
        },
        Refusal::CableTooLong {
            cable: 'C',
            needed_m: 7.5,
            max_m: 6.0,
        },
        Refusal::CableTooShort {
            cable: 'D',
            needed_m: 0.1,
            min_m: 0.3,
        },
        Refusal::Slack {
            cable: 'A',
            best_n: 0.5,
            min_n: 2.0,
        },
        Refusal::TensionTooHigh {
            cable: 'A',
            needed_n: 120.0,
            max_n: 80.0,
        },
    ]
}

#[test]
fn the_externally_tagged_enums_read_back_what_serde_writes() {
    covers_names(&refusals(), Refusal::VARIANT_COUNT);
    let mut geometry = vec![
        GeometryError::non_finite("target.x"),
        GeometryError::NonPositive {
            field: "drum radius".into(),
            value: -1.0,
        },
        GeometryError::OutOfRange {
            field: "z".into(),
            value: 9.0,
            min: 0.0,
            max: 3.0,
        },
        GeometryError::CoilCount { got: 2, min: 3, max: 8 },
        GeometryError::WrongCount {
            what: "cable lengths".into(),
            expected: 4,
            got: 3,
        },
        GeometryError::DegenerateLayout {
            reason: "coils on one line".into(),
        },
        GeometryError::TriangleInequality {
            face: "ABD".into(),
            longest_m: 5.0,
            other_sum_m: 4.0,
        },
        GeometryError::CayleyMenger {
            z_d_squared_m2: -0.5,
            tolerance_m2: 0.01,
        },
        GeometryError::DistanceBelowHeightDifference {
            pair: "AC".into(),
            distance_m: 0.1,
            height_difference_m: 0.5,
        },
        GeometryError::NoCommonPoint {
            detail: "no point lies within reach".into(),
        },
        GeometryError::NotConverged {
            what: "forward kinematics".into(),
            iterations: 50,
        },
        GeometryError::TooFewPoses { needed: 6, given: 2 },
        GeometryError::PosesBunched {
            spread_m: 0.05,
            needed_m: 0.3,
        },
        GeometryError::PoorlyDetermined {
            mode: "a shift along x".into(),
            uncertainty_m: 0.02,
            advice: "more poses spread along x".into(),
        },
    ];
    geometry.extend(refusals().into_iter().map(GeometryError::Refused));
    covers_names(&geometry, GeometryError::VARIANT_COUNT);
    let at = Span {
        start: pos(3),
        end: pos(4),
    };
    let runtime = [
        RuntimeError::NotConstructive,
        RuntimeError::DivisionByZero { at },
        RuntimeError::SquareRootOfNegative { at },
        RuntimeError::TooLarge { at },
        RuntimeError::NoValue { signal: "h".into(), at },
        RuntimeError::UnknownVariable { name: "n".into(), at },
        RuntimeError::ValueConflict { signal: "h".into(), at },
        RuntimeError::CoordinateTooLarge { at },
    ];
    covers_names(&runtime, RuntimeError::VARIANT_COUNT);
}

#[test]
fn a_wrongly_shaped_externally_tagged_value_is_refused_naming_what_is_wrong() {
    assert_eq!(
        refusal::<Refusal>(r#"{"BelowFloor": {"z_m": -0.25}}"#),
        "missing field `floor_m`"
    );
    let unknown = refusal::<Refusal>(r#"{"Underground": {}}"#);
    assert!(
        unknown.starts_with("unknown variant `Underground`, expected one of `InvalidTarget`"),
        "{unknown}"
    );
    assert_eq!(
        refusal::<Refusal>(r#"{"BelowFloor": {"z_m": 1}, "Slack": {}}"#),
        "invalid value: map, expected map with a single key"
    );
    assert_eq!(
        refusal::<Refusal>(r#""BelowFloor""#),
        "invalid type: unit variant, expected struct variant"
    );
    assert_eq!(
        refusal::<GeometryError>(r#""Refused""#),
        "invalid type: unit variant, expected newtype variant"
    );
    assert_eq!(
        refusal::<RuntimeError>("3"),
        "invalid type: integer `3`, expected enum RuntimeError"
    );
    let unit: RuntimeError = serde_json::from_str(r#""not_constructive""#).expect("read");
    assert_eq!(unit, RuntimeError::NotConstructive);
}
