//! The app: navigation bar and the three routes.

use crate::components::nav::Nav;
use crate::pages::{calibration::CalibrationPage, control::ControlPage, setup::SetupPage};
use leptos::prelude::*;
use leptos_meta::{provide_meta_context, Stylesheet, Title};
use leptos_router::components::{Route, Router, Routes};
use leptos_router::StaticSegment;

#[component]
pub fn App() -> impl IntoView {
    provide_meta_context();
    // Effects run only in the browser: this flag turns true once hydration has taken over the page,
    // which tells a person (and the browser tests) that the buttons are live.
    let (hydrated, set_hydrated) = signal(false);
    Effect::new(move |_| set_hydrated.set(true));

    view! {
        <Stylesheet id="leptos" href="/pkg/cablebot.css" />
        <Title formatter=|page: String| format!("{page} · cablebot") />
        <Router>
            <Nav />
            <main data-hydrated=move || hydrated.get().to_string()>
                <Routes fallback=|| view! { <NotFound /> }>
                    <Route path=StaticSegment("") view=ControlPage />
                    <Route path=StaticSegment("setup") view=SetupPage />
                    <Route path=StaticSegment("calibration") view=CalibrationPage />
                </Routes>
            </main>
        </Router>
    }
}

#[component]
fn NotFound() -> impl IntoView {
    #[cfg(feature = "ssr")]
    if let Some(response) = use_context::<leptos_axum::ResponseOptions>() {
        response.set_status(http::StatusCode::NOT_FOUND);
    }
    view! {
        <Title text="Not found" />
        <h1>"Page not found"</h1>
        <p>"Use the links above to reach Control, Setup or Calibration."</p>
    }
}
