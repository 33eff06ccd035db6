//! The app: language, live robot state, navigation bar, the page of the address, the motion bar and the e-stop.

use crate::components::{estop::EmergencyStop, nav::Nav, notices::MotionBar};
use crate::i18n::*;
use crate::live::{initial_snapshot, Live};
use crate::page::Page;
use crate::pages::{control::ControlPage, lazy_pages};
use crate::text::text;
use leptos::either::EitherOf5;
use leptos::prelude::*;
use leptos_meta::{provide_meta_context, Title};

#[component]
pub fn App() -> impl IntoView {
    provide_meta_context();
    Live::provide(initial_snapshot());
    let page = Page::current();
    // Effects run only in the browser: this flag turns true once hydration has taken over the page,
    // which tells a person (and the browser tests) that the buttons are live.
    let (hydrated, set_hydrated) = signal(false);
    Effect::new(move |_| set_hydrated.set(true));

    view! {
        <I18nContextProvider ssr_lang_header_getter=crate::language::request_languages()>
            <Title formatter=|page: String| format!("{page} · cablebot") />
            <Nav current=page />
            <MotionBar />
            <main data-hydrated=move || hydrated.get().to_string()>
                {match page {
                    Page::Control => EitherOf5::A(view! { <ControlPage /> }),
                    // Chunks of their own, fetched before hydration (lazy_pages.rs).
                    Page::Setup => EitherOf5::B(lazy_pages::setup()),
                    Page::Calibration => EitherOf5::C(lazy_pages::calibration()),
                    Page::Platform => EitherOf5::D(lazy_pages::platform()),
                    Page::NotFound => EitherOf5::E(view! { <NotFound /> }),
                }}
            </main>
            <EmergencyStop />
        </I18nContextProvider>
    }
}

#[component]
fn NotFound() -> impl IntoView {
    let i18n = use_i18n();
    #[cfg(feature = "ssr")]
    if let Some(response) = use_context::<leptos_axum::ResponseOptions>() {
        response.set_status(http::StatusCode::NOT_FOUND);
    }
    view! {
        <Title text=move || t_string!(i18n, not_found.title) />
        <h1>{text(i18n, |l| td_string!(l, not_found.title))}</h1>
        <p>{text(i18n, |l| td_string!(l, not_found.help))}</p>
    }
}
