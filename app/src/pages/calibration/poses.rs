//! Step 1 of the self-calibration: the poses to visit (proposed by the server, or the teacher's own), each
//! visited and recorded — the motor position of every coil, and where the platform is when that is known.

use super::runner::{go_and_record, record_here, run_all};
use super::state::{use_selfcal, Run};
use crate::components::decimal_input::DecimalInput;
use crate::format::{fixed, fixed3, parse_number, point};
use crate::i18n::*;
use crate::live::{use_live, Notice};
use crate::text::{text, text_with, ErrorLine};
use crate::wire::{CalibrationSession, Cleared, ProposeRequest, Proposed};
use cablebot_shared::calibration::MIN_POSES;
use leptos::either::{Either, EitherOf3};
use leptos::prelude::*;

/// Poses proposed unless the teacher asks for another number: enough, with tape distances, heights and the
/// home point, for a verdict that passes on a classroom robot.
const DEFAULT_COUNT: usize = 12;
/// σ of the home point (mm) unless the teacher says otherwise: a platform set on a marked spot with care.
/// The cable zeros are known about as well as this (1 mm keeps them within the verdict's 3 mm at 95 %).
const HOME_SIGMA_MM: f64 = 1.0;

#[component]
pub fn Poses() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let selfcal = use_selfcal();
    let count = RwSignal::new(DEFAULT_COUNT.to_string());
    let count_error = RwSignal::new(None::<String>);

    let propose = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        let Some(n) = count
            .with_untracked(|text| text.trim().parse::<usize>().ok())
            .filter(|n| (1..=60).contains(n))
        else {
            count_error.set(Some(t_string!(i18n, selfcal.bad_count).to_string()));
            return;
        };
        count_error.set(None);
        live.send_then(
            "/api/calibration/propose",
            ProposeRequest {
                count: n,
                min_sigma: None,
            },
            move |_, answer: Proposed| {
                selfcal.visited.set(Vec::new());
                selfcal.proposed.set(answer.poses);
            },
        );
    };
    let clear = move |_| {
        live.send_then(
            "/api/calibration/clear",
            serde_json::json!({}),
            move |live, _: Cleared| {
                selfcal.session.set(CalibrationSession {
                    history: selfcal.session.with_untracked(|s| s.history),
                    ..Default::default()
                });
                selfcal.report.set(None);
                selfcal.refusal.set(None);
                selfcal.visited.set(Vec::new());
                live.notice.set(Some(Notice::Done {
                    what: t_string!(i18n, selfcal.cleared).to_string(),
                }));
            },
        );
    };
    let busy = move || selfcal.run.with(Run::busy);
    let left = move || {
        selfcal.proposed.with(|poses| {
            (0..poses.len())
                .filter(|&k| !poses[k].is_home && selfcal.recorded_for(k).is_none())
                .count()
        })
    };
    let recorded = move || selfcal.session.with(|s| s.poses.len());

    view! {
        <>
            // Every order here is the teacher's: the server refuses the others, the page says so and greys it.
            <fieldset class="teacher-only" disabled=move || !live.may_set_up()>
            <p class="help">{text(i18n, |l| td_string!(l, selfcal.intro))}</p>
            <p class="help">{text(i18n, |l| td_string!(l, selfcal.poses_help))}</p>
            <form class="propose" on:submit=propose novalidate>
                <label for="selfcal-count">{text(i18n, |l| td_string!(l, selfcal.count))}</label>
                <input
                    id="selfcal-count"
                    type="text"
                    inputmode="numeric"
                    autocomplete="off"
                    prop:value=move || count.get()
                    on:input=move |event| count.set(event_target_value(&event))
                />
                <button type="submit" class="primary" id="selfcal-propose" disabled=busy>
                    {text(i18n, |l| td_string!(l, selfcal.propose))}
                </button>
            </form>
            <ErrorLine error=count_error />
            <ol class="pose-list" id="selfcal-pose-list">
                {move || {
                    selfcal
                        .proposed
                        .get()
                        .into_iter()
                        .enumerate()
                        .map(|(k, pose)| view! { <PoseRow k pose /> })
                        .collect_view()
                }}
            </ol>
            <Show when=move || selfcal.proposed.with(|p| !p.is_empty())>
                {move || match selfcal.run.get() {
                    Run::Idle => Either::Left(view! {
                        <button
                            type="button"
                            class="primary wide"
                            id="selfcal-run-all"
                            disabled=move || left() == 0
                            on:click=move |_| run_all(i18n, live, selfcal)
                        >
                            {text_with(move || t_string!(i18n, selfcal.run_all, left = left()).to_string())}
                        </button>
                    }),
                    running => Either::Right(view! { <RunProgress running /> }),
                }}
            </Show>
            <p class="recorded-count" id="selfcal-recorded" class:enough={move || recorded() >= MIN_POSES}>
                {text_with(move || t_string!(i18n, selfcal.recorded, count = recorded(), least = MIN_POSES).to_string())}
            </p>
            <RecordedList />
            <OwnPose />
            <button type="button" class="wide" id="selfcal-clear" on:click=clear disabled=busy>
                {text(i18n, |l| td_string!(l, selfcal.clear))}
            </button>
            </fieldset>
        </>
    }
}

/// One proposed pose: where, how well conditioned, and its button (or that it is recorded).
#[component]
fn PoseRow(k: usize, pose: cablebot_shared::ProposedPose) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let selfcal = use_selfcal();
    let recorded = move || selfcal.recorded_for(k);
    let current = move || selfcal.run.with(|run| run.pose() == Some(k));
    let busy = move || selfcal.run.with(Run::busy);
    let p = pose.position;
    let where_ = format!("{}, {}, {}", fixed3(p.x), fixed3(p.y), fixed3(p.z));
    let home = pose.is_home;
    // How precisely the platform sits on the home point: it sets how well the cable zeros are known.
    let home_sigma_mm = RwSignal::new(HOME_SIGMA_MM.to_string());
    let home_error = RwSignal::new(None::<String>);
    let record_home = move |_| {
        let Some(sigma) = home_sigma_mm
            .with_untracked(|t| parse_number(t))
            .filter(|s| *s > 0.0 && *s <= 1000.0)
        else {
            home_error.set(Some(
                t_string!(i18n, selfcal.bad_sigma, field = t_string!(i18n, selfcal.home_pose)).to_string(),
            ));
            return;
        };
        home_error.set(None);
        record_here(live, selfcal, Some(([p.x, p.y, p.z], Some(sigma / 1000.0))));
    };
    view! {
        <li class="pose" class:done=move || recorded().is_some() class:current=current data-pose=k.to_string() data-home=home.to_string()>
            <div class="what">
                <strong>
                    {text_with(move || {
                        if home {
                            t_string!(i18n, selfcal.home_pose).to_string()
                        } else {
                            t_string!(i18n, selfcal.pose, number = k + 1).to_string()
                        }
                    })}
                </strong>
                <span class="where">
                    {where_} " m · " {text(i18n, |l| td_string!(l, selfcal.conditioning))} " " {fixed(pose.sigma_min, 2)}
                </span>
                {home.then(|| view! { <span class="hint">{text(i18n, |l| td_string!(l, selfcal.home_help))}</span> })}
            </div>
            {home.then(|| view! {
                <div class="home-sigma" class:recorded={move || recorded().is_some()}>
                    <label for="selfcal-home-sigma">{text(i18n, |l| td_string!(l, selfcal.home_sigma))}</label>
                    <DecimalInput value={home_sigma_mm} {..} id="selfcal-home-sigma" />
                </div>
                <ErrorLine error=home_error />
            })}
            {move || match recorded() {
                Some(number) => EitherOf3::A(view! { <span class="ok recorded">"✓ " {text_with(move || t_string!(i18n, selfcal.recorded_as, number = number).to_string())}</span> }),
                None if home => EitherOf3::B(view! {
                    <button type="button" class="record-home" disabled=busy on:click=record_home>
                        {text(i18n, |l| td_string!(l, selfcal.record_home))}
                    </button>
                }),
                None => EitherOf3::C(view! {
                    <button type="button" class="go-record" disabled=busy on:click=move |_| go_and_record(i18n, live, selfcal, k)>
                        {text_with(move || {
                            if current() { t_string!(i18n, selfcal.going) } else { t_string!(i18n, selfcal.go_record) }.to_string()
                        })}
                    </button>
                }),
            }}
        </li>
    }
}

/// Where "run all" is: which pose, how many done, and a way to end it after this pose.
#[component]
fn RunProgress(running: Run) -> impl IntoView {
    let i18n = use_i18n();
    let selfcal = use_selfcal();
    let (pose, done, total, recording) = match running {
        Run::Moving { pose, done, total } => (pose, done, total, false),
        Run::Recording { pose, done, total } => (pose, done, total, true),
        Run::Idle => (0, 0, 1, false),
    };
    let percent = 100.0 * done as f64 / total.max(1) as f64;
    view! {
        <div class="run-progress" id="selfcal-progress" role="status">
            <p>
                {text_with(move || {
                    let what = if recording {
                        t_string!(i18n, selfcal.recording, number = pose + 1).to_string()
                    } else {
                        t_string!(i18n, selfcal.moving_to, number = pose + 1).to_string()
                    };
                    format!("{what} · {}", t_string!(i18n, selfcal.progress, done = done, total = total))
                })}
            </p>
            <progress max="100" value=format!("{percent:.0}")></progress>
            <button
                type="button"
                class="wide"
                id="selfcal-stop-run"
                disabled=move || selfcal.cancel.get()
                on:click=move |_| selfcal.cancel.set(true)
            >
                {text(i18n, |l| td_string!(l, selfcal.stop_after))}
            </button>
        </div>
    }
}

/// The poses recorded so far, in a fold.
#[component]
fn RecordedList() -> impl IntoView {
    let i18n = use_i18n();
    let selfcal = use_selfcal();
    view! {
        <Show when=move || selfcal.session.with(|s| !s.poses.is_empty())>
            <details class="recorded-list">
                <summary>{text(i18n, |l| td_string!(l, selfcal.recorded_list))}</summary>
                <ul>
                    {move || {
                        selfcal
                            .session
                            .get()
                            .poses
                            .into_iter()
                            .map(|pose| {
                                let at = pose.position.map(point).unwrap_or_else(|| "–".into());
                                let known = pose.known_position.map(point);
                                view! {
                                    <li>
                                        <strong>{format!("#{}", pose.number)}</strong>
                                        " "
                                        {at}
                                        {known.map(|k| view! { " · " {text_with(move || t_string!(i18n, selfcal.known_at, position = k.clone()).to_string())} })}
                                    </li>
                                }
                            })
                            .collect_view()
                    }}
                </ul>
            </details>
        </Show>
    }
}

/// The teacher's own pose: where the platform stands now, with its measured position if typed.
#[component]
fn OwnPose() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let selfcal = use_selfcal();
    let xyz = [0; 3].map(|_| RwSignal::new(String::new()));
    let sigma_mm = RwSignal::new("2".to_string());
    let error = RwSignal::new(None::<String>);
    let record = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        let typed: Vec<String> = xyz.iter().map(|s| s.get_untracked()).collect();
        if typed.iter().all(|t| t.trim().is_empty()) {
            error.set(None);
            record_here(live, selfcal, None);
            return;
        }
        let mut p = [0.0; 3];
        for (k, text) in typed.iter().enumerate() {
            let Some(v) = parse_number(text) else {
                let field = ["x", "y", "z"][k];
                error.set(Some(t_string!(i18n, setup.not_a_number, field = field).to_string()));
                return;
            };
            p[k] = v;
        }
        let Some(sigma) = sigma_mm
            .with_untracked(|t| parse_number(t))
            .filter(|s| *s > 0.0 && *s <= 1000.0)
        else {
            error.set(Some(t_string!(i18n, selfcal.bad_sigma, field = "σ").to_string()));
            return;
        };
        error.set(None);
        record_here(live, selfcal, Some((p, Some(sigma / 1000.0))));
    };
    view! {
        <details class="own-pose">
            <summary>{text(i18n, |l| td_string!(l, selfcal.own_title))}</summary>
            <p class="help">{text(i18n, |l| td_string!(l, selfcal.own_help))}</p>
            <form on:submit=record novalidate>
                <div class="pairs">
                    {["x", "y", "z"]
                        .into_iter()
                        .zip(xyz)
                        .map(|(axis, signal)| {
                            let id = format!("selfcal-own-{axis}");
                            view! {
                                <label for=id.clone()>{format!("{axis} (m)")}</label>
                                <DecimalInput value={signal} {..} id=id />
                            }
                        })
                        .collect_view()}
                    <label for="selfcal-own-sigma">"σ (mm)"</label>
                    <DecimalInput value={sigma_mm} {..} id="selfcal-own-sigma" />
                </div>
                <ErrorLine error=error />
                <button type="submit" class="wide" id="selfcal-record-here" disabled=move || selfcal.run.with(Run::busy)>
                    {text(i18n, |l| td_string!(l, selfcal.record_here))}
                </button>
            </form>
        </details>
    }
}
