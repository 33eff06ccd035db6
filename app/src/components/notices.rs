//! The motion bar (what is moving, how far along, time left) and the last notice, under the top bar.

use super::refusal::refusal_text;
use crate::i18n::*;
use crate::live::{use_live, Notice};
use crate::said;
use crate::text::text;
use leptos::prelude::*;

#[component]
pub fn MotionBar() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    // The motion in the page's language (the English name from a server that sends no code).
    let motion = move || {
        live.state.with(|state| match &state.motion_name {
            Some(name) => Some(said::motion(i18n.get_locale(), name)),
            None => state.motion.clone(),
        })
    };
    // A paused program still holds the motion, but nothing moves: the bar says so.
    let paused = move || {
        live.state
            .with(|state| state.program.as_ref().is_some_and(|p| p.running && p.paused))
    };
    let progress = move || live.state.with(|state| state.progress.clone()).filter(|_| !paused());
    view! {
        <div class="motion-bar" role="status" aria-live="polite">
            <Show when=move || motion().is_some()>
                <div class="moving" class:paused=paused>
                    <span class="what">
                        {move || {
                            let l = i18n.get_locale();
                            if paused() { td_string!(l, motion.paused) } else { td_string!(l, motion.moving) }
                        }} " " {move || motion().unwrap_or_default()}
                    </span>
                    {move || {
                        progress()
                            .map(|p| {
                                let percent = (p.fraction * 100.0).clamp(0.0, 100.0);
                                view! {
                                    <progress max="100" value=format!("{percent:.0}")></progress>
                                    <span class="left">
                                        {format!("{percent:.0} %")} " · "
                                        {t!(i18n, motion.left, seconds = format!("{:.1}", p.remaining_s))}
                                    </span>
                                }
                            })
                    }}
                </div>
            </Show>
            <Show when=move || !live.connected.get()>
                <p class="notice offline" data-hydrated-only="">{text(i18n, |l| td_string!(l, notice.offline))}</p>
            </Show>
            {move || live.notice.get().map(|notice| view! { <NoticeLine notice /> })}
        </div>
    }
}

#[component]
fn NoticeLine(notice: Notice) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let class = match &notice {
        Notice::Busy { .. } => "busy",
        Notice::Unreachable { .. } | Notice::Refused { .. } => "refused",
        Notice::Failed { .. } | Notice::StopFailed { .. } => "failed",
        Notice::Stopped { .. } => "stopped",
        Notice::Done { .. } => "done",
    };
    // A closure, so switching the language also translates the message on screen.
    let text = move || describe(i18n, &notice);
    view! {
        <p class=format!("notice {class}") role="alert">
            <span>{text}</span>
            // Only the page's program can dismiss: hidden until it runs (frame.css).
            <button
                class="dismiss"
                data-hydrated-only=""
                aria-label=move || t_string!(i18n, notice.dismiss)
                on:click=move |_| live.notice.set(None)
            >
                "×"
            </button>
        </p>
    }
}

fn describe(i18n: leptos_i18n::I18nContext<Locale>, notice: &Notice) -> String {
    let locale = i18n.get_locale();
    match notice {
        Notice::Busy { moving } => t_string!(i18n, notice.busy, moving = said::motion(locale, moving)).to_string(),
        Notice::Unreachable { refusal } => {
            t_string!(i18n, notice.unreachable, reason = refusal_text(locale, refusal)).to_string()
        }
        Notice::Refused {
            field: Some(field),
            said,
        } => t_string!(
            i18n,
            notice.refused,
            field = field.clone(),
            reason = said::said(locale, said)
        )
        .to_string(),
        Notice::Refused { field: None, said } => {
            t_string!(i18n, notice.unreachable, reason = said::said(locale, said)).to_string()
        }
        Notice::Failed { said } => t_string!(i18n, notice.failed, reason = said::said(locale, said)).to_string(),
        Notice::Stopped { said } => t_string!(i18n, notice.stopped, reason = said::said(locale, said)).to_string(),
        Notice::StopFailed { coils } => {
            let coils: Vec<String> = coils.iter().map(|coil| said::said(locale, coil)).collect();
            t_string!(i18n, notice.stop_failed, coils = coils.join("; ")).to_string()
        }
        Notice::Done { what } => what.clone(),
    }
}
