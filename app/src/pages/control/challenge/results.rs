//! The rounds of this server session: a table, the class summary comparing the two modes as the seed reports
//! them (the share within a minute, the median time), as a table and a chart, and the CSV file.

use super::mode_word;
use crate::format::fixed;
use crate::i18n::*;
use crate::text::text;
use crate::wire::{ChallengeMode, ChallengeResult, ModeSummary};
use leptos::prelude::*;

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
                    let judged = r.judged;
                    view! {
                        <tr data-mode=mode.as_str() data-success=success.to_string()>
                            <td>{i + 1}</td>
                            <td>{r.student.clone().unwrap_or_else(|| "–".into())}</td>
                            <td class="mode">{move || mode_word(i18n, mode)}</td>
                            <td class="time">{fixed(r.time_s, 1)}</td>
                            <td class="success">
                                {move || {
                                    match (success, judged) {
                                        (true, true) => t_string!(i18n, challenge.yes_judged),
                                        (true, false) => t_string!(i18n, challenge.yes),
                                        _ => t_string!(i18n, challenge.no),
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
    let summaries = Memo::new(move |_| results.with(|list| ModeSummary::both(list)));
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
            <SummaryTable summaries />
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
            .map(|s| (s.mode, s.within_minute_rate(), share_text(s)))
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

/// The share of rounds won within a minute, as the table and the chart write it.
fn share_text(summary: &ModeSummary) -> String {
    if summary.rounds == 0 {
        "–".to_string()
    } else {
        format!("{:.0} %", summary.within_minute_rate() * 100.0)
    }
}

/// The class summary in words and numbers: what the chart draws, readable without it.
#[component]
fn SummaryTable(summaries: Memo<[ModeSummary; 2]>) -> impl IntoView {
    let i18n = use_i18n();
    let rows = move || {
        summaries
            .get()
            .into_iter()
            .map(|s| {
                let mode = s.mode;
                view! {
                    <tr data-mode=mode.as_str()>
                        <th scope="row">{move || mode_word(i18n, mode)}</th>
                        <td class="rounds">{s.rounds}</td>
                        <td class="within">{share_text(&s)}</td>
                        <td class="median">
                            {s.median_s.map(|t| format!("{} s", fixed(t, 1))).unwrap_or_else(|| "–".into())}
                        </td>
                    </tr>
                }
            })
            .collect_view()
    };
    view! {
        <h3 id="challenge-summary-title">{text(i18n, |l| td_string!(l, challenge.summary))}</h3>
        <div class="table-scroll" tabindex="0" role="region" aria-labelledby="challenge-summary-title">
            <table class="challenge-summary" id="challenge-summary">
                <thead>
                    <tr>
                        <th scope="col">{text(i18n, |l| td_string!(l, challenge.mode))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, challenge.rounds_col))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, challenge.within_col))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, challenge.median_col))}</th>
                    </tr>
                </thead>
                <tbody>{rows}</tbody>
            </table>
        </div>
    }
}
