//! Control: move the platform — go to a point, jog an axis (or hold to move), turn one coil, revisit saved
//! positions, run programs (written as steps or as text) — and the classroom: who drives, the phone on the platform, the Pythagoras challenge,
//! the workspace map.

mod challenge;
mod chronogram;
mod coil_steps;
mod go_to;
mod hold;
mod jog;
mod join;
mod lazy_bodies;
mod maths;
mod platform;
mod platform_designate;
mod platform_plot;
mod program_dry_run;
mod program_help;
mod program_library;
pub(crate) mod programs;
mod saved;
mod step_editor;

use crate::components::{picture::PictureBlock, status::StatusBlock};
use crate::i18n::*;
use crate::text::text;
use lazy_bodies::{
    ChallengeBlock, JoinBlock, MathsBlock, PlatformBlock, ProgramsBlock, SessionBlock, WorkspaceMapBlock,
};
use leptos::prelude::*;
use leptos_meta::Title;

#[component]
pub fn ControlPage() -> impl IntoView {
    let i18n = use_i18n();
    // A tap on the picture's top view, for the challenge's target.
    let picked = RwSignal::new(None::<[f64; 2]>);
    let on_top_click = Callback::new(move |point: [f64; 2]| picked.set(Some(point)));
    // The Programs editor's text (the picture draws its dry run), kept while the block is folded.
    let program = RwSignal::new(
        cablebot_shared::reactive::examples::EXAMPLES[0]
            .source(crate::program_said::lang(i18n.get_locale_untracked()))
            .to_string(),
    );
    view! {
        <Title text=move || t_string!(i18n, nav.control) />
        <h1>{text(i18n, |l| td_string!(l, nav.control))}</h1>
        <div class="blocks">
            // The seed's controls first, in the seed's order; the classroom's blocks after them.
            <StatusBlock />
            <go_to::GoToBlock />
            <jog::JogBlock />
            <coil_steps::CoilStepsBlock />
            <saved::SavedBlock />
            <PictureBlock on_top_click />
            // Folded at first, their code fetched when first unfolded (lazy_bodies.rs).
            <SessionBlock />
            <JoinBlock />
            <PlatformBlock />
            <ChallengeBlock picked />
            <ProgramsBlock source=program />
            <WorkspaceMapBlock />
            <MathsBlock />
        </div>
    }
}
