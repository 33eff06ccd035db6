//! What the server says ([`Said`], [`MotionName`], [`DriveFault`]) and a program's steps, in a language: the page
//! calls these with its own language, the server with English for the JSON's `reason`. The words live only in
//! `locales/*.json`; a code without a translation does not compile (every match here is exhaustive).

use crate::components::refusal::refusal_text;
pub use crate::geometry_said::geometry;
use crate::i18n::*;
use crate::wire::{DriveFault, MotionName, Said, Step};

fn f1(v: f64) -> String {
    format!("{v:.1}")
}
fn f2(v: f64) -> String {
    format!("{v:.2}")
}
fn f3(v: f64) -> String {
    format!("{v:.3}")
}
/// A number as short as it is exact (`0.5`, `2`), as the server wrote them before.
fn plain(v: f64) -> String {
    format!("{v}")
}

/// The sentence in `locale`.
pub fn said(locale: Locale, what: &Said) -> String {
    let l = locale;
    let refusal = |r| refusal_text(l, r);
    match what {
        Said::Viewer => td_string!(l, said.viewer).to_string(),
        Said::TeacherOnly { path } => td_string!(l, said.teacher_only, path = path.clone()).to_string(),
        Said::ChallengeCoilsOnly => td_string!(l, said.challenge_coils_only).to_string(),
        Said::ChallengeCartesianOnly => td_string!(l, said.challenge_cartesian_only).to_string(),
        Said::ChallengeOthersOff => td_string!(l, said.challenge_others_off).to_string(),
        Said::WrongPin { left: 1 } => td_string!(l, said.wrong_pin_one).to_string(),
        Said::WrongPin { left } => td_string!(l, said.wrong_pin, left = *left).to_string(),
        Said::RateLimited { wait_s } => td_string!(l, said.rate_limited, wait = *wait_s).to_string(),
        Said::Demo => td_string!(l, said.demo).to_string(),
        Said::NoDevice { client, seen_s } => {
            td_string!(l, said.no_device, client = client.clone(), seen = *seen_s).to_string()
        }
        Said::DeviceName => td_string!(l, said.device_name).to_string(),
        Said::Busy { moving } => td_string!(l, said.busy, moving = motion(l, moving)).to_string(),
        Said::EmergencyStop => td_string!(l, said.emergency_stop).to_string(),
        Said::Unreachable { refusal: r } => refusal(r),
        Said::OutsideWorkspace {
            position: [x, y, z],
            refusal: r,
        } => td_string!(
            l,
            said.outside_workspace,
            x = f3(*x),
            y = f3(*y),
            z = f3(*z),
            refusal = refusal(r)
        )
        .to_string(),
        Said::PositionUnknown => td_string!(l, said.position_unknown).to_string(),
        Said::PositionUnknownBecause { error } => {
            td_string!(l, said.position_unknown_because, detail = geometry(l, error)).to_string()
        }
        Said::HeartbeatLost { silent_s, max_s } => {
            td_string!(l, said.heartbeat_lost, silent = f2(*silent_s), max = f1(*max_s)).to_string()
        }
        Said::Boundary {
            reach_m,
            axis,
            forward,
            refusal: r,
        } => {
            let (reach, axis, refusal) = (f3(*reach_m), axis.clone(), refusal(r));
            if *forward {
                td_string!(l, said.boundary_forward, reach = reach, axis = axis, refusal = refusal).to_string()
            } else {
                td_string!(l, said.boundary_back, reach = reach, axis = axis, refusal = refusal).to_string()
            }
        }
        Said::HoldNotRunning => td_string!(l, said.hold_not_running).to_string(),
        Said::JogDelta => td_string!(l, said.jog_delta).to_string(),
        Said::Turns => td_string!(l, said.turns).to_string(),
        Said::CoilFault { coil, fault: f } => {
            td_string!(l, said.coil_fault, coil = coil.clone(), fault = fault(l, f)).to_string()
        }
        Said::CoilNotReady { coil, fault: f } => {
            td_string!(l, said.coil_not_ready, coil = coil.clone(), fault = fault(l, f)).to_string()
        }
        Said::CoilNotZeroed { coil } => td_string!(l, said.coil_not_zeroed, coil = coil.clone()).to_string(),
        Said::ZeroLost => td_string!(l, said.zero_lost).to_string(),
        Said::CoilTurning { coil } => td_string!(l, said.coil_turning, coil = coil.clone()).to_string(),
        Said::NoCoil { coil, coils } => {
            td_string!(l, said.no_coil, coil = coil.clone(), coils = coils.clone()).to_string()
        }
        Said::LastLengthsUnknown => td_string!(l, said.last_lengths_unknown).to_string(),
        Said::NothingToRestore => td_string!(l, said.nothing_to_restore).to_string(),
        Said::Fault { fault: f } => fault(l, f),
        Said::NoSavedPosition { name } => td_string!(l, said.no_saved_position, name = name.clone()).to_string(),
        Said::SavedPositionGone { name } => td_string!(l, said.saved_position_gone, name = name.clone()).to_string(),
        Said::SavedName => td_string!(l, said.saved_name).to_string(),
        Said::Aborted => td_string!(l, said.aborted).to_string(),
        Said::ProgramInvalid { diagnostics } => {
            let mut errors = diagnostics.iter().filter(|d| d.is_error());
            let first = errors
                .next()
                .or(diagnostics.first())
                .map(|d| crate::program_said::diagnostic(l, d))
                .unwrap_or_default();
            match errors.count() {
                0 => td_string!(l, said.program_invalid, first = first).to_string(),
                more => td_string!(l, said.program_invalid_more, first = first, more = more.to_string()).to_string(),
            }
        }
        Said::ProgramNotRunning => td_string!(l, said.program_not_running).to_string(),
        Said::NoProgram { name } => td_string!(l, said.no_program, name = name.clone()).to_string(),
        Said::ProgramFinished => td_string!(l, said.program_finished).to_string(),
        Said::NoSuchButton { name } => td_string!(l, said.no_such_button, name = name.clone()).to_string(),
        Said::UnknownSignal { name } => td_string!(l, said.unknown_signal, name = name.clone()).to_string(),
        Said::InLine { line, said: inner } => {
            td_string!(l, said.in_line, line = line.to_string(), said = said(l, inner)).to_string()
        }
        Said::ProgramError { error } => {
            td_string!(l, said.program_error, error = crate::program_said::runtime(l, error)).to_string()
        }
        Said::AtColumn {
            line,
            column,
            said: inner,
        } => td_string!(
            l,
            said.at_column,
            line = line.to_string(),
            column = column.to_string(),
            said = said(l, inner)
        )
        .to_string(),
        Said::WorkspaceRefused { refusal: r } => {
            td_string!(l, said.workspace_refused, refusal = refusal(r)).to_string()
        }
        Said::TensionLimit { refusal: r } => td_string!(l, said.tension_limit, refusal = refusal(r)).to_string(),
        Said::ProgramName => td_string!(l, said.program_name).to_string(),
        Said::NoSteps => td_string!(l, said.no_steps).to_string(),
        Said::NamesNoPosition => td_string!(l, said.names_no_position).to_string(),
        Said::UnquotableName { name } => td_string!(l, said.unquotable_name, name = name.clone()).to_string(),
        Said::NotFiniteMetres => td_string!(l, said.not_finite_metres).to_string(),
        Said::WaitSeconds { value, max } => {
            td_string!(l, said.wait_seconds, value = plain(*value), max = plain(*max)).to_string()
        }
        Said::NestedRepeat => td_string!(l, said.nested_repeat).to_string(),
        Said::Times { value, max } => td_string!(l, said.times, value = *value, max = *max).to_string(),
        Said::TooManySteps { count, max } => td_string!(l, said.too_many_steps, count = *count, max = *max).to_string(),
        Said::SequencesGone { programs } => td_string!(l, said.sequences_gone, programs = programs.clone()).to_string(),
        Said::RadiusRange { value, min, max } => td_string!(
            l,
            said.radius_range,
            value = plain(*value),
            min = plain(*min),
            max = plain(*max)
        )
        .to_string(),
        Said::StudentName => td_string!(l, said.student_name).to_string(),
        Said::TargetWithinRadius { distance_m, radius_m } => td_string!(
            l,
            said.target_within_radius,
            distance = f3(*distance_m),
            radius = f3(*radius_m)
        )
        .to_string(),
        Said::ChallengeRunning => td_string!(l, said.challenge_running).to_string(),
        Said::ChallengeNotRunning => td_string!(l, said.challenge_not_running).to_string(),
        Said::NoChallengeRound => td_string!(l, said.no_challenge_round).to_string(),
        Said::CoilsTooClose { coil, other, min_cm } => td_string!(
            l,
            said.coils_too_close,
            coil = coil.clone(),
            other = other.clone(),
            min = format!("{min_cm:.0}")
        )
        .to_string(),
        Said::CoilsOnALine => td_string!(l, said.coils_on_a_line).to_string(),
        Said::CoilBelowFloor { coil, z_m, floor_m } => td_string!(
            l,
            said.coil_below_floor,
            coil = coil.clone(),
            z = f3(*z_m),
            floor = f3(*floor_m)
        )
        .to_string(),
        Said::RecordTurning { coil } => td_string!(l, said.record_turning, coil = coil.clone()).to_string(),
        Said::NoFit => td_string!(l, said.no_fit).to_string(),
        Said::FitOutdated => td_string!(l, said.fit_outdated).to_string(),
        Said::NoCalibrationHistory => td_string!(l, said.no_calibration_history).to_string(),
        Said::NoPoses { min } => td_string!(l, said.no_poses, min = *min).to_string(),
        Said::DrumRadiusRange {
            value_mm,
            min_mm,
            max_mm,
        } => td_string!(
            l,
            said.drum_radius_range,
            value = plain(*value_mm),
            min = plain(*min_mm),
            max = plain(*max_mm)
        )
        .to_string(),
        Said::FewGoodPoses { available, min_sigma } => td_string!(
            l,
            said.few_good_poses,
            available = *available,
            min_sigma = plain(*min_sigma)
        )
        .to_string(),
        Said::ConfigNotSaved { path, detail } => {
            td_string!(l, said.config_not_saved, path = path.clone(), detail = detail.clone()).to_string()
        }
        Said::Geometry { error } => geometry(l, error),
        Said::NoAnswer => td_string!(l, said.no_answer).to_string(),
        Said::AnswerNotUnderstood => td_string!(l, said.answer_not_understood).to_string(),
        Said::HttpStatus { status } => td_string!(l, said.http_status, status = *status).to_string(),
        Said::Detail { text } => text.clone(),
        Said::Bump { magnitude_m_s2 } => td_string!(l, said.bump, magnitude = f1(*magnitude_m_s2)).to_string(),
        Said::PlatformPhoneLost { silent_s, max_s } => {
            td_string!(l, said.platform_phone_lost, silent = f2(*silent_s), max = f1(*max_s)).to_string()
        }
        Said::PlatformTaken { client } => td_string!(l, said.platform_taken, client = client.clone()).to_string(),
        Said::SimulatedPhoneOnPlatform => td_string!(l, said.simulated_phone_on_platform).to_string(),
        Said::PlatformNotDesignated => td_string!(l, said.platform_not_designated).to_string(),
        Said::PlatformReplaced => td_string!(l, said.platform_replaced).to_string(),
        Said::PlatformUndesignated => td_string!(l, said.platform_undesignated).to_string(),
        Said::NoPlatformPhone => td_string!(l, said.no_platform_phone).to_string(),
        Said::AlignRefused { refusal } => align_refusal(l, refusal),
        Said::AlignPhoneChanged => td_string!(l, said.align_phone_changed).to_string(),
    }
}

/// What holds the motion lock, in `locale`.
pub fn motion(locale: Locale, motion: &MotionName) -> String {
    let l = locale;
    match motion {
        MotionName::MoveTo { target: [x, y, z] } => {
            td_string!(l, said.motion.move_to, x = f3(*x), y = f3(*y), z = f3(*z)).to_string()
        }
        MotionName::Jog { axis, delta_m } => td_string!(
            l,
            said.motion.jog,
            axis = axis.clone(),
            delta = format!("{delta_m:+.3}")
        )
        .to_string(),
        MotionName::GoToPosition { name } => td_string!(l, said.motion.go_to, name = name.clone()).to_string(),
        MotionName::StepCoil { coil, turns } if *turns > 0.0 => {
            td_string!(l, said.motion.wind, coil = coil.clone(), turns = plain(*turns)).to_string()
        }
        MotionName::StepCoil { coil, turns } => {
            td_string!(l, said.motion.unwind, coil = coil.clone(), turns = plain(turns.abs())).to_string()
        }
        MotionName::RunCoil { coil, wind: true } => {
            td_string!(l, said.motion.run_wind, coil = coil.clone()).to_string()
        }
        MotionName::RunCoil { coil, wind: false } => {
            td_string!(l, said.motion.run_unwind, coil = coil.clone()).to_string()
        }
        MotionName::ZeroCoil { coil } => td_string!(l, said.motion.zero, coil = coil.clone()).to_string(),
        MotionName::RestoreLengths => td_string!(l, said.motion.restore).to_string(),
        MotionName::HoldJog { axis, forward } => td_string!(
            l,
            said.motion.hold,
            axis = axis.clone(),
            sign = if *forward { "+" } else { "-" }
        )
        .to_string(),
        MotionName::ChangeCoils => td_string!(l, said.motion.change_coils).to_string(),
        MotionName::ChangeDrum => td_string!(l, said.motion.change_drum).to_string(),
        MotionName::RecordPose => td_string!(l, said.motion.record_pose).to_string(),
        MotionName::ApplyCalibration => td_string!(l, said.motion.apply_calibration).to_string(),
        MotionName::UndoCalibration => td_string!(l, said.motion.undo_calibration).to_string(),
        MotionName::ResetSimulator => td_string!(l, said.motion.reset_simulator).to_string(),
        MotionName::TakeUpSlack => td_string!(l, said.motion.take_up_slack).to_string(),
        MotionName::BackToStart => td_string!(l, said.motion.back_to_start).to_string(),
        MotionName::Program { name: None } => td_string!(l, said.motion.program).to_string(),
        MotionName::Program { name: Some(name) } => {
            td_string!(l, said.motion.program_named, name = name.clone()).to_string()
        }
        MotionName::AlignPlatform => td_string!(l, said.motion.align_platform).to_string(),
    }
}

/// Why the alignment was not trusted, in `locale`.
pub fn align_refusal(locale: Locale, refusal: &cablebot_shared::sensors::AlignRefusal) -> String {
    use cablebot_shared::sensors::AlignRefusal as R;
    let l = locale;
    match refusal {
        R::NonFinite { index } => td_string!(l, said.align.non_finite, index = *index).to_string(),
        R::TooSmall { largest_m_s2, min_m_s2 } => td_string!(
            l,
            said.align.too_small,
            largest = f2(*largest_m_s2),
            min = f2(*min_m_s2)
        )
        .to_string(),
        R::TooFewPairs { got, min } => td_string!(l, said.align.too_few_pairs, got = *got, min = *min).to_string(),
        R::BadVertical { magnitude_m_s2 } => {
            td_string!(l, said.align.bad_vertical, magnitude = f2(*magnitude_m_s2)).to_string()
        }
        R::Collinear { spread, min_spread } => {
            td_string!(l, said.align.collinear, spread = f2(*spread), min = f2(*min_spread)).to_string()
        }
        R::NotFollowing { relative_residual, max } => td_string!(
            l,
            said.align.not_following,
            residual = f2(*relative_residual),
            max = f2(*max)
        )
        .to_string(),
    }
}

/// A drive's fault, in `locale`.
pub fn fault(locale: Locale, fault: &DriveFault) -> String {
    let l = locale;
    match fault {
        DriveFault::NotDetected => td_string!(l, said.fault.not_detected).to_string(),
        DriveFault::FailsafeExpired => td_string!(l, said.fault.failsafe).to_string(),
        DriveFault::NoAnswer { ms } => td_string!(l, said.fault.no_answer, ms = *ms).to_string(),
        DriveFault::StopNotTaken { ms } => td_string!(l, said.fault.stop_not_taken, ms = *ms).to_string(),
        DriveFault::Limit { quantity, value, limit } => {
            let quantity = match quantity.as_str() {
                "velocity" => td_string!(l, said.fault.velocity).to_string(),
                "acceleration" => td_string!(l, said.fault.acceleration).to_string(),
                "position" => td_string!(l, said.fault.position).to_string(),
                other => other.to_string(),
            };
            td_string!(
                l,
                said.fault.limit,
                quantity = quantity,
                value = f1(*value),
                limit = f1(*limit)
            )
            .to_string()
        }
        DriveFault::Communication { detail } => {
            td_string!(l, said.fault.communication, detail = detail.clone()).to_string()
        }
    }
}

/// A program's step in words, in `locale` (`move by (+0.300, +0.000, +0.000)`).
pub fn step(locale: Locale, step: &Step) -> String {
    let l = locale;
    match step {
        Step::GoToPosition { name } => td_string!(l, said.step.go_to_position, name = name.clone()).to_string(),
        Step::GoTo { target: [x, y, z] } => {
            td_string!(l, said.step.go_to, x = f3(*x), y = f3(*y), z = f3(*z)).to_string()
        }
        Step::MoveBy { delta: [x, y, z] } => td_string!(
            l,
            said.step.move_by,
            x = format!("{x:+.3}"),
            y = format!("{y:+.3}"),
            z = format!("{z:+.3}")
        )
        .to_string(),
        Step::Wait { seconds } => td_string!(l, said.step.wait, seconds = plain(*seconds)).to_string(),
        Step::Repeat { times, steps } => {
            td_string!(l, said.step.repeat, times = *times, steps = steps.len()).to_string()
        }
    }
}

/// A step of a program by its number in the editor (`3`, `2.1` inside a repeat block) and in words, in
/// `locale`: `step 2.1 (move by (+0.100, +0.000, +0.000))`.
pub fn step_label(locale: Locale, number: &str, doing: &Step) -> String {
    let l = locale;
    td_string!(l, said.step.label, number = number.to_string(), doing = step(l, doing)).to_string()
}
