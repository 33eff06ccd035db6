//! The drum radius: what half a turn pays out with the configured drums ("½ turn = 3.5 cm"), editable.

use crate::components::block::Block;
use crate::components::decimal_input::DecimalInput;
use crate::format::parse_number;
use crate::i18n::*;
use crate::live::use_live;
use crate::text::{text, text_with, ErrorLine};
use leptos::prelude::*;

/// The radius the form accepts, millimetres (the server refuses the same outside it).
const MIN_MM: f64 = 2.0;
const MAX_MM: f64 = 200.0;

/// Cable paid out by half a drum turn, centimetres: half the circumference, π·r.
fn half_turn_cm(radius_m: f64) -> String {
    format!("{:.2}", std::f64::consts::PI * radius_m * 100.0)
}

#[component]
pub fn DrumBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let configured = move || {
        live.robot
            .with(|info| info.robot.winches.first().map(|w| w.drum_radius_m))
    };
    let typed = RwSignal::new(String::new());
    // The form shows the server's radius, and follows it when it changes (a save here or on another phone).
    Effect::new(move |_| {
        if let Some(radius) = configured() {
            typed.set(format!("{:.2}", radius * 1000.0));
        }
    });
    let error = RwSignal::new(None::<String>);
    let typed_m = move || {
        typed
            .with(|text| parse_number(text))
            .filter(|mm| (MIN_MM..=MAX_MM).contains(mm))
            .map(|mm| mm / 1000.0)
    };
    let save = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        let Some(radius) = typed_m() else {
            error.set(Some(t_string!(i18n, drum.not_a_radius).to_string()));
            return;
        };
        error.set(None);
        live.send_then(
            "/api/robot/drum",
            crate::wire::DrumRequest { drum_radius_m: radius },
            move |live, info: crate::wire::RobotInfo| {
                live.robot.set(info);
                let what = t_string!(i18n, drum.saved, cm = half_turn_cm(radius)).to_string();
                live.notice.set(Some(crate::live::Notice::Done { what }));
            },
        );
    };
    let configured_text = text_with(move || {
        configured()
            .map(|r| t_string!(i18n, drum.half_turn, cm = half_turn_cm(r)).to_string())
            .unwrap_or_default()
    });
    let typed_text = text_with(move || match typed_m() {
        Some(r) if Some(r) != configured().map(|c| (c * 1e5).round() / 1e5) => t_string!(
            i18n,
            drum.half_turn_typed,
            mm = format!("{:.2}", r * 1000.0),
            cm = half_turn_cm(r)
        )
        .to_string(),
        _ => String::new(),
    });
    view! {
        <Block id="drum" title=move || text(i18n, |l| td_string!(l, drum.title))>
            <p class="help">{text(i18n, |l| td_string!(l, drum.help))}</p>
            <p class="half-turn" id="drum-half-turn"><strong>{configured_text}</strong></p>
            <form class="inline-form" on:submit=save novalidate>
                <label for="drum-radius">{text(i18n, |l| td_string!(l, drum.radius))}</label>
                <DecimalInput value={typed} {..} id="drum-radius" />
                <button type="submit" class="primary" id="drum-save" disabled=move || !live.may_set_up()>
                    {text(i18n, |l| td_string!(l, drum.save))}
                </button>
            </form>
            <p class="half-turn-typed" id="drum-half-turn-typed" aria-live="polite">{typed_text}</p>
            <ErrorLine error />
        </Block>
    }
}
