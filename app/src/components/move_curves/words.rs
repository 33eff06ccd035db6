//! The plots' captions in the page's language: what is plotted, the fastest motor and its limit, which
//! cable carries the most, which cables reverse and when, how far the measured lengths strayed from the plan.

use super::geometry::seconds;
use crate::i18n::*;
use cablebot_shared::coil_name;
use cablebot_shared::motion_curves::{CurveSummary, MoveCurves};

fn at(t: f64) -> String {
    format!("{t:.1}")
}

/// `A 2.062 m, B 2.062 m, …`
fn starts(curves: &MoveCurves) -> String {
    curves
        .samples
        .first()
        .map(|s| {
            s.lengths_m
                .iter()
                .enumerate()
                .map(|(i, l)| format!("{} {l:.3} m", coil_name(i)))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default()
}

/// "Cable B shortens, then lengthens after 1.2 s. Cable D too, after 3.0 s." or that none does.
pub fn reversals(locale: Locale, summary: &CurveSummary) -> String {
    let mut said = summary.reversals.iter().enumerate().map(|(k, r)| {
        let cable = coil_name(r.cable).to_string();
        if k == 0 {
            td_string!(locale, curves.reverses, cable = cable, at = at(r.t_s)).to_string()
        } else {
            td_string!(locale, curves.reverses_too, cable = cable, at = at(r.t_s)).to_string()
        }
    });
    let first = said.next();
    match first {
        None => td_string!(locale, curves.no_reversal).to_string(),
        Some(first) => std::iter::once(first).chain(said).collect::<Vec<_>>().join(" "),
    }
}

/// The lengths plot's caption; `gap_mm` once the drives have reported (`running`: the move is not over).
pub fn lengths(locale: Locale, curves: &MoveCurves, gap_mm: Option<f64>, running: bool) -> String {
    let mut words = vec![
        td_string!(
            locale,
            curves.lengths,
            seconds = at(curves.summary.duration_s),
            starts = starts(curves)
        )
        .to_string(),
        reversals(locale, &curves.summary),
    ];
    if let Some(gap) = gap_mm {
        let gap = format!("{gap:.1}");
        words.push(if running {
            td_string!(locale, curves.measuring, gap = gap).to_string()
        } else {
            td_string!(locale, curves.measured, gap = gap).to_string()
        });
    }
    words.join(" ")
}

/// The speeds plot's caption.
pub fn speeds(locale: Locale, curves: &MoveCurves) -> String {
    let limit = curves
        .speed_limits_counts_s
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let Some(fastest) = curves.summary.fastest else {
        return String::new();
    };
    let mut words = vec![td_string!(
        locale,
        curves.speeds,
        cable = coil_name(fastest.cable).to_string(),
        speed = format!("{:.0}", fastest.value),
        at = at(fastest.t_s),
        limit = format!("{limit:.0}")
    )
    .to_string()];
    if !curves.summary.reversals.is_empty() {
        words.push(reversals(locale, &curves.summary));
    }
    words.join(" ")
}

/// The tensions plot's caption.
pub fn tensions(locale: Locale, curves: &MoveCurves, slack_n: f64, limit_n: f64) -> String {
    let (Some(most), Some(least)) = (curves.summary.most_tension, curves.summary.least_tension) else {
        return String::new();
    };
    td_string!(
        locale,
        curves.tensions,
        cable = coil_name(most.cable).to_string(),
        most = format!("{:.2}", most.value),
        at = at(most.t_s),
        least_cable = coil_name(least.cable).to_string(),
        least = format!("{:.2}", least.value),
        slack = format!("{slack_n:.2}"),
        limit = format!("{limit_n:.0}")
    )
    .to_string()
}

/// The time at the end of the plot, for its axis.
pub fn duration(curves: &MoveCurves) -> String {
    seconds(curves.summary.duration_s)
}
