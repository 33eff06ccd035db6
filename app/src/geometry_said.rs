//! A refusal of the geometry layer ([`GeometryError`]) in a language. The geometry layer names its quantities,
//! counts and reasons in English words (`height of coil A`, `coils A, B and C lie on one line`); the ones it
//! writes are recognised here and said in the page's language. A configuration key (`max_speed_m_s`,
//! `target.x`) reads the same in both languages and is shown as written.

use crate::components::refusal::refusal_text;
use crate::i18n::*;
use cablebot_shared::GeometryError;

/// A number as short as it is exact (`0.5`, `2`, `inf`), as the geometry layer writes its ranges.
fn plain(v: f64) -> String {
    format!("{v}")
}

/// The sentence in `locale`. The match names every variant: a new one does not compile until it is translated.
pub fn geometry(locale: Locale, error: &GeometryError) -> String {
    let l = locale;
    match error {
        GeometryError::NonFinite { field: f } => {
            td_string!(l, said.geometry.non_finite, field = field(l, f)).to_string()
        }
        GeometryError::NonPositive { field: f, value } => td_string!(
            l,
            said.geometry.non_positive,
            field = field(l, f),
            value = plain(*value)
        )
        .to_string(),
        GeometryError::OutOfRange {
            field: f,
            value,
            min,
            max,
        } => td_string!(
            l,
            said.geometry.out_of_range,
            field = field(l, f),
            value = plain(*value),
            min = plain(*min),
            max = plain(*max)
        )
        .to_string(),
        GeometryError::CoilCount { got, min, max } => {
            td_string!(l, said.geometry.coil_count, got = *got, min = *min, max = *max).to_string()
        }
        GeometryError::WrongCount { what, expected, got } => td_string!(
            l,
            said.geometry.wrong_count,
            what = counted(l, what),
            expected = *expected,
            got = *got
        )
        .to_string(),
        GeometryError::DegenerateLayout { reason } => {
            td_string!(l, said.geometry.degenerate, reason = degenerate(l, reason)).to_string()
        }
        GeometryError::TriangleInequality {
            face,
            longest_m,
            other_sum_m,
        } => td_string!(
            l,
            said.geometry.triangle,
            face = face.to_string(),
            longest = format!("{longest_m:.4}"),
            sum = format!("{other_sum_m:.4}")
        )
        .to_string(),
        GeometryError::CayleyMenger {
            z_d_squared_m2,
            tolerance_m2,
        } => td_string!(
            l,
            said.geometry.cayley_menger,
            z = format!("{z_d_squared_m2:.4}"),
            tolerance = format!("{tolerance_m2:.4}")
        )
        .to_string(),
        GeometryError::DistanceBelowHeightDifference {
            pair,
            distance_m,
            height_difference_m,
        } => td_string!(
            l,
            said.geometry.below_height_difference,
            pair = pair.to_string(),
            distance = format!("{distance_m:.4}"),
            difference = format!("{height_difference_m:.4}")
        )
        .to_string(),
        GeometryError::NoCommonPoint { detail } => {
            let detail = match detail.as_ref() {
                "no point lies within reach of every cable; check the lengths" => {
                    td_string!(l, said.geometry.detail.out_of_reach).to_string()
                }
                other => other.to_string(),
            };
            td_string!(l, said.geometry.no_common_point, detail = detail).to_string()
        }
        GeometryError::NotConverged { what, iterations } => td_string!(
            l,
            said.geometry.not_converged,
            what = method(l, what),
            iterations = *iterations
        )
        .to_string(),
        GeometryError::TooFewPoses { needed, given } => td_string!(
            l,
            said.geometry.too_few_poses,
            needed = *needed,
            given = *given,
            missing = needed.saturating_sub(*given)
        )
        .to_string(),
        GeometryError::PosesBunched { spread_m, needed_m } => td_string!(
            l,
            said.geometry.poses_bunched,
            spread = format!("{spread_m:.3}"),
            needed = format!("{needed_m:.3}")
        )
        .to_string(),
        GeometryError::PoorlyDetermined {
            mode,
            uncertainty_m,
            advice,
        } => td_string!(
            l,
            said.geometry.poorly_determined,
            mode = weak_mode(l, mode),
            uncertainty = format!("{uncertainty_m:.3}"),
            advice = advice_list(l, advice)
        )
        .to_string(),
        GeometryError::Refused(refusal) => refusal_text(l, refusal),
    }
}

/// `A` from `A`: one coil's letter, the way the geometry layer names a coil.
fn letter(text: &str) -> Option<String> {
    let mut chars = text.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) if c.is_ascii_uppercase() => Some(c.to_string()),
        _ => None,
    }
}

/// `AB` from `AB`: a pair of coils.
fn pair(text: &str) -> Option<String> {
    (text.len() == 2 && text.chars().all(|c| c.is_ascii_uppercase())).then(|| text.to_string())
}

/// A quantity the geometry layer names (`height of coil A`, `length C`, `coil B.z`), in `locale`.
pub fn field(locale: Locale, field: &str) -> String {
    let l = locale;
    if let Some(coil) = field.strip_prefix("height of coil ").and_then(letter) {
        return td_string!(l, said.geometry.field.coil_height, coil = coil).to_string();
    }
    if let Some(coil) = field
        .strip_prefix("distance from the platform to coil ")
        .and_then(letter)
    {
        return td_string!(l, said.geometry.field.platform_distance, coil = coil).to_string();
    }
    if let Some(pair) = field.strip_prefix("distance ").and_then(pair) {
        return td_string!(l, said.geometry.field.distance, pair = pair).to_string();
    }
    if let Some(cable) = field.strip_prefix("target length ").and_then(letter) {
        return td_string!(l, said.geometry.field.target_length, cable = cable).to_string();
    }
    if let Some(cable) = field.strip_prefix("length ").and_then(letter) {
        return td_string!(l, said.geometry.field.length, cable = cable).to_string();
    }
    if let Some((coil, axis)) = field.strip_prefix("coil ").and_then(|rest| rest.split_once('.')) {
        if let (Some(coil), true) = (letter(coil), matches!(axis, "x" | "y" | "z")) {
            return td_string!(l, said.geometry.field.coil_axis, coil = coil, axis = axis.to_string()).to_string();
        }
    }
    if let Some((pose, rest)) = field.strip_prefix("pose ").and_then(|rest| rest.split_once(' ')) {
        if let Some(said) = pose_field(l, pose, rest) {
            return said;
        }
    }
    if let Some((coil, quantity)) = field.strip_prefix("winch ").and_then(|rest| rest.split_once(' ')) {
        if let (Some(coil), Some(quantity)) = (letter(coil), winch_quantity(l, quantity)) {
            return td_string!(l, said.geometry.field.winch, coil = coil, quantity = quantity).to_string();
        }
    }
    let named = match field {
        "platform mass" => td_string!(l, said.geometry.field.platform_mass),
        "gravity" => td_string!(l, said.geometry.field.gravity),
        "maximum tension" => td_string!(l, said.geometry.field.max_tension),
        "minimum tension" => td_string!(l, said.geometry.field.min_tension),
        "coplanar tolerance" => td_string!(l, said.geometry.field.coplanar_tolerance),
        "tape error" => td_string!(l, said.geometry.field.tape_error),
        "align distance" => td_string!(l, said.geometry.field.align_distance),
        "minimum distance below the coils" => td_string!(l, said.geometry.field.min_below_coils),
        "limits.floor_z_m (the floor height)" => td_string!(l, said.geometry.field.floor),
        "Cayley-Menger determinant" => td_string!(l, said.geometry.field.cayley_menger),
        "cable length" => td_string!(l, said.geometry.field.cable_length),
        "motor position" => td_string!(l, said.geometry.field.motor_position),
        "run distance" => td_string!(l, said.geometry.field.run_distance),
        "direction length" => td_string!(l, said.geometry.field.direction_length),
        "cable number" => td_string!(l, said.geometry.field.cable_number),
        "cable length (more than the drum holds)" => td_string!(l, said.geometry.field.more_than_the_drum),
        "motor position (drum would be empty)" => td_string!(l, said.geometry.field.drum_empty),
        "tape distance coil" => td_string!(l, said.geometry.field.tape_coil),
        other => return other.to_string(),
    };
    named.to_string()
}

/// A number of calibration pose `pose` (`counts B`, `known position.z`, `known position σ`), in `locale`.
fn pose_field(l: Locale, pose: &str, what: &str) -> Option<String> {
    let pose = pose.parse::<u32>().ok()?;
    if let Some(coil) = what.strip_prefix("counts ").and_then(letter) {
        return Some(td_string!(l, said.geometry.field.pose_counts, pose = pose, coil = coil).to_string());
    }
    if what == "known position σ" {
        return Some(td_string!(l, said.geometry.field.pose_known_sigma, pose = pose).to_string());
    }
    let axis = what
        .strip_prefix("known position.")
        .filter(|a| matches!(*a, "x" | "y" | "z"))?;
    Some(td_string!(l, said.geometry.field.pose_known, pose = pose, axis = axis.to_string()).to_string())
}

/// One of a winch's numbers (`drum radius`), in `locale`.
fn winch_quantity(l: Locale, quantity: &str) -> Option<String> {
    let text = match quantity {
        "drum radius" => td_string!(l, said.geometry.winch.drum_radius),
        "steps per turn" => td_string!(l, said.geometry.winch.steps_per_turn),
        "home length" => td_string!(l, said.geometry.winch.home_length),
        "build-up" => td_string!(l, said.geometry.winch.build_up),
        "wound length at home" => td_string!(l, said.geometry.winch.wound_at_home),
        "minimum length" => td_string!(l, said.geometry.winch.min_length),
        "maximum length" => td_string!(l, said.geometry.winch.max_length),
        _ => return None,
    };
    Some(text.to_string())
}

/// What a list holds (`cable lengths`), in `locale`.
fn counted(l: Locale, what: &str) -> String {
    let text = match what {
        "cable lengths" => td_string!(l, said.geometry.counted.cable_lengths),
        "coil heights" => td_string!(l, said.geometry.counted.coil_heights),
        "motor positions" => td_string!(l, said.geometry.counted.motor_positions),
        "winches (one per coil)" => td_string!(l, said.geometry.counted.winches),
        "values (at most one per cable)" => td_string!(l, said.geometry.counted.values),
        "distances (N(N-1)/2 for N coils, 3 <= N <= 8)" => td_string!(l, said.geometry.counted.distances),
        "coils for 3-D trilateration without heights (at least 4)" => {
            td_string!(l, said.geometry.counted.coils_without_heights)
        }
        "well-conditioned reachable poses (grid candidates that pass)" => {
            td_string!(l, said.geometry.counted.good_poses)
        }
        other => {
            if let Some(pose) = other
                .strip_prefix("motor counts in pose ")
                .and_then(|p| p.parse::<u32>().ok())
            {
                return td_string!(l, said.geometry.counted.pose_counts, pose = pose).to_string();
            }
            return other.to_string();
        }
    };
    text.to_string()
}

/// Why the coils do not span the space (`coils A, B and C lie on one line`), in `locale`.
fn degenerate(l: Locale, reason: &str) -> String {
    let text = match reason {
        "coils A, B and C lie on one line" => td_string!(l, said.geometry.degenerate_because.abc_on_a_line),
        "all coils lie on one line" => td_string!(l, said.geometry.degenerate_because.all_on_a_line),
        "no four coils to test" => td_string!(l, said.geometry.degenerate_because.no_four_coils),
        "the distances do not fix the horizontal layout (coils on one line?)" => {
            td_string!(l, said.geometry.degenerate_because.horizontal_layout_free)
        }
        "no unknowns" => td_string!(l, said.geometry.degenerate_because.no_unknowns),
        other => {
            let coil = other
                .strip_prefix("tape distance from coil ")
                .and_then(|rest| rest.strip_suffix(" to itself"))
                .and_then(letter);
            return match coil {
                Some(coil) => td_string!(l, said.geometry.degenerate_because.tape_to_itself, coil = coil).to_string(),
                None => other.to_string(),
            };
        }
    };
    text.to_string()
}

/// An iterative method (`forward kinematics`), in `locale`.
fn method(l: Locale, what: &str) -> String {
    let text = match what {
        "forward kinematics" => td_string!(l, said.geometry.method.forward_kinematics),
        "calibration fit" => td_string!(l, said.geometry.method.calibration_fit),
        "multidimensional scaling" => td_string!(l, said.geometry.method.mds),
        "layout fit" => td_string!(l, said.geometry.method.layout_fit),
        other => return other.to_string(),
    };
    text.to_string()
}

/// The combination of unknowns calibration cannot fix (`a shift of the whole robot along x`, `a weak shape mode
/// moving coil C.z, offset C together`), in `locale`.
fn weak_mode(l: Locale, mode: &str) -> String {
    if let Some(names) = mode
        .strip_prefix("a weak shape mode moving ")
        .and_then(|rest| rest.strip_suffix(" together"))
    {
        let names: Vec<String> = names.split(", ").map(|name| unknown(l, name)).collect();
        return td_string!(l, said.geometry.mode.weak_shape, unknowns = names.join(", ")).to_string();
    }
    let text = match mode {
        "a shift of the whole robot along x" => td_string!(l, said.geometry.mode.shift_x),
        "a shift of the whole robot along y" => td_string!(l, said.geometry.mode.shift_y),
        "a shift of the whole robot up or down" => td_string!(l, said.geometry.mode.shift_z),
        "a tilt of the whole robot about the x axis" => td_string!(l, said.geometry.mode.tilt_x),
        "a tilt of the whole robot about the y axis" => td_string!(l, said.geometry.mode.tilt_y),
        "a rotation of the whole robot about the vertical" => td_string!(l, said.geometry.mode.rotation),
        "the height of the whole robot (every coil and pose moved up or down together)" => {
            td_string!(l, said.geometry.mode.height)
        }
        "the coils (poses of a 3-cable robot add as many unknowns as equations)" => {
            td_string!(l, said.geometry.mode.three_cables)
        }
        other => return other.to_string(),
    };
    text.to_string()
}

/// One unknown of the calibration (`coil C.z`, `offset B`, `drum radius A`, `pose 3.x`), in `locale`.
fn unknown(l: Locale, name: &str) -> String {
    if let Some(coil) = name.strip_prefix("offset ").and_then(letter) {
        return td_string!(l, said.geometry.unknown.offset, coil = coil).to_string();
    }
    if name == "drum radius" {
        return td_string!(l, said.geometry.unknown.drum_radius_shared).to_string();
    }
    if let Some(coil) = name.strip_prefix("drum radius ").and_then(letter) {
        return td_string!(l, said.geometry.unknown.drum_radius, coil = coil).to_string();
    }
    field(l, name)
}

/// What to add to the calibration data: the geometry layer's phrases joined by `, or `, in `locale`.
fn advice_list(l: Locale, advice: &str) -> String {
    let phrases: Vec<String> = advice
        .split(", or ")
        .map(|phrase| {
            let text = match phrase {
                "the coil heights measured from the floor" => td_string!(l, said.geometry.advice.heights),
                "tape distances between the coils" => td_string!(l, said.geometry.advice.tape),
                "a known platform position (the home mark)" => td_string!(l, said.geometry.advice.known_position),
                "more poses spread over the workspace (near its edges and at different heights)" => {
                    td_string!(l, said.geometry.advice.more_poses)
                }
                "tape distances, heights and known positions of the poses" => {
                    td_string!(l, said.geometry.advice.all_data)
                }
                other => return other.to_string(),
            };
            text.to_string()
        })
        .collect();
    phrases.join(td_string!(l, said.geometry.advice.or))
}
