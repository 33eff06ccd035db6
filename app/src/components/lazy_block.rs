//! A block whose code is not in the page's first download: it starts folded, and the first time it is unfolded
//! its body's code arrives as a WASM chunk of its own (`cargo leptos build --split`). Most visits never open
//! the classroom's blocks, so a phone on the classroom Wi-Fi does not wait for them.
//!
//! A body is a function under leptos' `wasm_split` attribute with `fallible` (a chunk that cannot be fetched is
//! an `Err`, not a crash of the page: leptos' own `#[lazy]` panics, which aborts the whole WASM), and the block
//! shows that error with a retry button. The bodies of a page sit in one file of their own (`lazy_bodies.rs`).

use crate::components::block::{remember, remembered};
use crate::i18n::*;
use crate::text::text;
use leptos::either::Either;
use leptos::prelude::*;
use std::future::Future;

/// A body's chunk could not be fetched (offline, a server upgraded since the page loaded).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChunkMissing;

impl From<leptos::wasm_split::SplitLoaderError> for ChunkMissing {
    fn from(_: leptos::wasm_split::SplitLoaderError) -> Self {
        ChunkMissing
    }
}

/// What a lazy body returns.
pub type LazyBody = Result<AnyView, ChunkMissing>;

/// A folded-at-first block with a lazily fetched body. `open_when` unfolds it on its own (something of it runs:
/// a sequence, a challenge), once the page is live.
#[component]
pub fn LazyBlock<T, V, L, F>(
    /// Names the block in the page (`block-<id>`) and in the browser's memory of folded blocks.
    id: &'static str,
    /// The heading, in the current language.
    title: T,
    /// Fetches the body's chunk (the first time) and builds the body.
    load: L,
    /// Unfolds the block while true.
    #[prop(optional, into)]
    open_when: Option<Signal<bool>>,
) -> impl IntoView
where
    T: Fn() -> V + Send + 'static,
    V: IntoView + 'static,
    L: Fn() -> F + Clone + Send + Sync + 'static,
    F: Future<Output = LazyBody> + Send + 'static,
{
    let i18n = use_i18n();
    let open = RwSignal::new(false);
    // Once opened the body stays built (folding only hides it), so its state survives a fold.
    let built = RwSignal::new(false);
    // Bumped by the retry button: a new attempt at the chunk.
    let attempt = RwSignal::new(0_u32);
    let body_id = format!("block-{id}-body");
    // The server renders the block folded and without its body; the browser unfolds what the person left open.
    Effect::new(move |_| {
        if remembered(id) == Some(false) {
            open.set(true);
        }
    });
    Effect::new(move |_| {
        if open_when.is_some_and(|running| running.get()) {
            open.set(true);
        }
    });
    Effect::new(move |_| {
        if open.get() {
            built.set(true);
        }
    });
    let toggle = move |_| {
        open.update(|open| *open = !*open);
        remember(id, (!open.get_untracked()).then_some(true).or(Some(false)));
    };
    let body = move || {
        built.get().then(|| {
            attempt.track();
            let load = load.clone();
            Suspend::new(async move {
                match load().await {
                    Ok(view) => Either::Left(view),
                    Err(ChunkMissing) => Either::Right(view! {
                        <p class="refused chunk-missing" role="alert">
                            {text(i18n, |l| td_string!(l, lazy.failed))}
                            " "
                            <button type="button" class="retry" on:click=move |_| attempt.update(|n| *n += 1)>
                                {text(i18n, |l| td_string!(l, lazy.retry))}
                            </button>
                        </p>
                    }),
                }
            })
        })
    };
    view! {
        <section class="block lazy" id=format!("block-{id}") class:folded=move || !open.get()>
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
                <Suspense fallback=move || {
                    view! { <p class="hint loading">{text(i18n, |l| td_string!(l, lazy.loading))}</p> }
                }>{body}</Suspense>
            </div>
        </section>
    }
}
