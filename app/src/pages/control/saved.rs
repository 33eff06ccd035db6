//! Saved positions: each one remembered with "Save!", with Go and Remove.

use crate::components::block::Block;
use crate::format::point;
use crate::i18n::*;
use crate::live::{use_live, ControlKind};
use crate::text::text;
use crate::wire::{Deleted, NameRequest};
use leptos::prelude::*;

#[component]
pub fn SavedBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let go = move |name: String| live.send("/api/positions/go", NameRequest { name });
    let remove = move |name: String| {
        live.send_then("/api/positions/delete", NameRequest { name }, |live, _: Deleted| {
            live.refresh_positions()
        })
    };
    let rows = move || {
        live.positions.with(|positions| {
            positions
                .iter()
                .map(|saved| {
                    let (for_go, for_remove) = (saved.name.clone(), saved.name.clone());
                    view! {
                        <li class="saved" data-name=saved.name.clone()>
                            <span class="name">{saved.name.clone()}</span>
                            <span class="where">{point(saved.position)} " m"</span>
                            <button
                                type="button"
                                class="go primary"
                                disabled=move || live.lock(ControlKind::Other).is_some()
                                on:click=move |_| go(for_go.clone())
                            >
                                {text(i18n, |l| td_string!(l, saved.go))}
                            </button>
                            <button
                                type="button"
                                class="remove"
                                disabled=move || !live.may_set_up()
                                on:click=move |_| remove(for_remove.clone())
                            >
                                {text(i18n, |l| td_string!(l, saved.remove))}
                            </button>
                        </li>
                    }
                })
                .collect_view()
        })
    };
    view! {
        <Block id="saved" title=move || text(i18n, |l| td_string!(l, saved.title))>
            <Show
                when=move || live.positions.with(|p| !p.is_empty())
                fallback=move || view! { <p class="empty">{text(i18n, |l| td_string!(l, saved.empty))}</p> }
            >
                <ul class="saved-list">{rows}</ul>
            </Show>
        </Block>
    }
}
