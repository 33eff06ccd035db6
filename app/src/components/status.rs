//! The status block, first on every page: cable lengths, the position computed from them, how well the four
//! lengths agree, each coil's colour, and "Save!" to remember the position.

use super::block::Block;
use crate::format::{metres, millimetres};
use crate::i18n::*;
use crate::live::{use_live, Notice};
use crate::text::text;
use crate::wire::{CoilState, CoilStatus, NameRequest, SavedPosition};
use leptos::prelude::*;

/// Above this the four lengths do not meet at one point: a cable is slack, slipped or mis-zeroed.
pub const RESIDUAL_WARNING_MM: f64 = 2.0;

#[component]
pub fn StatusBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let position = move || live.state.with(|state| state.position);
    let residual = move || live.state.with(|state| state.residual_mm);
    let coils = move || live.state.with(|state| state.coils.clone());
    view! {
        <Block id="status" title=move || text(i18n, |l| td_string!(l, status.title))>
            <div class="status-position">
                <span class="label">{text(i18n, |l| td_string!(l, status.position))}</span>
                <output class="value" id="status-position">
                    {move || match position() {
                        Some([x, y, z]) => format!("x {x:.3} · y {y:.3} · z {z:.3} m"),
                        None => t_string!(i18n, status.position_unknown).to_string(),
                    }}
                </output>
            </div>
            <div
                class="status-residual"
                class:warn=move || residual().is_some_and(|r| r > RESIDUAL_WARNING_MM)
            >
                <span class="label">{text(i18n, |l| td_string!(l, status.residual))}</span>
                <output class="value" id="status-residual">
                    {move || residual().map(millimetres).unwrap_or_else(|| "–".into())}
                </output>
                <Show when=move || residual().is_some_and(|r| r > RESIDUAL_WARNING_MM)>
                    <span class="hint">{text(i18n, |l| td_string!(l, status.residual_warning))}</span>
                </Show>
            </div>
            <table class="coil-table">
                <thead>
                    <tr>
                        <th scope="col">{text(i18n, |l| td_string!(l, status.coil))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, status.length))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, status.steps))}</th>
                    </tr>
                </thead>
                <tbody>
                    {move || coils().into_iter().map(|coil| view! { <CoilRow coil /> }).collect_view()}
                </tbody>
            </table>
            <SaveForm />
        </Block>
    }
}

#[component]
fn CoilRow(coil: CoilState) -> impl IntoView {
    let i18n = use_i18n();
    let status = coil.status;
    // In the page's language when the server says it as a code.
    let message = coil.message.clone().map(|english| {
        let said = coil.said.clone();
        move || {
            said.as_ref()
                .map_or_else(|| english.clone(), |said| crate::said::said(i18n.get_locale(), said))
        }
    });
    view! {
        <tr class=format!("coil coil-{}", status_class(status)) data-coil=coil.name.clone()>
            <th scope="row">
                <CoilDot status />
                {coil.name.clone()}
            </th>
            <td class="length">{coil.length.map(metres).unwrap_or_else(|| "–".into())}</td>
            <td class="steps">{format!("{:.0}", coil.steps)}</td>
        </tr>
        {message
            .map(|message| {
                view! {
                    <tr class="coil-message">
                        <td colspan="3">{coil_status_text(i18n, status)} ": " {message}</td>
                    </tr>
                }
            })}
    }
}

/// Green, orange or red, with the word for people who do not see the colour.
#[component]
pub fn CoilDot(status: CoilStatus) -> impl IntoView {
    let i18n = use_i18n();
    view! {
        <span
            class=format!("dot dot-{}", status_class(status))
            role="img"
            aria-label=move || coil_status_text(i18n, status)
            title=move || coil_status_text(i18n, status)
        ></span>
    }
}

pub fn status_class(status: CoilStatus) -> &'static str {
    match status {
        CoilStatus::Zeroed => "zeroed",
        CoilStatus::NotZeroed => "not-zeroed",
        CoilStatus::Error => "error",
    }
}

pub fn coil_status_text(i18n: leptos_i18n::I18nContext<Locale>, status: CoilStatus) -> String {
    match status {
        CoilStatus::Zeroed => t_string!(i18n, coil_status.zeroed),
        CoilStatus::NotZeroed => t_string!(i18n, coil_status.not_zeroed),
        CoilStatus::Error => t_string!(i18n, coil_status.error),
    }
    .to_string()
}

/// "Save!": names the current position and stores it with its cable lengths.
#[component]
fn SaveForm() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let name = RwSignal::new(String::new());
    let save = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        let Some(chosen) = live.typed_name(name, || t_string!(i18n, status.name_needed).to_string()) else {
            return;
        };
        live.send_then(
            "/api/positions/save",
            NameRequest { name: chosen },
            move |live, saved: SavedPosition| {
                name.set(String::new());
                live.refresh_positions();
                live.notice.set(Some(Notice::Done {
                    what: t_string!(i18n, status.saved, name = saved.name).to_string(),
                }));
            },
        );
    };
    view! {
        <form class="save-form" on:submit=save>
            <label for="save-name" class="visually-hidden">
                {text(i18n, |l| td_string!(l, status.save_name))}
            </label>
            <input
                id="save-name"
                type="text"
                autocomplete="off"
                maxlength="40"
                placeholder=move || t_string!(i18n, status.save_name)
                prop:value=move || name.get()
                on:input=move |event| name.set(event_target_value(&event))
            />
            // Saving a position is the teacher's (the server refuses the others).
            <button type="submit" class="primary" id="save-position" disabled=move || !live.may_set_up()>
                {text(i18n, |l| td_string!(l, status.save))}
            </button>
        </form>
    }
}
