//! The chronogram of a program: one row per signal the program can see, a mark in each instant it was present
//! (with the number it carried, for a valued signal), and one row per variable with its value at each change.
//! The robot's live run and the dry run draw the same picture from the same instants.

use crate::i18n::*;
use crate::program_said::lang;
use crate::wire::ProgramInstant;
use cablebot_shared::reactive::Signal as ProgramSignal;
use leptos::prelude::*;

/// Chronogram geometry, SVG units.
const LABEL_W: f64 = 90.0;
const ROW_H: f64 = 18.0;
const PLOT_W: f64 = 250.0;

/// The rows: the signals (inputs, buttons, the program's names), then the variables.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rows {
    pub signals: Vec<ProgramSignal>,
    pub variables: Vec<String>,
}

/// A number as the chronogram writes it: at most three decimals, no trailing zeros (`0.30000000000000004` → `0.3`).
pub fn short_number(value: f64) -> String {
    let text = format!("{value:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".into()
    } else {
        text.to_string()
    }
}

/// Which numbers each row has room for. A number that would overlap the row's last one is left out (its mark or
/// tick stays), so a value that changes every few instants stays readable instead of a smear of digits.
struct Room(Vec<f64>);

impl Room {
    fn new(rows: usize) -> Self {
        Room(vec![f64::NEG_INFINITY; rows])
    }

    /// Whether `value`, written from `x`, fits after the row's last number; if it does, the room is taken.
    fn take(&mut self, row: usize, x: f64, value: f64) -> bool {
        if x < self.0[row] {
            return false;
        }
        // The values' 8 px font is about 5 units a character; a small gap after.
        self.0[row] = x + short_number(value).chars().count() as f64 * 5.0 + 3.0;
        true
    }
}

#[component]
pub fn Chronogram(
    rows: Signal<Rows>,
    trace: Signal<Vec<ProgramInstant>>,
    /// The first instant shown, and how many are shown across the plot.
    first: Signal<u64>,
    window: Signal<u64>,
    id: &'static str,
) -> impl IntoView {
    let i18n = use_i18n();
    let caption = format!("{id}-caption");
    let labelled = caption.clone();
    let marks = move || {
        let language = lang(i18n.get_locale());
        let rows = rows.get();
        let (first, window) = (first.get(), window.get().max(1));
        let signal_rows = rows.signals.len();
        let labels = rows
            .signals
            .iter()
            .map(|signal| signal.written(language))
            .chain(rows.variables.iter().cloned())
            .enumerate()
            .map(|(i, label)| {
                view! {
                    <text class="row-label" x="4" y=(i as f64 + 0.75) * ROW_H>
                        {label}
                    </text>
                }
            })
            .collect_view();
        let x_of = move |instant: u64| LABEL_W + (instant - first) as f64 * PLOT_W / window as f64;
        let dots = trace.with(|trace| {
            let mut shown_values: Vec<Option<f64>> = vec![None; signal_rows];
            let mut shown_vars: Vec<Option<f64>> = vec![None; rows.variables.len()];
            let mut room = Room::new(signal_rows + rows.variables.len());
            let mut out = Vec::new();
            for instant in trace.iter().filter(|i| i.instant >= first && i.instant < first + window) {
                let x = x_of(instant.instant);
                for (row, signal) in rows.signals.iter().enumerate() {
                    if !instant.present.contains(signal) {
                        continue;
                    }
                    out.push(
                        view! {
                            <rect class="mark" x=format!("{x:.1}") y=row as f64 * ROW_H + 3.0 width="3" height=ROW_H - 6.0 />
                        }
                        .into_any(),
                    );
                    let ProgramSignal::Emitted(name) = signal else { continue };
                    // A valued signal: its number beside the mark, when it changes.
                    if let Some(v) = instant.values.iter().find(|v| &v.name == name) {
                        if shown_values[row] != Some(v.value) && room.take(row, x + 4.0, v.value) {
                            shown_values[row] = Some(v.value);
                            out.push(
                                view! {
                                    <text class="value" x=format!("{:.1}", x + 4.0) y=(row as f64 + 0.75) * ROW_H>
                                        {short_number(v.value)}
                                    </text>
                                }
                                .into_any(),
                            );
                        }
                    }
                }
                for (k, name) in rows.variables.iter().enumerate() {
                    let Some(v) = instant.variables.iter().find(|v| &v.name == name) else { continue };
                    if shown_vars[k] != Some(v.value) {
                        shown_vars[k] = Some(v.value);
                        let y = (signal_rows + k) as f64 * ROW_H;
                        let row = signal_rows + k;
                        let number = room.take(row, x + 2.0, v.value).then(|| {
                            view! {
                                <text class="value" x=format!("{:.1}", x + 2.0) y=y + 0.75 * ROW_H>
                                    {short_number(v.value)}
                                </text>
                            }
                        });
                        out.push(
                            view! {
                                <g class="variable">
                                    <line class="tick" x1=format!("{x:.1}") y1=y + 3.0 x2=format!("{x:.1}") y2=y + ROW_H - 3.0 />
                                    {number}
                                </g>
                            }
                            .into_any(),
                        );
                    }
                }
            }
            out.collect_view()
        });
        let height = (signal_rows + rows.variables.len()).max(1) as f64 * ROW_H;
        view! {
            <svg
                class="chronogram"
                id=id
                viewBox=format!("0 0 {} {height}", LABEL_W + PLOT_W + 24.0)
                role="img"
                aria-labelledby=labelled.clone()
            >
                {labels}
                <line class="axis" x1=LABEL_W y1="0" x2=LABEL_W y2=height />
                {dots}
            </svg>
        }
    };
    view! {
        <figure class="program-chronogram">
            {marks}
            <figcaption id=caption>{move || t_string!(i18n, program.chronogram).to_string()}</figcaption>
        </figure>
    }
}

#[cfg(test)]
mod tests {
    use super::{short_number, Room};

    #[test]
    fn numbers_are_short() {
        assert_eq!(short_number(0.30000000000000004), "0.3");
        assert_eq!(short_number(2.0), "2");
        assert_eq!(short_number(-0.0001), "0");
        assert_eq!(short_number(-1.25), "-1.25");
        assert_eq!(short_number(1.23456), "1.235");
    }

    #[test]
    fn a_number_that_would_overlap_the_last_one_is_left_out() {
        // A stopwatch's tenths, one every 5 instants (2 units apart on a 5 s plot): "0.1" takes 18 units.
        let mut room = Room::new(2);
        let written: Vec<(f64, f64)> = (1..=20)
            .map(|n| (n as f64 * 2.0, n as f64 / 10.0))
            .filter(|&(x, value)| room.take(0, x, value))
            .collect();
        assert_eq!(written.first(), Some(&(2.0, 0.1)));
        assert!(written.len() >= 2 && written.len() < 20, "{written:?}");
        // Each written number ends (5 units a character) before the next begins.
        let ends = |(x, value): (f64, f64)| x + short_number(value).len() as f64 * 5.0;
        assert!(written.windows(2).all(|w| ends(w[0]) < w[1].0), "{written:?}");
        // Another row keeps its own room; numbers far apart are all written.
        assert!(room.take(1, 2.0, 7.0) && room.take(1, 40.0, 8.0) && room.take(1, 80.0, 9.0));
    }
}
