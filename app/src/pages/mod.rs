//! One file per page of the app.

pub mod calibration;
pub mod control;
pub mod lazy_pages;
pub mod platform;
pub mod setup;
pub mod tape;
