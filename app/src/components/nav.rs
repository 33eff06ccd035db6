//! The navigation bar at the top of every page, with the language switch.

use crate::i18n::*;
use leptos::prelude::*;
use leptos_router::components::A;

/// Links to the three pages (the current one gets `aria-current="page"`) and the French/English switch.
#[component]
pub fn Nav() -> impl IntoView {
    let i18n = use_i18n();
    let other = move || match i18n.get_locale() {
        Locale::en => Locale::fr,
        Locale::fr => Locale::en,
    };
    view! {
        <header class="topbar">
            <a class="brand" href="/" aria-label="cablebot">
                "cablebot"
            </a>
            <nav aria-label=move || t_string!(i18n, nav.label)>
                <A href="/" exact=true>
                    {t!(i18n, nav.control)}
                </A>
                <A href="/setup">{t!(i18n, nav.setup)}</A>
                <A href="/calibration">{t!(i18n, nav.calibration)}</A>
            </nav>
            <super::session::RoleBadge />
            <button
                class="language"
                lang=move || other().as_str()
                aria-label=move || t_string!(i18n, nav.switch_language)
                on:click=move |_| i18n.set_locale(other())
            >
                {move || match other() {
                    Locale::en => "EN",
                    Locale::fr => "FR",
                }}
            </button>
        </header>
    }
}
