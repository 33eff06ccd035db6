//! Translated text that follows the language switch, with one view type for every fixed string: each `t!`
//! is a closure of its own type, and every type compiles its own rendering code into the WASM bundle.

use crate::i18n::*;
use leptos::prelude::*;

/// Picks a fixed text for a language, e.g. `|l| td_string!(l, selfcal.fit)`.
pub type Pick = fn(Locale) -> &'static str;

/// The text `pick` chooses for the current language, e.g. `text(i18n, |l| td_string!(l, selfcal.fit))`.
pub fn text(i18n: leptos_i18n::I18nContext<Locale>, pick: Pick) -> impl IntoView + Clone {
    move || pick(i18n.get_locale())
}

/// Text with numbers in it, e.g. `text_with(move || t_string!(i18n, selfcal.pose, number = k).to_string())`:
/// a signal, so that these too share one view type.
pub fn text_with(make: impl Fn() -> String + Send + Sync + 'static) -> Signal<String> {
    Signal::derive(make)
}

/// What is wrong with a form, under it (nothing while `error` is `None`).
#[component]
pub fn ErrorLine(error: RwSignal<Option<String>>) -> impl IntoView {
    move || error.get().map(|e| view! { <p class="refused form-error">{e}</p> })
}

/// What the server refused or what failed, said in the page's language under what caused it, as an alert
/// (nothing while `error` is `None`).
#[component]
pub fn SaidErrorLine(
    error: RwSignal<Option<crate::wire::Said>>,
    #[prop(optional)] id: Option<&'static str>,
) -> impl IntoView {
    let i18n = use_i18n();
    move || {
        error.get().map(|said| {
            view! {
                <p class="refused form-error" id=id role="alert">
                    {move || crate::said::said(i18n.get_locale(), &said)}
                </p>
            }
        })
    }
}
