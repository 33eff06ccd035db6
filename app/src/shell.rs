//! The HTML document around the app, rendered once per request on the server.

use crate::bundle::BundleFiles;
use crate::live::snapshot::{snapshot_json, SNAPSHOT_ID};
use crate::wire::Snapshot;
use crate::App;
use leptos::prelude::*;
use leptos_meta::MetaTags;

/// The whole page: head with the stylesheet, the bundle's loader and the first snapshot, body with the app.
pub fn shell(options: LeptosOptions) -> impl IntoView {
    let snapshot = snapshot_json(&use_context::<Snapshot>().unwrap_or_default());
    let files = BundleFiles::get(&options);
    let nonce = leptos::nonce::use_nonce();
    let texts = crate::texts::url(crate::language::request_locale());
    view! {
        <!DOCTYPE html>
        <html>
            <head>
                <meta charset="utf-8" />
                <meta name="viewport" content="width=device-width, initial-scale=1" />
                <meta name="theme-color" content="#1d3557" />
                <link rel="icon" href="/favicon.svg" type="image/svg+xml" />
                // The frame that keeps STOP on screen travels with the page: it must work when nothing else has arrived.
                <style>{include_str!("bundle/frame.css")}</style>
                <link rel="stylesheet" href=files.css.clone() />
                // Both files start downloading with the HTML, before the loader runs.
                <link rel="modulepreload" href=files.js.clone() />
                // The chunks' loader, which the main script imports: asked for at once, not after the script.
                {files.split.clone().map(|split| view! { <link rel="modulepreload" href=split /> })}
                <link rel="preload" href=files.wasm.clone() r#as="fetch" r#type="application/wasm" crossorigin="" />
                // The page's language's texts (`crate::texts`), which the program reads before it hydrates.
                <link rel="preload" href=texts r#as="fetch" r#type="application/json" crossorigin="" />
                <AutoReload options=options.clone() />
                <script type="module" nonce=nonce>
                    {files.loader()}
                </script>
                <MetaTags />
                // In the head: the body must hold only what the app hydrates.
                <script type="application/json" id=SNAPSHOT_ID inner_html=snapshot></script>
            </head>
            <body>
                <App />
            </body>
        </html>
    }
}
