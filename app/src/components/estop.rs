//! The emergency stop: always on screen, large, under the thumb; the Escape key does the same.
//!
//! It is a plain HTML form that posts `/api/stop`, so it stops the robot from the first paint: before the WASM
//! bundle has arrived, when it failed to load, or on a browser that cannot run it. Once hydrated, the same button
//! stops through the app (no page load) and the Escape key joins in.

use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use leptos::prelude::*;

/// Where the form posts; the server answers a form (not a script) with a redirect back to the page.
pub const STOP_ACTION: &str = "/api/stop";

/// No confirmation: a stop that asks "are you sure?" is not an emergency stop.
#[component]
pub fn EmergencyStop() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let handle = window_event_listener(leptos::ev::keydown, move |event| {
        if event.key() == "Escape" {
            live.stop();
        }
    });
    on_cleanup(move || handle.remove());
    view! {
        <form
            class="estop-form"
            method="post"
            action=STOP_ACTION
            on:submit=move |event| {
                event.prevent_default();
                live.stop();
            }
        >
            <button
                type="submit"
                class="estop"
                id="estop"
                aria-keyshortcuts="Escape"
                title=move || t_string!(i18n, estop.hint)
            >
                {text(i18n, |l| td_string!(l, estop.label))}
            </button>
        </form>
        <BundleNote />
    }
}

/// Until the page's program runs, a line says that only STOP works yet; if the bundle fails to load (blocked,
/// truncated, gone after an upgrade), it says so. Shown and hidden by CSS from the attributes the hydration
/// script and the app set (`html[data-bundle]`, `main[data-hydrated]`), so it needs no script of its own.
#[component]
fn BundleNote() -> impl IntoView {
    let i18n = use_i18n();
    view! {
        <p class="bundle-note bundle-loading" id="bundle-loading" role="status">
            {text(i18n, |l| td_string!(l, bundle.loading))}
        </p>
        <p class="bundle-note bundle-failed" id="bundle-failed" role="alert">
            {text(i18n, |l| td_string!(l, bundle.failed))}
        </p>
    }
}
