//! A program's dry run as a plot: each cable's planned length over the dry run's whole timeline, move after
//! move as the dry run timed them with the robot's planner, and the instants where an abort brakes a line or a
//! suspend freezes one marked on it and said under it. Computed in the page; nothing is sent.

use super::geometry::{self, TimelineMark};
use super::{Legend, PlotFigure};
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use cablebot_shared::motion_curves::{plot_times, timeline_lengths, TimelineLine, PLOT_STEP_S};
use cablebot_shared::reactive::{Command, DryRun, MoveOutcome};
use leptos::prelude::*;

/// What the dry run found, as the plot needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct DryRunCurvesInput {
    /// The dry run.
    pub run: DryRun,
    /// Each of its moves' line as the dry run's host carried it out (from where the platform was when it
    /// started, braked and frozen where the program did), in the order of `run.moves`; `None` for a coil's turns.
    pub lines: Vec<Option<TimelineLine>>,
    /// How long it ran (s).
    pub seconds: f64,
}

/// A braked or frozen line: which program line, when, and which.
#[derive(Debug, Clone, PartialEq)]
struct Event {
    line: usize,
    at_s: f64,
    braked: bool,
}

/// The dry run's lines for the timeline, and its brakes and freezes in time order.
fn timeline(input: &DryRunCurvesInput) -> (Vec<TimelineLine>, Vec<Event>) {
    let run = &input.run;
    let mut events = Vec::new();
    let index = |id| run.moves.iter().position(|m| m.id == id);
    for instant in &run.instants {
        for command in &instant.commands {
            if let Command::Pause { id } = command {
                if let Some(k) = index(*id) {
                    events.push(Event {
                        line: run.moves[k].span.start.line as usize,
                        at_s: instant.time_s,
                        braked: false,
                    });
                }
            }
        }
    }
    for m in &run.moves {
        if let (MoveOutcome::Braked, Some(at_s)) = (m.outcome, m.end_s) {
            events.push(Event {
                line: m.span.start.line as usize,
                at_s,
                braked: true,
            });
        }
    }
    events.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
    (input.lines.iter().flatten().cloned().collect(), events)
}

/// The plot under the dry run's list of moves (nothing until a dry run has moves).
#[component]
pub fn DryRunCurves(input: Signal<Option<DryRunCurvesInput>>) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let computed = Memo::new(move |_| {
        let locale = i18n.get_locale();
        let design = live.design()?;
        let limits = live.robot.with(|info| info.motion);
        input.with(|input| {
            let input = input.as_ref()?;
            let (lines, events) = timeline(input);
            if lines.is_empty() {
                return None;
            }
            let times = plot_times(input.seconds, PLOT_STEP_S);
            let lengths = timeline_lengths(&design, &limits, &lines, &times);
            let rows: Vec<_> = times.into_iter().zip(lengths).collect();
            let marks: Vec<TimelineMark> = events
                .iter()
                .map(|e| TimelineMark {
                    t_s: e.at_s,
                    label: if e.braked {
                        td_string!(locale, curves.braked).to_string()
                    } else {
                        td_string!(locale, curves.suspended).to_string()
                    },
                    class: if e.braked { "braked" } else { "suspended" },
                })
                .collect();
            let plot = geometry::timeline(input.seconds, &rows, &marks);
            let mut words =
                vec![td_string!(locale, curves.dry_run, seconds = format!("{:.1}", input.seconds)).to_string()];
            if events.is_empty() {
                words.push(td_string!(locale, curves.dry_run_nothing_braked).to_string());
            }
            for e in &events {
                let (line, at) = (e.line.to_string(), format!("{:.1}", e.at_s));
                words.push(if e.braked {
                    td_string!(locale, curves.dry_run_braked, line = line, at = at).to_string()
                } else {
                    td_string!(locale, curves.dry_run_suspended, line = line, at = at).to_string()
                });
            }
            let cables = rows.iter().find_map(|(_, l)| l.map(|l| l.len())).unwrap_or(0);
            let braked = events.iter().filter(|e| e.braked).count();
            Some((plot, words.join(" "), cables, braked, input.seconds))
        })
    });
    let plot = Memo::new(move |_| computed.with(|c| c.as_ref().map(|c| c.0.clone())));
    let caption = Signal::derive(move || computed.with(|c| c.as_ref().map(|c| c.1.clone()).unwrap_or_default()));
    let cables = Signal::derive(move || computed.with(|c| c.as_ref().map_or(0, |c| c.2)));
    view! {
        <Show when=move || computed.with(Option::is_some)>
            <section
                class="move-curves dry-run-curves"
                id="dry-run-curves"
                data-braked=move || computed.with(|c| c.as_ref().map(|c| c.3.to_string()))
                data-duration=move || computed.with(|c| c.as_ref().map(|c| c.4.to_string()))
            >
                <h4 class="sub">{text(i18n, |l| td_string!(l, curves.heading_dry_run))}</h4>
                <PlotFigure
                    id="dry-run-curves-lengths".to_string()
                    kind="timeline"
                    title=move || text(i18n, |l| td_string!(l, curves.lengths_title))
                    plot
                    caption
                />
                <Legend cables measured=Signal::derive(|| false) />
            </section>
        </Show>
    }
}
