//! The emergency stop: always on screen, large, under the thumb; the Escape key does the same.

use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use leptos::prelude::*;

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
        <button
            class="estop"
            id="estop"
            aria-keyshortcuts="Escape"
            title=move || t_string!(i18n, estop.hint)
            on:click=move |_| live.stop()
        >
            {text(i18n, |l| td_string!(l, estop.label))}
        </button>
    }
}
