//! A titled block of a page that folds and unfolds when its title is tapped; the browser remembers which.

use leptos::prelude::*;

/// Every page is made of these. The title is a real button, so it works with a thumb, a mouse or a keyboard.
#[component]
pub fn Block<T, V, C>(
    /// Names the block in the page (`block-<id>`) and in the browser's memory of folded blocks.
    id: &'static str,
    /// The heading, in the current language.
    title: T,
    /// Whether it is unfolded, for a block whose work can wait while nobody looks (e.g. a poll).
    #[prop(optional)]
    open: Option<RwSignal<bool>>,
    // Typed, not `Children`: in the browser an erased view would compile the whole body once more.
    children: TypedChildren<C>,
) -> impl IntoView
where
    T: Fn() -> V + Send + 'static,
    V: IntoView + 'static,
    C: IntoView + 'static,
{
    // The server erases every view type anyway (`--cfg erase_components` in .cargo/config.toml).
    let children = children.into_inner();
    let open = open.unwrap_or_else(|| RwSignal::new(true));
    let body_id = format!("block-{id}-body");
    // The server renders every block open; the browser then folds those the person folded last time.
    Effect::new(move |_| {
        if remembered_folded(id) {
            open.set(false);
        }
    });
    let toggle = move |_| {
        open.update(|open| *open = !*open);
        remember_folded(id, !open.get_untracked());
    };
    view! {
        <section class="block" id=format!("block-{id}") class:folded=move || !open.get()>
            <h2>
                <button
                    class="block-title"
                    aria-expanded=move || open.get().to_string()
                    aria-controls=body_id.clone()
                    on:click=toggle
                >
                    <span class="chevron" aria-hidden="true"></span>
                    {title()}
                </button>
            </h2>
            <div class="block-body" id=body_id hidden=move || !open.get()>
                {children()}
            </div>
        </section>
    }
}

fn storage_key(id: &str) -> String {
    format!("cablebot.folded.{id}")
}

fn remembered_folded(id: &str) -> bool {
    remembered(id) == Some(true)
}

fn remember_folded(id: &str, folded: bool) {
    remember(id, folded.then_some(true));
}

/// What the browser remembers of a block: folded (`Some(true)`), unfolded (`Some(false)`), or nothing.
pub(crate) fn remembered(id: &str) -> Option<bool> {
    #[cfg(feature = "hydrate")]
    {
        let storage = web_sys::window().and_then(|window| window.local_storage().ok().flatten());
        match storage
            .and_then(|s| s.get_item(&storage_key(id)).ok().flatten())
            .as_deref()
        {
            Some("1") => Some(true),
            Some("0") => Some(false),
            _ => None,
        }
    }
    #[cfg(not(feature = "hydrate"))]
    {
        let _ = storage_key(id);
        None
    }
}

/// Remembers a block's fold (`None` forgets it: the block's default again).
pub(crate) fn remember(id: &str, folded: Option<bool>) {
    #[cfg(feature = "hydrate")]
    if let Some(storage) = web_sys::window().and_then(|window| window.local_storage().ok().flatten()) {
        // Private browsing may refuse to store; folding still works, it is just not remembered.
        let _ = match folded {
            Some(folded) => storage.set_item(&storage_key(id), if folded { "1" } else { "0" }),
            None => storage.remove_item(&storage_key(id)),
        };
    }
    #[cfg(not(feature = "hydrate"))]
    let _ = (id, folded);
}
