//! Setup's, Calibration's and the platform phone's page code, each a WASM chunk of its own (`cargo leptos build
//! --split`), so that the Control page a phone opens carries none of them. The browser fetches the chunk of the page it shows before it
//! hydrates (`preload`), so the page is built synchronously, as every other page, and hydration finds it whole.
// The `wasm_split` attribute declares each chunk's import and export (`unsafe extern "C"`, generated; sound by
// its contract: one crate, one ABI).
#![allow(unsafe_code)]

use super::calibration::CalibrationPage;
use super::platform::PlatformPage;
use super::setup::SetupPage;
use crate::components::lazy_block::{ready, LazyBody};
use crate::page::Page;
use leptos::prelude::*;
use leptos::wasm_split::{wasm_split, SplitLoaderError};

#[wasm_split(page_setup, fallible, preload(preload_setup), wasm_split_path = ::leptos::wasm_split)]
fn setup_page() -> LazyBody {
    Ok(view! { <SetupPage /> }.into_any())
}

#[wasm_split(page_calibration, fallible, preload(preload_calibration), wasm_split_path = ::leptos::wasm_split)]
fn calibration_page() -> LazyBody {
    Ok(view! { <CalibrationPage /> }.into_any())
}

#[wasm_split(page_platform, fallible, preload(preload_platform), wasm_split_path = ::leptos::wasm_split)]
fn platform_page() -> LazyBody {
    Ok(view! { <PlatformPage /> }.into_any())
}

/// Fetches the chunk of `page` when it has one (the browser, before hydrating).
pub async fn preload(page: Page) -> Result<(), SplitLoaderError> {
    match page {
        Page::Setup => preload_setup().await,
        Page::Calibration => preload_calibration().await,
        Page::Platform => preload_platform().await,
        Page::Control | Page::NotFound => Ok(()),
    }
}

/// The Setup page, its chunk fetched already (on the server there is no chunk). Should it not be (a bug), the
/// page stays as the server rendered it, its STOP form working.
pub fn setup() -> AnyView {
    ready(std::pin::pin!(setup_page())).unwrap_or_else(|| ().into_any())
}

/// The Calibration page, its chunk fetched already.
pub fn calibration() -> AnyView {
    ready(std::pin::pin!(calibration_page())).unwrap_or_else(|| ().into_any())
}

/// The platform phone's page, its chunk fetched already.
pub fn platform() -> AnyView {
    ready(std::pin::pin!(platform_page())).unwrap_or_else(|| ().into_any())
}
