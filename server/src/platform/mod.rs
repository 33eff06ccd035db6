//! The phone on the platform (docs/PLATFORM_PHONE.md): the sensor hub every platform phone feeds — a real
//! one over the WebSocket, or the simulator's virtual one — its signals on the event stream and to the
//! running program, the obstacle stop, and the routes `/api/platform/...`.

mod align;
mod hub;
mod incoming;
mod reaction;
mod recording;
mod routes;
mod silence;
pub mod sim_phone;
mod ws;

pub use hub::{Edge, Hub, MAX_BUMPS, MAX_PLOT_SAMPLES, SIMULATED_CLIENT};
pub use incoming::MAX_BATCH;
pub use recording::MAX_RECORD_S;
pub use silence::MAX_SILENCE_S;

use crate::motion::MotionService;
use axum::routing::{get, post};
use axum::Router;
use cablebot_shared::GeometryError;

/// The platform phone's hub over `service`, with its silence watch running (a safety that must never be left
/// out); refuses a configuration that does not validate.
pub fn start(service: MotionService) -> Result<Hub, GeometryError> {
    let hub = Hub::new(service)?;
    silence::spawn(hub.clone());
    Ok(hub)
}

/// The routes `/api/platform/...` over `hub`.
pub fn router(hub: Hub) -> Router {
    Router::new()
        .route("/api/platform", get(routes::state))
        .route("/api/platform/ws", get(ws::connect))
        .route("/api/platform/designate", post(routes::designate))
        .route("/api/platform/obstacle", post(routes::obstacle))
        .route("/api/platform/align", post(align::align_route))
        .route("/api/platform/record", post(routes::record))
        .route("/api/platform/record.csv", get(routes::record_csv))
        .with_state(hub)
}
