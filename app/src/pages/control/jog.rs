//! Jog: nudge the platform along one axis by a chosen step (1, 5 or 10 cm).

use crate::components::block::Block;
use crate::i18n::*;
use crate::live::use_live;
use crate::wire::JogRequest;
use leptos::prelude::*;

/// Step sizes offered, centimetres; the middle one is the default.
const STEPS_CM: [u32; 3] = [1, 5, 10];

#[component]
pub fn JogBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let step_cm = RwSignal::new(5u32);
    let jog = move |axis: &'static str, sign: f64| {
        let delta = sign * f64::from(step_cm.get_untracked()) / 100.0;
        live.send(
            "/api/jog",
            JogRequest {
                axis: axis.into(),
                delta,
            },
        );
    };
    let button = move |axis: &'static str, sign: f64| {
        let label = format!("{}{}", if sign > 0.0 { "+" } else { "−" }, axis.to_uppercase());
        view! {
            <button
                type="button"
                class="jog"
                id=format!("jog-{}{axis}", if sign > 0.0 { "plus-" } else { "minus-" })
                on:click=move |_| jog(axis, sign)
            >
                {label}
            </button>
        }
    };
    view! {
        <Block id="jog" title=move || t!(i18n, jog.title)>
            <fieldset class="segmented">
                <legend>{t!(i18n, jog.step)}</legend>
                {STEPS_CM
                    .into_iter()
                    .map(|cm| {
                        view! {
                            <label class:selected=move || step_cm.get() == cm>
                                <input
                                    type="radio"
                                    name="jog-step"
                                    value=cm.to_string()
                                    prop:checked=move || step_cm.get() == cm
                                    on:change=move |_| step_cm.set(cm)
                                />
                                {format!("{cm} cm")}
                            </label>
                        }
                    })
                    .collect_view()}
            </fieldset>
            <div class="jog-pad">
                {button("x", -1.0)}
                {button("x", 1.0)}
                {button("y", -1.0)}
                {button("y", 1.0)}
                {button("z", -1.0)}
                {button("z", 1.0)}
            </div>
        </Block>
    }
}
