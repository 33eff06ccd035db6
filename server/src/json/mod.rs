//! The JSON the API and every middleware answer with: the one error shape ([`ApiError`]) and the request body
//! that names the field at fault ([`Body`]). Below the router, the guard, the access layer and the platform
//! phone's routes, which all answer with it.

pub mod body;
mod error;
pub mod language;

pub use body::Body;
pub use error::ApiError;
