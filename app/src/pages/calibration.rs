//! Calibration: zero each coil at its cable mark.

use crate::components::block::Block;
use leptos::prelude::*;
use leptos_meta::Title;

#[component]
pub fn CalibrationPage() -> impl IntoView {
    view! {
        <Title text="Calibration" />
        <h1>"Calibration"</h1>
        <Block title="Status">
            <p>"Cable lengths and the platform position computed from them will appear here."</p>
        </Block>
        <Block title="Coils">
            <p>"Wind or unwind each coil until its cable mark (1.00 m) reaches the exit, then save the zero."</p>
        </Block>
    }
}
