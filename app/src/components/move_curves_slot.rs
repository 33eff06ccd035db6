//! Where the move's plots go in "Go to" and "Jog": a placeholder in the page's first download that fetches the
//! plots' code (`components/move_curves/`, a WASM chunk of its own) the first time a preview needs it — a target
//! typed, a jog button pointed at — or a move of the block's kind runs. Until then the page carries none of it
//! (docs/PERFORMANCE.md, issue 32). The server renders nothing here: the plots are the browser's.
// The `wasm_split` attribute declares the chunk's import and export (`unsafe extern "C"`, generated; sound by
// its contract: one crate, one ABI).
#![allow(unsafe_code)]
// The chunk's entry point passes Rust values (signals) between the main module and a chunk of the same build.
#![allow(improper_ctypes_definitions, improper_ctypes)]

use super::lazy_block::{ready, LazyBody};
use super::move_curves::MoveCurvesBody;
use super::move_curves_owner::CurvesOwner;
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use cablebot_shared::Vec3;
use leptos::prelude::*;
use leptos::wasm_split::wasm_split;

/// The plots of a block's moves, their code fetched when first needed.
///
/// No `Suspense` here: this placeholder is in the page's first download, and a suspense boundary's code, made
/// for this one view, weighed more than the rest of the placeholder (docs/PERFORMANCE.md, issue 32). The chunk
/// is fetched in a task of its own (`preload_curves`), and once it is there its function runs at once.
#[component]
pub fn MoveCurvesSlot(
    owner: CurvesOwner,
    /// The move the block would make now (start, target), or `None`.
    preview: Signal<Option<(Vec3, Vec3)>>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    // Whether the chunk is there, or could not be fetched (signals of a type the page has already).
    let there = RwSignal::new(false);
    let missing = RwSignal::new(false);
    // Once asked it reads nothing more, so it never runs again: the chunk follows the preview and the state.
    Effect::new(move |asked: Option<bool>| {
        if asked == Some(true) {
            return true;
        }
        let runs = live
            .state
            .with(|s| s.start.is_some() && s.motion_name.as_ref().is_some_and(|n| owner.owns(n)));
        let ask = runs || preview.with(Option::is_some);
        if ask {
            leptos::task::spawn_local(async move {
                match preload_curves().await {
                    Ok(()) => there.set(true),
                    Err(_) => missing.set(true),
                }
            });
        }
        ask
    });
    view! {
        {move || there.get().then(|| ready(std::pin::pin!(curves(owner, preview)))).flatten()}
        <p class="hint refused" hidden=move || !missing.get()>
            {text(i18n, |l| td_string!(l, lazy.failed))}
        </p>
    }
}

#[wasm_split(move_curves, fallible, preload(preload_curves), wasm_split_path = ::leptos::wasm_split)]
fn curves(owner: CurvesOwner, preview: Signal<Option<(Vec3, Vec3)>>) -> LazyBody {
    Ok(view! { <MoveCurvesBody owner preview /> }.into_any())
}
