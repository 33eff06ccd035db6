//! The first snapshot: the server puts it in the page, the browser reads it back before hydrating.

use crate::wire::Snapshot;

/// Id of the `<script type="application/json">` that carries the snapshot.
pub const SNAPSHOT_ID: &str = "cablebot-snapshot";

/// On the server: what the request's handler provided. In the browser: what the server wrote into the page.
pub fn initial_snapshot() -> Snapshot {
    #[cfg(feature = "ssr")]
    {
        leptos::prelude::use_context::<Snapshot>().unwrap_or_default()
    }
    #[cfg(not(feature = "ssr"))]
    {
        read_from_page().unwrap_or_default()
    }
}

#[cfg(not(feature = "ssr"))]
fn read_from_page() -> Option<Snapshot> {
    #[cfg(feature = "hydrate")]
    {
        let text = web_sys::window()?
            .document()?
            .get_element_by_id(SNAPSHOT_ID)?
            .text_content()?;
        crate::json::parse(&text).ok()
    }
    #[cfg(not(feature = "hydrate"))]
    None
}

/// The snapshot as JSON that is safe inside a `<script>` element.
pub fn snapshot_json(snapshot: &Snapshot) -> String {
    serde_json::to_string(snapshot)
        .unwrap_or_else(|_| "{}".into())
        .replace("</", "<\\/")
}
