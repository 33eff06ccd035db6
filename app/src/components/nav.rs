//! The navigation bar at the top of every page.

use leptos::prelude::*;
use leptos_router::components::A;

/// Links to the three pages; the current one is marked with `aria-current="page"` by the router.
#[component]
pub fn Nav() -> impl IntoView {
    view! {
        <header class="topbar">
            <a class="brand" href="/" aria-label="cablebot home">
                "cablebot"
            </a>
            <nav aria-label="Pages">
                <A href="/" exact=true>
                    "Control"
                </A>
                <A href="/setup">"Setup"</A>
                <A href="/calibration">"Calibration"</A>
            </nav>
        </header>
    }
}
