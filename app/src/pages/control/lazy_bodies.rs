//! The Control page's classroom blocks — the challenge, sequences, the workspace map and the maths view — each
//! folded at first and fetched as a WASM chunk of its own when first unfolded (docs/PERFORMANCE.md, "Web
//! bundle"). A block whose activity runs (a challenge, a sequence) unfolds itself.
// The `wasm_split` attribute declares each chunk's import and export (`unsafe extern "C"`, generated; sound by
// its contract: one crate, one ABI).
#![allow(unsafe_code)]

use super::challenge::Challenge;
use super::maths::Maths;
use super::sequences::Sequences;
use crate::components::lazy_block::{LazyBlock, LazyBody};
use crate::components::workspace_map::WorkspaceMap;
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use leptos::prelude::*;
use leptos::wasm_split::wasm_split;

#[component]
pub fn ChallengeBlock(
    /// A point tapped on the picture's top view (x, y in metres), for the target.
    picked: RwSignal<Option<[f64; 2]>>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let running = Signal::derive(move || live.state.with(|state| state.challenge.is_some()));
    view! {
        <LazyBlock
            id="challenge"
            title=move || text(i18n, |l| td_string!(l, challenge.title))
            load=move || challenge(picked)
            open_when=running
        />
    }
}

#[component]
pub fn SequencesBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let running = Signal::derive(move || live.state.with(|state| state.sequence_run.is_some()));
    view! {
        <LazyBlock
            id="sequences"
            title=move || text(i18n, |l| td_string!(l, sequence.title))
            load=sequences
            open_when=running
        />
    }
}

#[component]
pub fn WorkspaceMapBlock() -> impl IntoView {
    let i18n = use_i18n();
    view! { <LazyBlock id="workspace" title=move || text(i18n, |l| td_string!(l, workspace.title)) load=workspace_map /> }
}

#[component]
pub fn MathsBlock() -> impl IntoView {
    let i18n = use_i18n();
    view! { <LazyBlock id="maths" title=move || text(i18n, |l| td_string!(l, maths.title)) load=maths /> }
}

#[wasm_split(control_challenge, fallible, wasm_split_path = ::leptos::wasm_split)]
fn challenge(picked: RwSignal<Option<[f64; 2]>>) -> LazyBody {
    Ok(view! { <Challenge picked /> }.into_any())
}

#[wasm_split(control_sequences, fallible, wasm_split_path = ::leptos::wasm_split)]
fn sequences() -> LazyBody {
    Ok(view! { <Sequences /> }.into_any())
}

#[wasm_split(control_workspace_map, fallible, wasm_split_path = ::leptos::wasm_split)]
fn workspace_map() -> LazyBody {
    Ok(view! { <WorkspaceMap /> }.into_any())
}

#[wasm_split(control_maths, fallible, wasm_split_path = ::leptos::wasm_split)]
fn maths() -> LazyBody {
    Ok(view! { <Maths /> }.into_any())
}
