//! Reusable pieces of the pages.

pub mod block;
pub mod decimal_input;
pub mod ellipse;
pub mod estop;
pub mod lazy_block;
pub mod move_curves;
pub mod move_curves_owner;
pub mod move_curves_slot;
pub mod nav;
pub mod notices;
pub mod picture;
pub mod picture_words;
pub mod refusal;
pub mod session;
pub mod status;
pub mod workspace_map;
