//! Where the other devices of the class reach the robot: every address the server listens on, as a teacher
//! types it into a phone on the same Wi-Fi (the server prints the same list when it starts). The block's body is a
//! chunk of its own, fetched when the block is first unfolded (`lazy_bodies.rs`).

use crate::client;
use crate::i18n::*;
use crate::text::text;
use crate::wire::Addresses;
use leptos::prelude::*;
use leptos::task::spawn_local;

#[component]
pub fn Join() -> impl IntoView {
    let i18n = use_i18n();
    let urls = RwSignal::new(None::<Vec<String>>);
    // Only the browser asks; the list can change when the computer joins another network.
    Effect::new(move |_| {
        spawn_local(async move {
            if let Ok(addresses) = client::get::<Addresses>("/api/addresses").await {
                urls.set(Some(addresses.urls));
            }
        })
    });
    let rows = move || {
        urls.get()
            .unwrap_or_default()
            .into_iter()
            .map(|url| view! { <li><a href=url.clone() class="join-url">{url.clone()}</a></li> })
            .collect_view()
    };
    view! {
        <p class="help">{text(i18n, |l| td_string!(l, join.help))}</p>
        <Show
            when=move || urls.with(|list| list.as_ref().is_none_or(|list| !list.is_empty()))
            fallback=move || view! { <p class="empty">{text(i18n, |l| td_string!(l, join.none))}</p> }
        >
            <ul class="join-list" id="join-list">{rows}</ul>
        </Show>
    }
}
