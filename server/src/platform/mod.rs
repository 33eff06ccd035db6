//! The phone on the platform (docs/PLATFORM_PHONE.md): the sensor hub every platform phone feeds — a real
//! one over the WebSocket, or the simulator's virtual one — its signals on the event stream and to the
//! running program, the obstacle stop, and the routes `/api/platform/...`.

mod hub;
mod incoming;
mod reaction;
mod routes;
mod silence;
pub mod sim_phone;
mod ws;

pub use hub::{Edge, Hub, MAX_BUMPS, MAX_PLOT_SAMPLES, SIMULATED_CLIENT};
pub use incoming::MAX_BATCH;
pub use silence::MAX_SILENCE_S;

use axum::routing::{get, post};
use axum::Router;

/// The routes `/api/platform/...` over `hub`.
pub fn router(hub: Hub) -> Router {
    Router::new()
        .route("/api/platform", get(routes::state))
        .route("/api/platform/ws", get(ws::connect))
        .route("/api/platform/designate", post(routes::designate))
        .route("/api/platform/obstacle", post(routes::obstacle))
        .with_state(hub)
}
