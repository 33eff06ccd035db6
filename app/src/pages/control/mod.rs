//! Control: move the platform — go to a point, jog an axis, turn one coil, revisit saved positions.

mod coil_steps;
mod go_to;
mod jog;
mod maths;
mod saved;

use crate::components::{picture::PictureBlock, status::StatusBlock};
use crate::i18n::*;
use leptos::prelude::*;
use leptos_meta::Title;

#[component]
pub fn ControlPage() -> impl IntoView {
    let i18n = use_i18n();
    view! {
        <Title text=move || t_string!(i18n, nav.control) />
        <h1>{t!(i18n, nav.control)}</h1>
        <div class="blocks">
            <StatusBlock />
            <PictureBlock />
            <go_to::GoToBlock />
            <jog::JogBlock />
            <coil_steps::CoilStepsBlock />
            <saved::SavedBlock />
            <maths::MathsBlock />
        </div>
    }
}
