//! Setup: where the coils stand.

use crate::components::block::Block;
use leptos::prelude::*;
use leptos_meta::Title;

#[component]
pub fn SetupPage() -> impl IntoView {
    view! {
        <Title text="Setup" />
        <h1>"Setup"</h1>
        <Block title="Status">
            <p>"Cable lengths and the platform position computed from them will appear here."</p>
        </Block>
        <Block title="Coil positions">
            <p>"Measure the distances between the coils with a tape; the coil coordinates follow."</p>
        </Block>
    }
}
