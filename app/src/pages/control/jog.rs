//! Jog: nudge the platform along one axis by a chosen step (1, 5 or 10 cm), or hold a button to move while
//! it is held (hold-to-jog).

use super::hold::Hold;
use crate::components::block::Block;
use crate::components::move_curves_owner::CurvesOwner;
use crate::components::move_curves_slot::MoveCurvesSlot;
use crate::components::session::LockNote;
use crate::i18n::*;
use crate::live::{use_live, ControlKind};
use crate::text::text;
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
    let hold_mode = RwSignal::new(false);
    let hold = Hold::new(live);
    let locked = move || live.lock(ControlKind::Cartesian).is_some();
    // The button pointed at or focused: its step's plots before it is pressed; none once pressed. As a number,
    // 0 for none, else 1 + 2·axis + (1 if plus): a signal type the page has already (`step_cm`'s), not one more
    // in the first download.
    let pointed = RwSignal::new(0u32);
    let curves_preview = Signal::derive(move || {
        let k = pointed.get().checked_sub(1).filter(|_| !hold_mode.get())?;
        let from = live.position()?;
        let mut to = from;
        let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
        to[(k / 2) as usize] += sign * f64::from(step_cm.get()) / 100.0;
        Some((from, to))
    });
    let button = move |axis: &'static str, sign: f64| {
        let label = format!("{}{}", if sign > 0.0 { "+" } else { "−" }, axis.to_uppercase());
        let direction = if sign > 0.0 { 1 } else { -1 };
        let press = move || {
            if hold_mode.get_untracked() {
                hold.press(axis, direction)
            }
        };
        let release = move || hold.release();
        let index = u32::from(axis == "y") + 2 * u32::from(axis == "z");
        let point = move || pointed.set(1 + 2 * index + u32::from(sign > 0.0));
        let unpoint = move || pointed.set(0);
        view! {
            <button
                type="button"
                class="jog"
                class:held=move || hold.held.get() == Some((axis, direction))
                id=format!("jog-{}{axis}", if sign > 0.0 { "plus-" } else { "minus-" })
                disabled=locked
                on:click=move |_| {
                    unpoint();
                    if !hold_mode.get_untracked() {
                        jog(axis, sign)
                    }
                }
                on:pointerenter=move |_| point()
                on:focus=move |_| point()
                on:blur=move |_| unpoint()
                on:pointerdown=move |event| {
                    if hold_mode.get_untracked() {
                        // No text selection, no scrolling, no long-press menu while the finger holds it.
                        event.prevent_default();
                        keep_pointer(&event);
                        press()
                    }
                }
                on:pointerup=move |_| release()
                on:pointercancel=move |_| release()
                on:pointerleave=move |_| {
                    unpoint();
                    release()
                }
                on:contextmenu=move |event| {
                    if hold_mode.get_untracked() {
                        event.prevent_default()
                    }
                }
                on:keydown=move |event| {
                    if !event.repeat() && (event.key() == " " || event.key() == "Enter") && hold_mode.get_untracked() {
                        event.prevent_default();
                        press()
                    }
                }
                on:keyup=move |_| release()
            >
                {label}
            </button>
        }
    };
    view! {
        <Block id="jog" title=move || text(i18n, |l| td_string!(l, jog.title))>
            <LockNote kind=ControlKind::Cartesian />
            <div class="controls" hidden=move || live.hidden_by_challenge(ControlKind::Cartesian)>
                <label class="check">
                    <input
                        type="checkbox"
                        id="jog-hold"
                        prop:checked=move || hold_mode.get()
                        on:change=move |event| {
                            hold.release();
                            hold_mode.set(event_target_checked(&event));
                        }
                    />
                    {text(i18n, |l| td_string!(l, hold.toggle))}
                </label>
                <fieldset class="segmented" hidden=move || hold_mode.get()>
                    <legend>{text(i18n, |l| td_string!(l, jog.step))}</legend>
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
                <Show when=move || hold_mode.get()>
                    <p class="hint">{text(i18n, |l| td_string!(l, hold.hint))}</p>
                </Show>
                <div class="jog-pad" class:hold=move || hold_mode.get()>
                    {button("x", -1.0)}
                    {button("x", 1.0)}
                    {button("y", -1.0)}
                    {button("y", 1.0)}
                    {button("z", -1.0)}
                    {button("z", 1.0)}
                </div>
                <MoveCurvesSlot owner=CurvesOwner::Jog preview=curves_preview />
            </div>
        </Block>
    }
}

/// The held button keeps the pointer until it is lifted: the page may shift under a still finger or mouse (the
/// motion bar grows when the move starts), and that must not read as letting go.
fn keep_pointer(event: &leptos::ev::PointerEvent) {
    #[cfg(feature = "hydrate")]
    {
        use wasm_bindgen::JsCast;
        if let Some(element) = event
            .current_target()
            .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
        {
            let _ = element.set_pointer_capture(event.pointer_id());
        }
    }
    #[cfg(not(feature = "hydrate"))]
    let _ = event;
}
