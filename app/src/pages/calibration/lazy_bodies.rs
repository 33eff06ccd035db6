//! The four self-calibration steps, each folded at first and fetched as a WASM chunk of its own when first
//! unfolded (docs/PERFORMANCE.md, "The page a phone gets"): most visits to this page only save the zeros. The
//! poses step unfolds itself while its "go and record" runs.
// The `wasm_split` attribute declares each chunk's import and export (`unsafe extern "C"`, generated; sound by
// its contract: one crate, one ABI).
#![allow(unsafe_code)]

use super::apply::Apply;
use super::fit::Fit;
use super::poses::Poses;
use super::priors::Priors;
use super::state::{use_selfcal, Run};
use crate::components::lazy_block::{LazyBlock, LazyBody};
use crate::i18n::*;
use crate::text::text;
use leptos::prelude::*;
use leptos::wasm_split::wasm_split;

#[component]
pub fn PosesBlock() -> impl IntoView {
    let i18n = use_i18n();
    let selfcal = use_selfcal();
    let running = Signal::derive(move || selfcal.run.with(Run::busy));
    view! {
        <LazyBlock
            id="selfcal-poses"
            title=move || text(i18n, |l| td_string!(l, selfcal.poses_title))
            load=poses
            open_when=running
        />
    }
}

#[component]
pub fn PriorsBlock() -> impl IntoView {
    let i18n = use_i18n();
    view! { <LazyBlock id="selfcal-priors" title=move || text(i18n, |l| td_string!(l, selfcal.priors_title)) load=priors /> }
}

#[component]
pub fn FitBlock() -> impl IntoView {
    let i18n = use_i18n();
    view! { <LazyBlock id="selfcal-fit" title=move || text(i18n, |l| td_string!(l, selfcal.fit_title)) load=fit /> }
}

#[component]
pub fn ApplyBlock() -> impl IntoView {
    let i18n = use_i18n();
    view! { <LazyBlock id="selfcal-apply" title=move || text(i18n, |l| td_string!(l, selfcal.apply_title)) load=apply /> }
}

#[wasm_split(calibration_poses, fallible, wasm_split_path = ::leptos::wasm_split)]
fn poses() -> LazyBody {
    Ok(view! { <Poses /> }.into_any())
}

#[wasm_split(calibration_priors, fallible, wasm_split_path = ::leptos::wasm_split)]
fn priors() -> LazyBody {
    Ok(view! { <Priors /> }.into_any())
}

#[wasm_split(calibration_fit, fallible, wasm_split_path = ::leptos::wasm_split)]
fn fit() -> LazyBody {
    Ok(view! { <Fit /> }.into_any())
}

#[wasm_split(calibration_apply, fallible, wasm_split_path = ::leptos::wasm_split)]
fn apply() -> LazyBody {
    Ok(view! { <Apply /> }.into_any())
}
