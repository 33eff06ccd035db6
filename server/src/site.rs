//! The HTTP routes: server-rendered pages, the JSON API, the built bundle and static assets, compressed.

use crate::backend::SimRobot;
use crate::motion::MotionService;
use crate::session::access::{self, Access};
use crate::session::Sessions;
use axum::Router;
use cablebot_app::wire::Snapshot;
use cablebot_app::{shell, App};
use leptos::prelude::LeptosOptions;
use leptos_axum::{generate_route_list, LeptosRoutes};
use std::path::Path;
use std::sync::Arc;
use tower_http::compression::CompressionLayer;
use tower_http::services::ServeDir;
use tower_http::trace::TraceLayer;

/// Every route; `sim` is the simulated robot when the backend is the simulator (fault injection).
pub fn router(options: LeptosOptions, service: MotionService, sim: Option<Arc<SimRobot>>) -> Router {
    let routes = generate_route_list(App);
    let pkg = Path::new(options.site_root.as_ref()).join(options.site_pkg_dir.as_ref());
    let pkg_route = options.site_pkg_dir_route_base();
    let snapshot_service = service.clone();
    Router::new()
        .leptos_routes_with_context(
            &options,
            routes,
            // Each page is rendered with the robot as it is now, so its first paint shows the status.
            move || leptos::prelude::provide_context(snapshot(&snapshot_service)),
            {
                let options = options.clone();
                move || shell(options.clone())
            },
        )
        .nest_service(pkg_route.trim_end_matches('/'), ServeDir::new(pkg))
        // Other files of the site root (favicon, images); anything else is rendered by the app as "not found".
        .fallback(leptos_axum::file_and_error_handler(shell))
        .with_state(options)
        .merge(crate::api::sim::router(service.clone(), sim))
        .merge(crate::api::router().with_state(service.clone()))
        // Every request is tied to a client and checked against its role before any handler runs.
        .layer(axum::middleware::from_fn_with_state(
            Access {
                sessions: Sessions::default(),
                service,
            },
            access::layer,
        ))
        .layer(CompressionLayer::new())
        .layer(TraceLayer::new_for_http())
}

fn snapshot(service: &MotionService) -> Snapshot {
    Snapshot {
        state: service.state(),
        robot: crate::api::robot_info(service),
        positions: service.positions(),
    }
}
