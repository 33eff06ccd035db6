//! A build step after `cargo leptos build --split` (Makefile, `build`): the WASM chunks' loader and the main
//! script renamed after their content, so that a warm visit fetches no bundle file at all (docs/PERFORMANCE.md,
//! issue 31). `names` computes the names; `site` applies them to the bundle's folder and its hash list.

pub mod names;
pub mod site;
