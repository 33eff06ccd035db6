//! The Control page's classroom blocks — who drives, who may join, the phone on the platform, the challenge, the programs
//! (their one list, the step editor and the text editor), the workspace map and the maths view — each folded
//! at first and fetched as a WASM chunk of its own when first unfolded (docs/PERFORMANCE.md, "The page a phone
//! gets"). A block whose activity runs (a challenge, a program) unfolds itself.
// The `wasm_split` attribute declares each chunk's import and export (`unsafe extern "C"`, generated; sound by
// its contract: one crate, one ABI).
#![allow(unsafe_code)]
// The chunks' entry points pass Rust values (signals, callbacks) between the main module and a chunk of the
// same build, never to foreign code.
#![allow(improper_ctypes_definitions, improper_ctypes)]

use super::challenge::Challenge;
use super::join::Join;
use super::maths::Maths;
use super::platform::Platform;
use super::programs::Programs;
use crate::components::lazy_block::{LazyBlock, LazyBody};
use crate::components::session::Session;
use crate::components::workspace_map::WorkspaceMap;
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use leptos::prelude::*;
use leptos::wasm_split::wasm_split;

#[component]
pub fn SessionBlock() -> impl IntoView {
    let i18n = use_i18n();
    view! { <LazyBlock id="session" title=move || text(i18n, |l| td_string!(l, session.title)) load=session /> }
}

#[component]
pub fn JoinBlock() -> impl IntoView {
    let i18n = use_i18n();
    view! { <LazyBlock id="join" title=move || text(i18n, |l| td_string!(l, join.title)) load=join /> }
}

#[component]
pub fn PlatformBlock() -> impl IntoView {
    let i18n = use_i18n();
    // The body polls the platform's state only while the block is unfolded.
    let open = RwSignal::new(false);
    view! {
        <LazyBlock
            id="platform"
            title=move || text(i18n, |l| td_string!(l, platform.block_title))
            load=move || platform(open)
            open
        />
    }
}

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
pub fn ProgramsBlock(
    /// The editor's text.
    source: RwSignal<String>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    // The last run stays in the state once it has ended (its cause is shown): only a running one unfolds.
    let running = Signal::derive(move || {
        live.state
            .with(|state| state.program.as_ref().is_some_and(|p| p.running))
    });
    view! {
        <LazyBlock
            id="programs"
            title=move || text(i18n, |l| td_string!(l, program.title))
            load=move || programs(source)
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

#[wasm_split(control_session, fallible, wasm_split_path = ::leptos::wasm_split)]
fn session() -> LazyBody {
    Ok(view! { <Session /> }.into_any())
}

#[wasm_split(control_join, fallible, wasm_split_path = ::leptos::wasm_split)]
fn join() -> LazyBody {
    Ok(view! { <Join /> }.into_any())
}

#[wasm_split(control_platform, fallible, wasm_split_path = ::leptos::wasm_split)]
fn platform(open: RwSignal<bool>) -> LazyBody {
    Ok(view! { <Platform open /> }.into_any())
}

#[wasm_split(control_challenge, fallible, wasm_split_path = ::leptos::wasm_split)]
fn challenge(picked: RwSignal<Option<[f64; 2]>>) -> LazyBody {
    Ok(view! { <Challenge picked /> }.into_any())
}

#[wasm_split(control_programs, fallible, wasm_split_path = ::leptos::wasm_split)]
fn programs(source: RwSignal<String>) -> LazyBody {
    Ok(view! { <Programs source /> }.into_any())
}

#[wasm_split(control_workspace_map, fallible, wasm_split_path = ::leptos::wasm_split)]
fn workspace_map() -> LazyBody {
    Ok(view! { <WorkspaceMap /> }.into_any())
}

#[wasm_split(control_maths, fallible, wasm_split_path = ::leptos::wasm_split)]
fn maths() -> LazyBody {
    Ok(view! { <Maths /> }.into_any())
}
