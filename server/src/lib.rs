//! The cablebot server: the web layer's HTTP side, the motion service and the drive layer.

pub mod addresses;
pub mod api;
pub mod backend;
pub mod cli;
pub mod config;
pub mod drive;
pub mod guard;
pub mod json;
pub mod machine_name;
pub mod motion;
pub mod platform;
pub mod session;
pub mod site;
pub mod tls;
pub mod web_names;
