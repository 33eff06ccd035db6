//! The navigation bar at the top of every page, with the language switch.

use crate::i18n::*;
use crate::page::Page;
use crate::text::text;
use leptos::prelude::*;

/// Links to the three pages (the current one gets `aria-current="page"`) and the French/English switch.
#[component]
pub fn Nav(current: Page) -> impl IntoView {
    let i18n = use_i18n();
    let here = move |page: Page| (page == current).then_some("page");
    let other = move || match i18n.get_locale() {
        Locale::en => Locale::fr,
        Locale::fr => Locale::en,
    };
    // The other language's texts come when someone first switches (`crate::texts`); if they cannot, the page
    // stays in its language and says so under the bar.
    let switch_failed = RwSignal::new(false);
    let code = move || match other() {
        Locale::en => "EN",
        Locale::fr => "FR",
    };
    view! {
        <header class="topbar">
            <a class="brand" href="/" aria-label="cablebot">
                "cablebot"
            </a>
            <nav aria-label=move || t_string!(i18n, nav.label)>
                <a href="/" aria-current=here(Page::Control)>
                    {text(i18n, |l| td_string!(l, nav.control))}
                </a>
                <a href="/setup" aria-current=here(Page::Setup)>
                    {text(i18n, |l| td_string!(l, nav.setup))}
                </a>
                <a href="/calibration" aria-current=here(Page::Calibration)>
                    {text(i18n, |l| td_string!(l, nav.calibration))}
                </a>
            </nav>
            <super::session::RoleBadge />
            <button
                class="language"
                lang=move || other().as_str()
                // The name starts with the visible letters, so "click FR" works for a voice user too.
                aria-label=move || format!("{} · {}", code(), t_string!(i18n, nav.switch_language))
                on:click=move |_| switch(i18n, other(), switch_failed)
            >
                {code}
            </button>
            {move || {
                switch_failed
                    .get()
                    .then(|| view! { <p class="refused switch-failed" role="alert">{t_string!(i18n, nav.switch_failed)}</p> })
            }}
        </header>
    }
}

/// Shows the page in `chosen`, its texts fetched first if this page has not had them yet.
fn switch(i18n: leptos_i18n::I18nContext<Locale>, chosen: Locale, failed: RwSignal<bool>) {
    let apply = move || {
        failed.set(false);
        i18n.set_locale(chosen);
        crate::language::remember(chosen);
    };
    #[cfg(feature = "hydrate")]
    {
        if crate::texts::loaded(chosen) {
            apply();
        } else {
            leptos::task::spawn_local(async move {
                match crate::texts::load(chosen).await {
                    Ok(()) => apply(),
                    Err(error) => {
                        leptos::logging::warn!("the {chosen:?} texts: {error}");
                        failed.set(true);
                    }
                }
            });
        }
    }
    #[cfg(not(feature = "hydrate"))]
    apply();
}
