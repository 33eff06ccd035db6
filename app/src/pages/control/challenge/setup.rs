//! The teacher's side of the challenge: the target (typed, a saved position, or tapped on the picture), the
//! success radius, the mode and the student's name, then Start.

use super::mode_label;
use crate::client::{self, Failure};
use crate::components::decimal_input::DecimalInput;
use crate::components::refusal::refusal_text;
use crate::format::{fixed, fixed3, parse_number};
use crate::i18n::*;
use crate::live::{use_live, Notice};
use crate::text::text;
use crate::wire::{ChallengeMode, ChallengeStartRequest, ChallengeState, ChallengeTarget};
use cablebot_shared::{RobotDesign, Vec3};
use leptos::prelude::*;
use leptos::task::spawn_local;

/// Where the target comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    Point,
    Saved,
}

/// What the teacher typed, checked before anything is sent.
#[derive(Debug, Clone, PartialEq)]
enum Problem {
    NotANumber(&'static str),
    NoSavedPosition,
    Said {
        field: Option<String>,
        said: crate::wire::Said,
    },
}

#[component]
pub fn SetupForm(picked: RwSignal<Option<[f64; 2]>>) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let start = live.state.with_untracked(|s| s.position).unwrap_or_else(|| {
        let home = live.robot.with_untracked(|info| info.robot.home);
        [home.x, home.y, home.z]
    });
    let xyz = [0, 1, 2].map(|i| RwSignal::new(fixed3(start[i])));
    let source = RwSignal::new(Source::Point);
    let saved = RwSignal::new(
        live.positions
            .with_untracked(|p| p.first().map(|p| p.name.clone()).unwrap_or_default()),
    );
    let radius_cm = RwSignal::new("5".to_string());
    let mode = RwSignal::new(ChallengeMode::Coils);
    let student = RwSignal::new(String::new());
    let problem = RwSignal::new(None::<Problem>);
    // A tap on the picture's top view fills x and y.
    Effect::new(move |_| {
        if let Some([x, y]) = picked.get() {
            xyz[0].set(fixed3(x));
            xyz[1].set(fixed3(y));
            source.set(Source::Point);
        }
    });
    let typed_point = move || -> Result<[f64; 3], Problem> {
        let mut p = [0.0; 3];
        for (i, axis) in ["x", "y", "z"].into_iter().enumerate() {
            p[i] = xyz[i].with(|t| parse_number(t)).ok_or(Problem::NotANumber(axis))?;
        }
        Ok(p)
    };
    // The target as it would be sent, with what the page can say about it before sending.
    let target_point = move || -> Option<[f64; 3]> {
        match source.get() {
            Source::Point => typed_point().ok(),
            Source::Saved => saved.with(|name| {
                live.positions
                    .with(|p| p.iter().find(|p| &p.name == name).map(|p| p.position))
            }),
        }
    };
    let preview = move || {
        let p = target_point()?;
        let target = Vec3::new(p[0], p[1], p[2]);
        let design = live.design()?;
        let reach = design
            .check(&target)
            .err()
            .map(|refusal| refusal_text(i18n.get_locale(), &refusal));
        let distance = live.position().map(|now| (now - target).norm());
        Some((distance, reach))
    };
    let begin = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        let target = match source.get_untracked() {
            Source::Point => match typed_point() {
                Ok(p) => ChallengeTarget::Point(p),
                Err(e) => return problem.set(Some(e)),
            },
            Source::Saved => {
                let name = saved.get_untracked();
                if name.is_empty() {
                    return problem.set(Some(Problem::NoSavedPosition));
                }
                ChallengeTarget::Saved(name)
            }
        };
        let Some(radius_m) = radius_cm.with_untracked(|t| parse_number(t)).map(|cm| cm / 100.0) else {
            return problem.set(Some(Problem::NotANumber("radius")));
        };
        let name = student.get_untracked().trim().to_string();
        let request = ChallengeStartRequest {
            target,
            radius_m,
            mode: mode.get_untracked(),
            student: (!name.is_empty()).then_some(name),
        };
        problem.set(None);
        live.notice.set(None);
        spawn_local(async move {
            match client::post::<_, ChallengeState>("/api/challenge/start", &request).await {
                Ok(_) => {}
                Err(Failure::Refused(body)) => problem.set(Some(Problem::Said {
                    field: body.field,
                    said: body.said,
                })),
                Err(failure) => live.notice.set(Some(Notice::from(failure))),
            }
        });
    };
    let problem_text = move || {
        problem.get().map(|p| match p {
            Problem::NotANumber(field) => t_string!(i18n, challenge.not_a_number, field = field).to_string(),
            Problem::NoSavedPosition => t_string!(i18n, challenge.no_saved).to_string(),
            Problem::Said {
                field: Some(field),
                said,
            } => {
                format!("{field}: {}", crate::said::said(i18n.get_locale(), &said))
            }
            Problem::Said { field: None, said } => crate::said::said(i18n.get_locale(), &said),
        })
    };
    let saved_options = move || {
        let chosen = saved.get();
        live.positions.with(|positions| {
            positions
                .iter()
                .map(|p| {
                    view! {
                        <option value=p.name.clone() selected=p.name == chosen>
                            {p.name.clone()}
                        </option>
                    }
                })
                .collect_view()
        })
    };
    let mode_choice = move |m: ChallengeMode| {
        view! {
            <label class:selected=move || mode.get() == m>
                <input
                    type="radio"
                    name="challenge-mode"
                    value=m.as_str()
                    prop:checked=move || mode.get() == m
                    on:change=move |_| mode.set(m)
                />
                {move || mode_label(i18n, m)}
            </label>
        }
    };
    view! {
        <form class="challenge-setup" id="challenge-setup" on:submit=begin novalidate>
            <fieldset class="segmented" id="challenge-source">
                <legend class="visually-hidden">{text(i18n, |l| td_string!(l, challenge.target))}</legend>
                <label class:selected=move || source.get() == Source::Point>
                    <input
                        type="radio"
                        name="challenge-source"
                        value="point"
                        prop:checked=move || source.get() == Source::Point
                        on:change=move |_| source.set(Source::Point)
                    />
                    {text(i18n, |l| td_string!(l, challenge.source_point))}
                </label>
                <label class:selected=move || source.get() == Source::Saved>
                    <input
                        type="radio"
                        name="challenge-source"
                        value="saved"
                        prop:checked=move || source.get() == Source::Saved
                        on:change=move |_| source.set(Source::Saved)
                    />
                    {text(i18n, |l| td_string!(l, challenge.source_saved))}
                </label>
            </fieldset>
            <div class="xyz" hidden=move || source.get() != Source::Point>
                {["x", "y", "z"]
                    .into_iter()
                    .enumerate()
                    .map(|(i, axis)| {
                        let id = format!("challenge-{axis}");
                        view! {
                            <label for=id.clone()>{axis} " (m)"</label>
                            <DecimalInput value={xyz[i]} {..} id=id />
                        }
                    })
                    .collect_view()}
            </div>
            <p class="hint" hidden=move || source.get() != Source::Point>
                {text(i18n, |l| td_string!(l, challenge.tap_hint))}
            </p>
            <div class="wide-field" hidden=move || source.get() != Source::Saved>
                <label for="challenge-saved">{text(i18n, |l| td_string!(l, challenge.source_saved))}</label>
                <select
                    id="challenge-saved"
                    prop:value=move || saved.get()
                    on:change=move |event| saved.set(event_target_value(&event))
                >
                    {saved_options}
                </select>
            </div>
            <div class="xyz">
                <label for="challenge-radius">{text(i18n, |l| td_string!(l, challenge.radius))}</label>
                <DecimalInput value={radius_cm} {..} id="challenge-radius" />
                <label for="challenge-student">{text(i18n, |l| td_string!(l, challenge.student))}</label>
                <input
                    id="challenge-student"
                    type="text"
                    autocomplete="off"
                    maxlength="40"
                    prop:value=move || student.get()
                    on:input=move |event| student.set(event_target_value(&event))
                />
            </div>
            <fieldset class="segmented modes" id="challenge-mode">
                <legend>{text(i18n, |l| td_string!(l, challenge.mode))}</legend>
                {mode_choice(ChallengeMode::Coils)}
                {mode_choice(ChallengeMode::Cartesian)}
            </fieldset>
            <p class="preview-status" id="challenge-preview">
                {move || {
                    preview()
                        .map(|(distance, reach)| match reach {
                            Some(why) => {
                                t_string!(i18n, challenge.unreachable, reason = why).to_string()
                            }
                            None => {
                                distance
                                    .map(|d| {
                                        t_string!(i18n, challenge.distance_now, metres = fixed(d, 3))
                                            .to_string()
                                    })
                                    .unwrap_or_default()
                            }
                        })
                }}
            </p>
            {move || {
                problem_text()
                    .map(|text| view! { <p class="field-error" id="challenge-error" role="alert">{text}</p> })
            }}
            <button type="submit" class="primary wide" id="challenge-start">
                {text(i18n, |l| td_string!(l, challenge.start))}
            </button>
        </form>
    }
}
