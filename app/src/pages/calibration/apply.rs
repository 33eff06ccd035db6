//! Step 4 of the self-calibration: apply the fit (one atomic configuration write that keeps the previous
//! calibration), or undo the last one; then the saved positions the robot no longer reaches are flagged.

use super::state::{use_selfcal, Run};
use crate::components::refusal::refusal_text;
use crate::format::point;
use crate::i18n::*;
use crate::live::{use_live, Notice};
use crate::text::{text, text_with};
use crate::wire::Applied;
use leptos::either::Either;
use leptos::prelude::*;

#[component]
pub fn Apply() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let selfcal = use_selfcal();
    // Apply and undo answer alike: the robot as it is now, its history, the positions it no longer reaches.
    let done = move |undone: bool| {
        move |live: crate::live::Live, applied: Applied| {
            live.robot.set(applied.robot.clone());
            live.refresh_positions();
            selfcal.session.update(|s| {
                s.history = applied.history;
                s.report = None;
            });
            if undone {
                // The ellipses belonged to the calibration just taken back.
                selfcal.report.set(None);
            }
            let what = if undone {
                t_string!(i18n, selfcal.undone).to_string()
            } else {
                t_string!(i18n, selfcal.applied).to_string()
            };
            live.notice.set(Some(Notice::Done { what }));
            selfcal.applied.set(Some(applied));
        }
    };
    let apply = move |_| live.send_then("/api/calibration/apply", serde_json::json!({}), done(false));
    let undo = move |_| live.send_then("/api/calibration/undo", serde_json::json!({}), done(true));
    let can_apply = move || selfcal.session.with(|s| s.report.is_some()) && !selfcal.run.with(Run::busy);
    let history = move || selfcal.session.with(|s| s.history);
    view! {
        <>
            // Every order here is the teacher's: the server refuses the others, the page says so and greys it.
            <fieldset class="teacher-only" disabled=move || !live.may_set_up()>
            <p class="help">{text(i18n, |l| td_string!(l, selfcal.apply_help))}</p>
            <Show when=move || selfcal.report.with(|r| r.as_ref().is_some_and(|r| !r.verdict.passed)) && can_apply()>
                <p class="warn-text" id="selfcal-apply-warning">{text(i18n, |l| td_string!(l, selfcal.apply_failed_verdict))}</p>
            </Show>
            <button type="button" class="primary wide" id="selfcal-apply-button" disabled=move || !can_apply() on:click=apply>
                {text(i18n, |l| td_string!(l, selfcal.apply))}
            </button>
            <button
                type="button"
                class="wide"
                id="selfcal-undo"
                disabled=move || history() == 0 || selfcal.run.with(Run::busy)
                on:click=undo
            >
                {text(i18n, |l| td_string!(l, selfcal.undo))}
            </button>
            <p class="hint" id="selfcal-history">{text_with(move || t_string!(i18n, selfcal.history, count = history()).to_string())}</p>
            {move || selfcal.applied.get().map(|applied| view! { <Unreachable applied /> })}
            </fieldset>
        </>
    }
}

/// The saved positions the calibration now in force refuses, with the reason; or that all are fine.
#[component]
fn Unreachable(applied: Applied) -> impl IntoView {
    let i18n = use_i18n();
    if applied.unreachable.is_empty() {
        return Either::Left(
            view! { <p class="ok" id="selfcal-reachable">{text(i18n, |l| td_string!(l, selfcal.all_reachable))}</p> },
        );
    }
    let rows = applied
        .unreachable
        .into_iter()
        .map(|u| {
            let name = u.name.clone();
            view! {
                <li data-name=name>
                    <strong>{u.name}</strong>
                    " ("
                    {point(u.position)}
                    ") — "
                    <span class="reason">{refusal_text(i18n.get_locale(), &u.refusal)}</span>
                </li>
            }
        })
        .collect_view();
    Either::Right(view! {
        <div class="unreachable" id="selfcal-unreachable" role="alert">
            <p><strong>{text(i18n, |l| td_string!(l, selfcal.unreachable))}</strong></p>
            <ul>{rows}</ul>
        </div>
    })
}
