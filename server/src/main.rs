//! `cablebot`: serves the web app and drives the robot (simulated unless told otherwise).

use cablebot::config::ConfigStore;
use cablebot::motion::MotionService;
use cablebot::{addresses, backend, cli, site};
use clap::Parser;
use std::process::ExitCode;
use tracing_subscriber::EnvFilter;

#[tokio::main]
async fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info,tower_http=info")))
        .with_writer(std::io::stderr)
        .init();
    let args = cli::Args::parse();
    match run(args).await {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            tracing::error!("{error}");
            eprintln!("cablebot: {error}");
            ExitCode::FAILURE
        }
    }
}

async fn run(args: cli::Args) -> Result<(), Box<dyn std::error::Error>> {
    let store = ConfigStore::open(&args.config)?;
    tracing::info!(path = %args.config.display(), "configuration loaded");
    let config = store.get();
    let design = config
        .validate()
        .map_err(|error| format!("the configuration is not valid: {error}"))?;
    let (coils, simulation) = match args.backend {
        backend::Backend::Sim => {
            let (coils, simulation) = backend::simulated(&config, &design, args.sim_time_scale, args.sim_coil_error_m)?;
            (coils, Some(std::sync::Arc::new(simulation)))
        }
        backend::Backend::Phidget => {
            let (config, design) = (config.clone(), design.clone());
            let coils = tokio::task::spawn_blocking(move || backend::phidget(&config, &design))
                .await
                .map_err(|error| format!("the Phidget backend did not start: {error}"))??;
            (coils, None)
        }
    };
    let service = MotionService::start(coils, design, config.motion, store);
    if let Some(simulation) = simulation.as_ref().filter(|s| s.keeps_taut) {
        backend::SimRobot::spawn_slack_keeper(simulation.clone(), service.clone());
    }
    let platform = cablebot::platform::Hub::start(service.clone())
        .map_err(|error| format!("the configuration is not valid: platform: {error}"))?;
    if let Some(simulation) = simulation.as_ref().filter(|_| args.sim_phone) {
        cablebot::platform::sim_phone::spawn(platform.clone(), simulation.clone())?;
    }
    let listener = tokio::net::TcpListener::bind(args.addr)
        .await
        .map_err(|error| format!("cannot listen on {}: {error}", args.addr))?;
    let addr = listener.local_addr()?;
    // Every event is a small write: with Nagle's algorithm on, one could wait for the phone's delayed ACK
    // (40 ms) behind the last, so a program's instant or a stop's answer arrived two ticks late.
    let listener = axum::serve::ListenerExt::tap_io(listener, |tcp| {
        if let Err(error) = tcp.set_nodelay(true) {
            tracing::warn!("cannot set TCP_NODELAY: {error}");
        }
    });
    let mut options = args.leptos_options();
    options.site_addr = addr;
    let router = site::router(options, service, simulation, platform);
    say_where(addr);
    tracing::info!(%addr, site_root = %args.site_root, "serving");
    // The client's address is known to every request (the PIN attempts are limited per address).
    axum::serve(
        listener,
        router.into_make_service_with_connect_info::<std::net::SocketAddr>(),
    )
    .with_graceful_shutdown(shutdown_signal())
    .await?;
    tracing::info!("stopped");
    Ok(())
}

/// The address on stdout, first as one plain line (scripts and tests that ask for port 0 learn the real one),
/// then every address a phone may open. One write: a reader that stops after the first line cannot make a
/// later line fail, and a closed stdout is no reason to stop serving.
fn say_where(addr: std::net::SocketAddr) {
    use std::io::Write;
    let mut text = format!("cablebot listening on http://{addr}\n");
    for url in addresses::current(addr) {
        text.push_str(&format!("open in a browser: {url}\n"));
    }
    let mut stdout = std::io::stdout().lock();
    let _ = stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush());
}

/// Resolves on Ctrl-C (SIGINT) or SIGTERM, so that open requests finish before the process ends.
async fn shutdown_signal() {
    let interrupt = async {
        if let Err(error) = tokio::signal::ctrl_c().await {
            tracing::warn!("cannot listen for Ctrl-C: {error}");
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut signal) => {
                signal.recv().await;
            }
            Err(error) => {
                tracing::warn!("cannot listen for SIGTERM: {error}");
                std::future::pending::<()>().await;
            }
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        () = interrupt => tracing::info!("SIGINT received, shutting down"),
        () = terminate => tracing::info!("SIGTERM received, shutting down"),
    }
}
