//! Control: move the platform.

use crate::components::block::Block;
use leptos::prelude::*;
use leptos_meta::Title;

#[component]
pub fn ControlPage() -> impl IntoView {
    view! {
        <Title text="Control" />
        <h1>"Control"</h1>
        <Block title="Status">
            <p>"Cable lengths and the platform position computed from them will appear here."</p>
        </Block>
        <Block title="Go to">
            <p>"Type a target point; its cable lengths and motor steps are computed as you type."</p>
        </Block>
    }
}
