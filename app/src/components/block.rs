//! A titled block of a page that folds and unfolds when its title is tapped.

use leptos::prelude::*;

/// Every page is made of these. The title is a real button, so it works with a thumb, a mouse or a keyboard.
#[component]
pub fn Block(
    /// Shown as the block's heading; also names the block for screen readers.
    title: &'static str,
    children: Children,
) -> impl IntoView {
    let (open, set_open) = signal(true);
    let body_id = format!("block-{}", title.to_lowercase().replace(' ', "-"));
    view! {
        <section class="block" class:folded=move || !open.get()>
            <h2>
                <button
                    class="block-title"
                    aria-expanded=move || open.get().to_string()
                    aria-controls=body_id.clone()
                    on:click=move |_| set_open.update(|open| *open = !*open)
                >
                    <span class="chevron" aria-hidden="true"></span>
                    {title}
                </button>
            </h2>
            <div class="block-body" id=body_id hidden=move || !open.get()>
                {children()}
            </div>
        </section>
    }
}
