//! `GET /api/addresses`: the addresses a phone may open to reach the robot (crate::addresses).

use crate::addresses::{self, Listening};
use axum::{Extension, Json};
use cablebot_app::wire::Addresses;

/// `GET /api/addresses`.
pub async fn list(Extension(Listening(addr)): Extension<Listening>) -> Json<Addresses> {
    Json(Addresses {
        urls: addresses::current(addr),
    })
}
