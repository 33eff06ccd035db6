//! The rounds of this server session: a table, a chart comparing the two modes (how many made it, how long
//! the successful ones took), and the CSV file.

use super::mode_word;
use crate::format::fixed;
use crate::i18n::*;
use crate::text::text;
use crate::wire::{ChallengeMode, ChallengeResult};
use leptos::prelude::*;

/// One mode's figures for the chart.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeSummary {
    pub mode: ChallengeMode,
    pub rounds: usize,
    pub successes: usize,
    /// Median time of the successful rounds, seconds.
    pub median_s: Option<f64>,
}

impl ModeSummary {
    pub fn of(results: &[ChallengeResult], mode: ChallengeMode) -> Self {
        let rounds: Vec<&ChallengeResult> = results.iter().filter(|r| r.mode == mode).collect();
        let mut times: Vec<f64> = rounds.iter().filter(|r| r.success).map(|r| r.time_s).collect();
        times.sort_by(f64::total_cmp);
        let median_s = match times.len() {
            0 => None,
            n if n % 2 == 1 => Some(times[n / 2]),
            n => Some((times[n / 2 - 1] + times[n / 2]) / 2.0),
        };
        Self {
            mode,
            rounds: rounds.len(),
            successes: times.len(),
            median_s,
        }
    }

    /// Share of successful rounds, 0 to 1 (0 when none was played).
    pub fn success_rate(&self) -> f64 {
        if self.rounds == 0 {
            0.0
        } else {
            self.successes as f64 / self.rounds as f64
        }
    }
}

const MODES: [ChallengeMode; 2] = [ChallengeMode::Coils, ChallengeMode::Cartesian];

#[component]
pub fn Results(results: RwSignal<Vec<ChallengeResult>>) -> impl IntoView {
    let i18n = use_i18n();
    let rows = move || {
        results.with(|list| {
            list.iter()
                .enumerate()
                .map(|(i, r)| {
                    let mode = r.mode;
                    let success = r.success;
                    view! {
                        <tr data-mode=mode.as_str() data-success=success.to_string()>
                            <td>{i + 1}</td>
                            <td>{r.student.clone().unwrap_or_else(|| "–".into())}</td>
                            <td class="mode">{move || mode_word(i18n, mode)}</td>
                            <td class="time">{fixed(r.time_s, 1)}</td>
                            <td class="success">
                                {move || {
                                    if success {
                                        t_string!(i18n, challenge.yes)
                                    } else {
                                        t_string!(i18n, challenge.no)
                                    }
                                }}
                            </td>
                            <td class="distance">
                                {r.distance_m.map(|d| fixed(d * 100.0, 1)).unwrap_or_else(|| "–".into())}
                            </td>
                        </tr>
                    }
                })
                .collect_view()
        })
    };
    let summaries = Memo::new(move |_| results.with(|list| MODES.map(|m| ModeSummary::of(list, m))));
    view! {
        <h3 id="challenge-results-title">{text(i18n, |l| td_string!(l, challenge.results))}</h3>
        <Show
            when=move || results.with(|r| !r.is_empty())
            fallback=move || view! { <p class="empty">{text(i18n, |l| td_string!(l, challenge.no_results))}</p> }
        >
            // A table that may scroll sideways: reachable by keyboard, named by its heading.
            <div class="table-scroll" tabindex="0" role="region" aria-labelledby="challenge-results-title">
                <table class="challenge-results" id="challenge-results">
                    <thead>
                        <tr>
                            <th scope="col">"#"</th>
                            <th scope="col">{text(i18n, |l| td_string!(l, challenge.student_col))}</th>
                            <th scope="col">{text(i18n, |l| td_string!(l, challenge.mode))}</th>
                            <th scope="col">{text(i18n, |l| td_string!(l, challenge.time_col))}</th>
                            <th scope="col">{text(i18n, |l| td_string!(l, challenge.success_col))}</th>
                            <th scope="col">{text(i18n, |l| td_string!(l, challenge.distance_col))}</th>
                        </tr>
                    </thead>
                    <tbody>{rows}</tbody>
                </table>
            </div>
            <Chart summaries />
            <a class="button-link" id="challenge-csv" href="/api/challenge/results.csv" download="challenge-results.csv">
                {text(i18n, |l| td_string!(l, challenge.csv))}
            </a>
        </Show>
    }
}

/// Chart geometry, in SVG units.
const WIDTH: f64 = 320.0;
const HEIGHT: f64 = 170.0;
const BAR_TOP: f64 = 28.0;
const BAR_BOTTOM: f64 = 140.0;

/// Two small bar charts side by side: success rate per mode, median time of the successful rounds per mode.
#[component]
fn Chart(summaries: Memo<[ModeSummary; 2]>) -> impl IntoView {
    let i18n = use_i18n();
    let bars = move || {
        let figures = summaries.get();
        let slowest = figures
            .iter()
            .filter_map(|s| s.median_s)
            .fold(0.0_f64, f64::max)
            .max(1.0);
        let panel = |left: f64, title: String, values: Vec<(ChallengeMode, f64, String)>| {
            let bars = values
                .into_iter()
                .enumerate()
                .map(|(i, (mode, fraction, label))| {
                    let height = (BAR_BOTTOM - BAR_TOP) * fraction.clamp(0.0, 1.0);
                    let x = left + 20.0 + i as f64 * 60.0;
                    let y = BAR_BOTTOM - height;
                    let name = mode_word(i18n, mode);
                    view! {
                        <rect
                            class=format!("bar bar-{}", mode.as_str())
                            data-mode=mode.as_str()
                            x=x
                            y=y
                            width="44"
                            height=format!("{height:.1}")
                        >
                            <title>{format!("{name}: {label}")}</title>
                        </rect>
                        <text class="bar-value" x=x + 22.0 y=y - 4.0 text-anchor="middle">
                            {label}
                        </text>
                        <text class="bar-label" x=x + 22.0 y=BAR_BOTTOM + 16.0 text-anchor="middle">
                            {name}
                        </text>
                    }
                })
                .collect_view();
            view! {
                <text class="chart-title" x=left + 80.0 y="14" text-anchor="middle">
                    {title}
                </text>
                <line class="axis" x1=left + 10.0 y1=BAR_BOTTOM x2=left + 150.0 y2=BAR_BOTTOM />
                {bars}
            }
        };
        let rates = figures
            .iter()
            .map(|s| {
                let label = if s.rounds == 0 {
                    "–".to_string()
                } else {
                    format!("{:.0} %", s.success_rate() * 100.0)
                };
                (s.mode, s.success_rate(), label)
            })
            .collect();
        let medians = figures
            .iter()
            .map(|s| {
                let label = s
                    .median_s
                    .map(|t| format!("{} s", fixed(t, 1)))
                    .unwrap_or_else(|| "–".into());
                (s.mode, s.median_s.unwrap_or(0.0) / slowest, label)
            })
            .collect();
        view! {
            {panel(0.0, t_string!(i18n, challenge.chart_success).to_string(), rates)}
            {panel(WIDTH / 2.0, t_string!(i18n, challenge.chart_median).to_string(), medians)}
        }
    };
    view! {
        <figure class="challenge-chart">
            <svg
                id="challenge-chart"
                viewBox=format!("0 0 {WIDTH} {HEIGHT}")
                role="img"
                aria-labelledby="challenge-chart-caption"
            >
                {bars}
            </svg>
            <figcaption id="challenge-chart-caption">{text(i18n, |l| td_string!(l, challenge.chart_caption))}</figcaption>
        </figure>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round(mode: ChallengeMode, time_s: f64, success: bool) -> ChallengeResult {
        ChallengeResult {
            student: None,
            mode,
            time_s,
            success,
            target: [1.0, 1.0, 1.0],
            radius_m: 0.05,
            distance_m: Some(0.01),
        }
    }

    #[test]
    fn each_mode_has_its_success_rate_and_the_median_time_of_its_successes() {
        use ChallengeMode::{Cartesian, Coils};
        let results = [
            round(Coils, 50.0, true),
            round(Coils, 60.0, false),
            round(Cartesian, 12.0, true),
            round(Coils, 30.0, true),
            round(Cartesian, 8.0, true),
            round(Cartesian, 20.0, true),
        ];
        let coils = ModeSummary::of(&results, Coils);
        assert_eq!((coils.rounds, coils.successes), (3, 2));
        assert!((coils.success_rate() - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(coils.median_s, Some(40.0), "even count: the mean of the middle two");
        let cartesian = ModeSummary::of(&results, Cartesian);
        assert_eq!(cartesian.median_s, Some(12.0));
        assert_eq!(cartesian.success_rate(), 1.0);
        let none = ModeSummary::of(&[round(Coils, 5.0, false)], Cartesian);
        assert_eq!((none.rounds, none.median_s, none.success_rate()), (0, None, 0.0));
    }
}
