//! A text field for a decimal number, as every form of the app has them.

use leptos::prelude::*;

/// A phone shows its number keyboard for it. The text stays as typed ("1." or "-" halfway through typing is not
/// rewritten); the form parses it where it is used and names the field if it is not a number. Give it its `id`,
/// `name` or ARIA attributes after `{..}`: `<DecimalInput value {..} id="goto-x" />`.
#[component]
pub fn DecimalInput(
    /// The text as typed.
    value: RwSignal<String>,
) -> impl IntoView {
    view! {
        <input
            type="text"
            inputmode="decimal"
            autocomplete="off"
            prop:value=move || value.get()
            on:input=move |event| value.set(event_target_value(&event))
        />
    }
}
