//! Wind or unwind one coil by a half-turn of its drum: the cable changes by π·r (≈ 6 cm with the default
//! 2 cm drum), the others stay — the platform tilts toward the shortened cable.

use crate::components::block::Block;
use crate::components::status::CoilDot;
use crate::format::metres;
use crate::i18n::*;
use crate::live::use_live;
use crate::wire::CoilStepRequest;
use leptos::prelude::*;
use std::f64::consts::PI;

#[component]
pub fn CoilStepsBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let step = move |coil: String, turns: f64| live.send("/api/coil/step", CoilStepRequest { coil, turns });
    let rows = move || {
        let winches = live.robot.with(|info| info.robot.winches.clone());
        live.state.with(|state| {
            state
                .coils
                .iter()
                .enumerate()
                .map(|(i, coil)| {
                    let half_turn = winches.get(i).map(|w| PI * w.drum_radius_m).unwrap_or_default();
                    let (wind, unwind) = (coil.name.clone(), coil.name.clone());
                    view! {
                        <li class="coil-step" data-coil=coil.name.clone()>
                            <span class="name">
                                <CoilDot status=coil.status />
                                {coil.name.clone()}
                            </span>
                            <button type="button" class="wind" on:click=move |_| step(wind.clone(), 0.5)>
                                {t!(i18n, coils.wind_half)}
                            </button>
                            <button type="button" class="unwind" on:click=move |_| step(unwind.clone(), -0.5)>
                                {t!(i18n, coils.unwind_half)}
                            </button>
                            <span class="hint">{format!("± {}", metres(half_turn))}</span>
                        </li>
                    }
                })
                .collect_view()
        })
    };
    view! {
        <Block id="coils" title=move || t!(i18n, coils.title)>
            <ul class="coil-steps">{rows}</ul>
        </Block>
    }
}
