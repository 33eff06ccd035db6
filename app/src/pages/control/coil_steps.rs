//! Wind or unwind one coil by a half-turn of its drum: the cable changes by π·r (≈ 6 cm with the default
//! 2 cm drum), the others stay — the platform tilts toward the shortened cable.

use crate::components::block::Block;
use crate::components::session::LockNote;
use crate::components::status::CoilDot;
use crate::format::metres;
use crate::i18n::*;
use crate::live::{use_live, ControlKind};
use crate::text::text;
use crate::wire::CoilStepRequest;
use leptos::prelude::*;
use std::f64::consts::PI;

#[component]
pub fn CoilStepsBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let step = move |coil: String, turns: f64| live.send("/api/coil/step", CoilStepRequest { coil, turns });
    let locked = move || live.lock(ControlKind::Coils).is_some();
    // Only names and colours: the state comes 50 times a second during a challenge, and a button rebuilt
    // between a finger's down and up never gets the click.
    let coils = Memo::new(move |_| {
        live.state.with(|state| {
            state
                .coils
                .iter()
                .map(|c| (c.name.clone(), c.status))
                .collect::<Vec<_>>()
        })
    });
    let rows = move || {
        let winches = live.robot.with(|info| info.robot.winches.clone());
        coils.with(|coils| {
            coils
                .iter()
                .enumerate()
                .map(|(i, (name, status))| {
                    let half_turn = winches.get(i).map(|w| PI * w.drum_radius_m).unwrap_or_default();
                    let (wind, unwind) = (name.clone(), name.clone());
                    view! {
                        <li class="coil-step" data-coil=name.clone()>
                            <span class="name">
                                <CoilDot status=*status />
                                {name.clone()}
                            </span>
                            <button
                                type="button"
                                class="wind"
                                disabled=locked
                                on:click=move |_| step(wind.clone(), 0.5)
                            >
                                {text(i18n, |l| td_string!(l, coils.wind_half))}
                            </button>
                            <button
                                type="button"
                                class="unwind"
                                disabled=locked
                                on:click=move |_| step(unwind.clone(), -0.5)
                            >
                                {text(i18n, |l| td_string!(l, coils.unwind_half))}
                            </button>
                            <span class="hint">{format!("± {}", metres(half_turn))}</span>
                        </li>
                    }
                })
                .collect_view()
        })
    };
    view! {
        <Block id="coils" title=move || text(i18n, |l| td_string!(l, coils.title))>
            <LockNote kind=ControlKind::Coils />
            <ul class="coil-steps" hidden=move || live.hidden_by_challenge(ControlKind::Coils)>
                {rows}
            </ul>
        </Block>
    }
}
