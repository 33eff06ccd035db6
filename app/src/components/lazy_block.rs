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

/// The view of a body whose chunk is loaded already (its `preload` answered): its future is ready at the first
/// poll. Should it not be (a bug), nothing is shown and the error is logged. Not generic, so the main module
/// has one copy whatever the bodies.
pub fn ready(body: std::pin::Pin<&mut dyn Future<Output = LazyBody>>) -> Option<AnyView> {
    use std::task::{Context, Poll, Waker};
    match body.poll(&mut Context::from_waker(Waker::noop())) {
        Poll::Ready(Ok(view)) => Some(view),
        _ => {
            leptos::logging::error!("a chunk was not loaded before its body was built");
            None
        }
    }
}

/// Tries a chunk that could not be fetched again. The chunks' loader (cargo-leptos's `__wasm_split.js`) keeps a
/// failed fetch's answer for the page's life, so the attempt is a reload of the page: the block, remembered
/// unfolded, unfolds itself again and fetches its chunk anew (everything else comes from the browser's cache).
fn retry(id: &str) {
    remember(id, Some(false));
    #[cfg(feature = "hydrate")]
    let _ = window().location().reload();
}

/// A folded-at-first block with a lazily fetched body.
#[component]
pub fn LazyBlock<T, V, L, F>(
    /// Names the block in the page (`block-<id>`) and in the browser's memory of folded blocks.
    id: &'static str,
    /// The heading, in the current language.
    title: T,
    /// Fetches the body's chunk (the first time) and builds the body.
    load: L,
    /// Unfolds the block while true (something of it runs: a sequence, a challenge), once the page is live.
    #[prop(optional, into)]
    open_when: Option<Signal<bool>>,
    /// Whether it is unfolded, for another block that must show this one (its own otherwise).
    #[prop(optional)]
    open: Option<RwSignal<bool>>,
) -> impl IntoView
where
    T: Fn() -> V + Send + 'static,
    V: IntoView + 'static,
    L: Fn() -> F + Clone + Send + Sync + 'static,
    F: Future<Output = LazyBody> + Send + 'static,
{
    let i18n = use_i18n();
    let open = open.unwrap_or_else(|| RwSignal::new(false));
    // Once opened the body stays built (folding only hides it), so its state survives a fold.
    let built = RwSignal::new(false);
    let body_id = format!("block-{id}-body");
    // The server renders the block folded and without its body; the browser unfolds what the person left open.
    Effect::new(move |_| {
        if remembered(id) == Some(false) && !open.get_untracked() {
            open.set(true);
        }
    });
    // Each set only when it changes something: a signal set notifies even to the same value, and a new
    // `built` would build the body anew (its state lost, its elements replaced under the person's thumb).
    Effect::new(move |_| {
        if open_when.is_some_and(|running| running.get()) && !open.get_untracked() {
            open.set(true);
        }
    });
    Effect::new(move |_| {
        if open.get() && !built.get_untracked() {
            built.set(true);
        }
    });
    let toggle = move |_| {
        open.update(|open| *open = !*open);
        remember(id, Some(!open.get_untracked()));
    };
    let body = move || {
        built.get().then(|| {
            let load = load.clone();
            Suspend::new(async move {
                match load().await {
                    Ok(view) => Either::Left(view),
                    Err(ChunkMissing) => Either::Right(view! {
                        <p class="refused chunk-missing" role="alert">
                            {text(i18n, |l| td_string!(l, lazy.failed))}
                            " "
                            <button type="button" class="retry" on:click=move |_| retry(id)>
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
