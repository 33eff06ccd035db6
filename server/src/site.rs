//! The HTTP routes: server-rendered pages, the JSON API, the built bundle and static assets, compressed.

use crate::backend::SimRobot;
use crate::motion::MotionService;
use crate::session::access::{self, Access};
use crate::session::Sessions;
use axum::extract::Request;
use axum::http::header::CACHE_CONTROL;
use axum::http::HeaderValue;
use axum::middleware::Next;
use axum::routing::get;
use axum::Router;
use cablebot_app::bundle::{BundleFiles, SPLIT_LOADER_PREFIX};
use cablebot_app::shell;
use cablebot_app::wire::Snapshot;
use leptos::prelude::LeptosOptions;
use std::path::Path;
use std::sync::Arc;
use tower_http::compression::CompressionLayer;
use tower_http::services::{ServeDir, ServeFile};

mod texts;
use tower_http::set_header::SetResponseHeaderLayer;
use tower_http::trace::TraceLayer;

/// Every route; `sim` is the simulated robot when the backend is the simulator (fault injection), `platform`
/// the platform phone's hub; `options.site_addr` is where the server listens (what `GET /api/addresses` starts
/// from).
pub fn router(
    options: LeptosOptions,
    service: MotionService,
    sim: Option<Arc<SimRobot>>,
    platform: crate::platform::Hub,
) -> Router {
    let pkg = Path::new(options.site_root.as_ref()).join(options.site_pkg_dir.as_ref());
    let pkg_route = options.site_pkg_dir_route_base();
    // Rendering runs reactive tasks on tokio (leptos_axum's route helpers would do this; the page routes here are
    // plain axum ones). A second router in the same process (tests) finds it done already, which is fine.
    let _ = any_spawner::Executor::init_tokio();
    // Each page is rendered with the robot as it is now, so its first paint shows the status.
    let snapshot_service = service.clone();
    let guard = crate::guard::Guard::new(&service.handle().config().get());
    let listening = crate::addresses::Listening(options.site_addr);
    let page = leptos_axum::render_app_to_stream_with_context(
        move || {
            leptos::prelude::provide_context(snapshot(&snapshot_service));
            crate::guard::provide_nonce();
        },
        {
            let options = options.clone();
            move || shell(options.clone())
        },
    );
    // The app picks the page from the address (`cablebot_app::page::Page`); these are the ones it has.
    // A page is never taken from a cache unchecked: it names the bundle files, and a new build renames them.
    let pages = Router::new()
        .route("/", get(page.clone()))
        .route("/setup", get(page.clone()))
        .route("/calibration", get(page.clone()))
        .route("/platform", get(page))
        .layer(SetResponseHeaderLayer::overriding(
            CACHE_CONTROL,
            HeaderValue::from_static("no-cache"),
        ));
    // The bundle: compressed once by the build (`.br`, `.gz` beside each file), served as is; files named after
    // their content are kept by the browser for a year, so a second visit downloads none of them.
    // The WASM chunks' loader too once the build step has named it after its content (bundle-names/).
    let files = BundleFiles::get(&options);
    let (hashed, split_content_named) = (files.hashed, files.split_content_named);
    let bundle = Router::new()
        .fallback_service(ServeDir::new(pkg).precompressed_br().precompressed_gzip())
        .layer(axum::middleware::from_fn(
            move |request: Request, next: Next| async move {
                let cache = bundle_cache(hashed, split_content_named, request.uri().path());
                let mut response = next.run(request).await;
                if response.status().is_success() {
                    response
                        .headers_mut()
                        .insert(CACHE_CONTROL, HeaderValue::from_static(cache));
                }
                response
            },
        ));
    // The platform phone's script (public/platform.js) has no content name: checked again at every load, so
    // that after an upgrade a phone never streams with yesterday's script against today's page.
    let platform_script = tower::ServiceBuilder::new()
        .layer(SetResponseHeaderLayer::overriding(
            CACHE_CONTROL,
            HeaderValue::from_static("no-cache"),
        ))
        .service(ServeFile::new(
            Path::new(options.site_root.as_ref()).join("platform.js"),
        ));
    Router::new()
        .merge(pages)
        .route_service("/platform.js", platform_script)
        .route(&format!("{}/{{file}}", cablebot_app::texts::ROUTE), get(texts::texts))
        .nest_service(pkg_route.trim_end_matches('/'), bundle)
        // Other files of the site root (favicon, images); anything else is rendered by the app as "not found".
        .fallback(leptos_axum::file_and_error_handler_with_context(
            crate::guard::provide_nonce,
            shell,
        ))
        .with_state(options)
        .merge(crate::api::sim::router(service.clone(), sim, platform.clone()))
        .merge(crate::platform::router(platform))
        .merge(crate::api::router().with_state(service.clone()))
        .route("/api/said", axum::routing::post(crate::json::language::word))
        .layer(axum::Extension(listening))
        // Every request is tied to a client and checked against its role before any handler runs.
        .layer(axum::middleware::from_fn_with_state(
            Access {
                sessions: Sessions::default(),
                service,
            },
            access::layer,
        ))
        // Before anyone is identified: other sites, unknown host names and bodies that are not JSON are refused,
        // and every answer gets the security headers (docs/ARCHITECTURE.md, "who may send what, from where").
        .layer(axum::middleware::from_fn_with_state(guard, crate::guard::layer))
        // Refusals in the language a script asks for (`Accept-Language`), the guard's and the access layer's too.
        .layer(axum::middleware::from_fn(crate::json::language::layer))
        // HTML and JSON are compressed as they are sent; the bundle's files come compressed already.
        .layer(CompressionLayer::new())
        .layer(TraceLayer::new_for_http())
}

/// How long the browser may keep a bundle file: forever when it is named after its content. The chunks'
/// loader (`__wasm_split.<hash>.js`) is named by cargo-leptos before it writes the chunks' names in: unless the
/// build step renamed it after its content, it is checked again at every visit, so that after an upgrade it
/// never names yesterday's chunks.
fn bundle_cache(hashed: bool, split_content_named: bool, path: &str) -> &'static str {
    let file = path.rsplit('/').next().unwrap_or_default();
    if hashed && (split_content_named || !file.starts_with(SPLIT_LOADER_PREFIX)) {
        "public, max-age=31536000, immutable"
    } else {
        "no-cache"
    }
}

fn snapshot(service: &MotionService) -> Snapshot {
    Snapshot {
        state: service.handle().state(),
        robot: crate::api::robot_info(service),
        positions: service.moves().positions(),
    }
}
