//! Reusable pieces of the pages.

pub mod block;
pub mod nav;
