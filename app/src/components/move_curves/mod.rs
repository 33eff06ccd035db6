//! See the motion: each cable's length, each motor's speed and each cable's tension over a straight move, as
//! three small plots. Before Go they show the plan the browser computes with the robot's own planner
//! (`cablebot_shared::motion_curves`, nothing sent); while the move runs the lengths the drives report fill in
//! over the plan, drawn as often as the page draws the state (at most ten times a second); the last move's
//! plots stay until the next one. A program's dry run draws its planned lengths over its whole timeline
//! ([`dry_run`]).
//!
//! This code is a WASM chunk of its own, fetched when a preview first needs it
//! (`components/move_curves_slot.rs`); the geometry of the plots is in [`geometry`], their words in [`words`].

pub mod dry_run;
pub mod geometry;
pub mod words;

use crate::components::move_curves_owner::CurvesOwner;
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use crate::wire::RobotState;
use cablebot_shared::motion_curves::{largest_gap, move_curves, MoveCurves};
use cablebot_shared::{coil_name, LinePlan, RobotDesign, SuspendedDesign, Vec3};
use geometry::{Measured, Plot, AREA, HEIGHT, WIDTH};
use leptos::prelude::*;

/// What the plots show and how they are headed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// What Go (or a jog button) would do.
    Preview,
    /// The move runs: the plan, and what the drives report so far.
    Running,
    /// The last move, planned and measured.
    Done,
}

impl Phase {
    fn word(self) -> &'static str {
        match self {
            Phase::Preview => "preview",
            Phase::Running => "running",
            Phase::Done => "done",
        }
    }
}

/// What the block shows now.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shown {
    Nothing,
    Preview(Vec3, Vec3),
    Track(Phase),
}

/// The running straight line, if a motion this block owns streams one.
fn owned_line(owner: CurvesOwner, state: &RobotState) -> Option<(Vec3, Vec3)> {
    let name = state.motion_name.as_ref()?;
    if !owner.owns(name) {
        return None;
    }
    let (Some([a, b, c]), Some([x, y, z])) = (state.start, state.target) else {
        return None;
    };
    Some((Vec3::new(a, b, c), Vec3::new(x, y, z)))
}

/// One report of the drives at `t_s` on the move's own clock (the server's `progress.plan_s`: how far along
/// the plan its setpoints are), so the measured curve lies where the drives were in the plan.
fn measure(
    design: &SuspendedDesign,
    state: &RobotState,
    t_s: f64,
    previous: Option<&(Measured, Vec<f64>)>,
) -> (Measured, Vec<f64>) {
    let steps: Vec<f64> = state.coils.iter().map(|c| c.steps).collect();
    let (speeds, speeds_t_s) = match previous {
        Some((last, last_steps)) if t_s > last.t_s + 1e-6 => (
            steps
                .iter()
                .zip(last_steps)
                .map(|(now, before)| Some((now - before) / (t_s - last.t_s)))
                .collect(),
            (t_s + last.t_s) / 2.0,
        ),
        _ => (vec![None; steps.len()], t_s),
    };
    let tensions = state
        .position
        .and_then(|[x, y, z]| design.statics(&Vec3::new(x, y, z)).ok())
        .map(|report| report.tensions_n.iter().map(|t| Some(*t)).collect())
        .unwrap_or_else(|| vec![None; steps.len()]);
    (
        Measured {
            t_s,
            lengths_m: state.lengths.clone(),
            speeds_counts_s: speeds,
            speeds_t_s,
            tensions_n: tensions,
        },
        steps,
    )
}

/// The chunk's body under "Go to" or "Jog": the preview's plots, then the running move's, then the last one's.
#[component]
pub fn MoveCurvesBody(
    owner: CurvesOwner,
    /// The move the block would make (start, target), or `None`.
    preview: Signal<Option<(Vec3, Vec3)>>,
) -> impl IntoView {
    let live = use_live();
    let design = Memo::new(move |_| live.design());
    let limits = move || live.robot.with(|info| info.motion);
    let running = Memo::new(move |_| live.state.with(|state| owned_line(owner, state)));
    // The move being measured (or the last one): its line, its plan, what the drives reported.
    let line = RwSignal::new(None::<(Vec3, Vec3)>);
    let ended = RwSignal::new(true);
    let planned = RwSignal::new(None::<MoveCurves>);
    let measured = RwSignal::new(Vec::<(Measured, Vec<f64>)>::new());
    Effect::new(move |_| {
        let now = running.get();
        live.state.with(|state| {
            let Some(d) = design.get_untracked() else { return };
            match now {
                Some((from, to)) => {
                    if ended.get_untracked() || line.get_untracked() != Some((from, to)) {
                        planned.set(move_curves(&d, &from, &to, &limits()).ok());
                        measured.set(Vec::new());
                        line.set(Some((from, to)));
                        ended.set(false);
                    }
                    let duration = planned.with_untracked(|c| c.as_ref().map(|c| c.summary.duration_s));
                    if let (Some(duration), Some(progress)) = (duration, state.progress.as_ref()) {
                        // The line's own time, as the server counts its setpoints out: the wall clock since the
                        // move was announced (`fraction`) runs ahead of the drives by the time they took to be
                        // engaged and by every setpoint a loaded server sent late.
                        let t = progress
                            .plan_s
                            .unwrap_or(progress.fraction * duration)
                            .clamp(0.0, duration);
                        measured.update(|m| {
                            let next = measure(&d, state, t, m.last());
                            m.push(next);
                        });
                    }
                }
                None if !ended.get_untracked() => {
                    // At rest: the drives' last word, at the end of the plan, every motor still.
                    let duration = planned.with_untracked(|c| c.as_ref().map_or(0.0, |c| c.summary.duration_s));
                    measured.update(|m| {
                        let t = m.last().map_or(duration, |(last, _)| last.t_s.max(duration));
                        let (mut last, steps) = measure(&d, state, t, None);
                        last.speeds_counts_s = vec![Some(0.0); steps.len()];
                        m.push((last, steps));
                    });
                    ended.set(true);
                }
                None => {}
            }
        });
    });
    let shown = Memo::new(move |_| {
        if running.get().is_some() {
            Shown::Track(Phase::Running)
        } else if let Some((from, to)) = preview.get() {
            Shown::Preview(from, to)
        } else if planned.with(Option::is_some) {
            Shown::Track(Phase::Done)
        } else {
            Shown::Nothing
        }
    });
    let curves = Memo::new(move |_| match shown.get() {
        Shown::Nothing => None,
        Shown::Preview(from, to) => {
            design.with(|d| d.as_ref().and_then(|d| move_curves(d, &from, &to, &limits()).ok()))
        }
        Shown::Track(_) => planned.get(),
    });
    let reports = Memo::new(move |_| match shown.get() {
        Shown::Track(_) => measured.with(|m| m.iter().map(|(m, _)| m.clone()).collect()),
        _ => Vec::new(),
    });
    // The largest gap between measured and planned length, from the plan itself at each report's time.
    let gap_mm = Memo::new(move |_| {
        if !matches!(shown.get(), Shown::Track(_)) {
            return None;
        }
        let (from, to) = line.get()?;
        design.with(|d| {
            let d = d.as_ref()?;
            let plan = LinePlan::new(d, &from, &to, &limits()).ok()?;
            let lengths: Vec<(f64, Vec<Option<f64>>)> =
                reports.with(|r| r.iter().map(|m| (m.t_s, m.lengths_m.clone())).collect());
            largest_gap(d, &plan, &lengths).ok().flatten().map(|g| g * 1000.0)
        })
    });
    let phase = Signal::derive(move || match shown.get() {
        Shown::Track(phase) => phase,
        _ => Phase::Preview,
    });
    view! {
        <MovePlots
            id=owner.id()
            owner
            curves=Signal::from(curves)
            measured=Signal::from(reports)
            gap_mm=Signal::from(gap_mm)
            phase
        />
    }
}

/// The three plots of one move.
#[component]
pub fn MovePlots(
    /// The section's id (`goto-curves`, `jog-curves`); its plots' ids start with it.
    id: &'static str,
    owner: CurvesOwner,
    curves: Signal<Option<MoveCurves>>,
    measured: Signal<Vec<Measured>>,
    gap_mm: Signal<Option<f64>>,
    phase: Signal<Phase>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let bounds = move || {
        live.robot
            .with(|info| (info.robot.statics.min_tension_n, info.robot.statics.max_tension_n))
    };
    let lengths_plot =
        Memo::new(move |_| curves.with(|c| c.as_ref().map(|c| measured.with(|m| geometry::lengths(c, m)))));
    let speeds_plot = Memo::new(move |_| {
        let limit = td_string!(i18n.get_locale(), curves.limit);
        curves.with(|c| c.as_ref().map(|c| measured.with(|m| geometry::speeds(c, m, limit))))
    });
    let tensions_plot = Memo::new(move |_| {
        let locale = i18n.get_locale();
        let (slack, limit) = bounds();
        curves.with(|c| {
            c.as_ref().map(|c| {
                measured.with(|m| {
                    geometry::tensions(
                        c,
                        m,
                        (slack, td_string!(locale, curves.slack)),
                        (limit, td_string!(locale, curves.limit)),
                    )
                })
            })
        })
    });
    let running = move || phase.get() == Phase::Running;
    let lengths_words = Signal::derive(move || {
        curves.with(|c| {
            c.as_ref()
                .map(|c| words::lengths(i18n.get_locale(), c, gap_mm.get(), running()))
                .unwrap_or_default()
        })
    });
    let speeds_words = Signal::derive(move || {
        curves.with(|c| {
            c.as_ref()
                .map(|c| words::speeds(i18n.get_locale(), c))
                .unwrap_or_default()
        })
    });
    let tensions_words = Signal::derive(move || {
        let (slack, limit) = bounds();
        curves.with(|c| {
            c.as_ref()
                .map(|c| words::tensions(i18n.get_locale(), c, slack, limit))
                .unwrap_or_default()
        })
    });
    let heading = move || {
        let locale = i18n.get_locale();
        match (phase.get(), owner) {
            (Phase::Preview, CurvesOwner::GoTo) => td_string!(locale, curves.heading_preview),
            (Phase::Preview, CurvesOwner::Jog) => td_string!(locale, curves.heading_jog_preview),
            (Phase::Running, _) => td_string!(locale, curves.heading_running),
            (Phase::Done, _) => td_string!(locale, curves.heading_done),
        }
    };
    let cables = move || curves.with(|c| c.as_ref().map_or(0, cable_count));
    view! {
        <Show when=move || curves.with(Option::is_some)>
            <section
                class="move-curves"
                id=id
                data-phase=move || phase.get().word()
                // Full precision: a test derives the plot's point count from it as the code does (plot_times).
                data-duration=move || curves.with(|c| c.as_ref().map(|c| c.summary.duration_s.to_string()))
                data-points=move || curves.with(|c| c.as_ref().map(|c| c.samples.len().to_string()))
                data-reversing=move || {
                    curves.with(|c| {
                        c.as_ref()
                            .map(|c| {
                                c.summary
                                    .reversals
                                    .iter()
                                    .map(|r| coil_name(r.cable).to_string())
                                    .collect::<Vec<_>>()
                                    .join(" ")
                            })
                    })
                }
                data-gap-mm=move || gap_mm.get().map(|g| format!("{g:.3}"))
            >
                <h3 class="sub">{heading}</h3>
                <div class="move-plots">
                    <PlotFigure
                        id=format!("{id}-lengths")
                        kind="lengths"
                        title=move || text(i18n, |l| td_string!(l, curves.lengths_title))
                        plot=lengths_plot
                        caption=lengths_words
                    />
                    <PlotFigure
                        id=format!("{id}-speeds")
                        kind="speeds"
                        title=move || text(i18n, |l| td_string!(l, curves.speeds_title))
                        plot=speeds_plot
                        caption=speeds_words
                    />
                    <PlotFigure
                        id=format!("{id}-tensions")
                        kind="tensions"
                        title=move || text(i18n, |l| td_string!(l, curves.tensions_title))
                        plot=tensions_plot
                        caption=tensions_words
                    />
                </div>
                <Legend cables=Signal::derive(cables) measured=Signal::derive(move || phase.get() != Phase::Preview) />
            </section>
        </Show>
    }
}

/// How many cables the curves have.
fn cable_count(curves: &MoveCurves) -> usize {
    curves.samples.first().map_or(0, |s| s.lengths_m.len())
}

/// The cables' colours and names, and which lines are planned and which measured.
#[component]
pub fn Legend(cables: Signal<usize>, measured: Signal<bool>) -> impl IntoView {
    let i18n = use_i18n();
    view! {
        <p class="curves-legend">
            {move || {
                (0..cables.get())
                    .map(|i| {
                        view! {
                            <span class=format!("curves-key cable-{i}")>
                                <span class="swatch" aria-hidden="true"></span>
                                {coil_name(i).to_string()}
                            </span>
                        }
                    })
                    .collect_view()
            }}
            <span class="curves-key planned-key">
                <span class="swatch" aria-hidden="true"></span>
                {text(i18n, |l| td_string!(l, curves.planned))}
            </span>
            <Show when=move || measured.get()>
                <span class="curves-key measured-key">
                    <span class="swatch" aria-hidden="true"></span>
                    {text(i18n, |l| td_string!(l, curves.measured_key))}
                </span>
            </Show>
        </p>
    }
}

/// One plot: the SVG, named by its caption for a screen reader, and the caption in words under it.
#[component]
pub fn PlotFigure<T, V>(
    id: String,
    kind: &'static str,
    title: T,
    plot: Memo<Option<Plot>>,
    caption: Signal<String>,
) -> impl IntoView
where
    T: Fn() -> V + Send + Sync + 'static,
    V: IntoView + 'static,
{
    let caption_id = format!("{id}-caption");
    view! {
        <figure class="move-plot" id=id data-plot=kind>
            <svg
                viewBox=format!("0 0 {WIDTH} {HEIGHT}")
                role="img"
                aria-labelledby=caption_id.clone()
                preserveAspectRatio="xMidYMid meet"
            >
                {move || plot.with(|p| p.as_ref().map(draw))}
            </svg>
            <figcaption id=caption_id>
                <strong>{title()}</strong>
                " "
                {move || caption.get()}
            </figcaption>
        </figure>
    }
}

/// The SVG's content for a plot.
fn draw(plot: &Plot) -> impl IntoView + use<> {
    let (left, top, right, bottom) = AREA;
    let rules = plot
        .rules
        .iter()
        .map(|r| {
            let label = (!r.label.is_empty()).then(|| {
                view! {
                    <text class="rule-label" x=left + 3.0 y=r.y - 3.0>
                        {r.label.clone()}
                    </text>
                }
            });
            view! {
                <line class=format!("rule {}", r.class) x1=left x2=right y1=r.y y2=r.y />
                {label}
            }
        })
        .collect_view();
    let marks = plot
        .marks
        .iter()
        .map(|m| {
            let dot = m
                .dot_y
                .map(|y| view! { <circle class="mark-dot" cx=m.x cy=y r="3.5" /> });
            view! {
                <g class=format!("mark {}", m.class) data-mark=m.class>
                    <line x1=m.x x2=m.x y1=top y2=bottom />
                    {dot}
                    <text x=m.x + 3.0 y=top + 9.0>
                        {m.label.clone()}
                    </text>
                </g>
            }
        })
        .collect_view();
    let line = |l: &geometry::Line, kind: &'static str| {
        let name = coil_name(l.cable).to_string();
        view! {
            <polyline
                class=format!("curve {kind} cable-{}", l.cable)
                data-cable=name
                data-kind=kind
                data-points=l.count.to_string()
                points=l.points.clone()
            />
        }
    };
    let planned = plot.planned.iter().map(|l| line(l, "planned")).collect_view();
    let measured = plot
        .measured
        .iter()
        .filter(|l| l.count > 0)
        .map(|l| line(l, "measured"))
        .collect_view();
    let names = plot
        .planned
        .iter()
        .filter_map(|l| {
            l.label.map(|(x, y)| {
                view! {
                    <text class=format!("cable-name cable-{}", l.cable) x=x y=y>
                        {coil_name(l.cable).to_string()}
                    </text>
                }
            })
        })
        .collect_view();
    let above = plot.above.clone().map(|words| {
        view! {
            <text class="rule-label above" x=right y=top + 9.0 text-anchor="end">
                {words}
            </text>
        }
    });
    view! {
        <rect class="plot-area" x=left y=top width=right - left height=bottom - top />
        {rules}
        {marks}
        {planned}
        {measured}
        {names}
        {above}
        <text class="axis-label" x=left - 4.0 y=top + 8.0 text-anchor="end">
            {plot.top_label.clone()}
        </text>
        <text class="axis-label" x=left - 4.0 y=bottom text-anchor="end">
            {plot.bottom_label.clone()}
        </text>
        <text class="axis-label" x=left y=HEIGHT - 5.0>
            "0 s"
        </text>
        <text class="axis-label" x=right y=HEIGHT - 5.0 text-anchor="end">
            {plot.end_label.clone()}
        </text>
    }
}
