//! `cablebot`: serves the web app and drives the robot (simulated unless told otherwise).

use cablebot::addresses::{self, Scheme};
use cablebot::config::ConfigStore;
use cablebot::motion::MotionService;
use cablebot::{backend, cli, site, tls};
use clap::Parser;
use std::net::SocketAddr;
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
    let platform = cablebot::platform::start(service.clone())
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
    let https = if tls::wanted(args.tls, config.tls) {
        https_listener(&args).await
    } else {
        Err(None)
    };
    let mut options = args.leptos_options();
    options.site_addr = addr;
    let mut router = site::router(options, service, simulation, platform);
    if let Ok(tls_listener) = &https {
        router = router.layer(axum::Extension(addresses::TlsListening(tls_listener.local)));
    }
    // Listening for the stop signals before the addresses are printed: whoever reads them may signal at once.
    let shutdown = shutdown_signal();
    say_where(addr, &https);
    match &https {
        Ok(tls_listener) => {
            tracing::info!(%addr, https = %tls_listener.local, site_root = %args.site_root, "serving")
        }
        Err(_) => tracing::info!(%addr, site_root = %args.site_root, "serving"),
    }
    // Both ports stop together, once open requests finish.
    let (stop, stopped) = tokio::sync::watch::channel(false);
    tokio::spawn(async move {
        shutdown.await;
        let _ = stop.send(true);
    });
    let until_stopped = |mut stopped: tokio::sync::watch::Receiver<bool>| async move {
        let _ = stopped.wait_for(|stop| *stop).await;
    };
    // The client's address is known to every request (the PIN attempts are limited per address).
    let http = axum::serve(
        listener,
        router.clone().into_make_service_with_connect_info::<SocketAddr>(),
    )
    .with_graceful_shutdown(until_stopped(stopped.clone()));
    match https {
        Ok(tls_listener) => {
            use axum::serve::ListenerExt;
            // The same router; its requests say they came over TLS (the guard's own origin is https://…).
            let secure = router.layer(axum::Extension(tls::ReachedOverTls));
            let https = axum::serve(
                tls_listener.listener.tap_io(tls::listener::no_delay),
                secure.into_make_service_with_connect_info::<SocketAddr>(),
            )
            .with_graceful_shutdown(until_stopped(stopped));
            tokio::try_join!(async { http.await }, async { https.await })?;
        }
        Err(_) => http.await?,
    }
    tracing::info!("stopped");
    Ok(())
}

/// HTTPS as bound, with its address.
struct Https {
    listener: tls::TlsListener,
    local: SocketAddr,
}

/// The HTTPS port, or why there is none. A certificate that cannot be read or written, or a port already
/// taken, leaves HTTPS off and HTTP serving: the class still drives the robot, only the platform phone's page
/// needs HTTPS, and that page says there is none (docs/CONFIG.md, "HTTPS").
async fn https_listener(args: &cli::Args) -> Result<Https, Option<String>> {
    let files = tls::CertificateFiles::beside(&args.config);
    let off = |reason: String| {
        tracing::error!("HTTPS is off: {reason}");
        Some(reason)
    };
    let config = tls::server_config(&files).map_err(|error| off(error.to_string()))?;
    let listener = tls::TlsListener::bind(args.tls_addr, config)
        .await
        .map_err(|error| off(format!("cannot listen on {}: {error}", args.tls_addr)))?;
    let local = axum::serve::Listener::local_addr(&listener).map_err(|error| off(error.to_string()))?;
    Ok(Https { listener, local })
}

/// The address on stdout, first as one plain line (scripts and tests that ask for port 0 learn the real one),
/// then HTTPS's (or why it is off) when TLS is wanted, then every address a phone may open. One write: a
/// reader that stops after the first line cannot make a later line fail, and a closed stdout is no reason to
/// stop serving.
fn say_where(addr: SocketAddr, https: &Result<Https, Option<String>>) {
    use std::io::Write;
    let mut text = format!("cablebot listening on http://{addr}\n");
    match https {
        Ok(https) => text.push_str(&format!("cablebot listening on https://{}\n", https.local)),
        Err(Some(reason)) => text.push_str(&format!("cablebot: HTTPS is off: {reason}\n")),
        Err(None) => {}
    }
    for url in addresses::current(addr, Scheme::Http) {
        text.push_str(&format!("open in a browser: {url}\n"));
    }
    if let Ok(https) = https {
        for url in addresses::current(https.local, Scheme::Https) {
            text.push_str(&format!("open on the platform phone: {url}/platform\n"));
        }
    }
    let mut stdout = std::io::stdout().lock();
    let _ = stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush());
}

/// Listens for SIGTERM from this call on (not from the future's first poll: a signal in between would kill the
/// process); the future resolves on Ctrl-C (SIGINT) or SIGTERM, so that open requests finish before the process
/// ends.
fn shutdown_signal() -> impl std::future::Future<Output = ()> {
    #[cfg(unix)]
    let terminate = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate());
    async move {
        let interrupt = async {
            if let Err(error) = tokio::signal::ctrl_c().await {
                tracing::warn!("cannot listen for Ctrl-C: {error}");
                std::future::pending::<()>().await;
            }
        };
        #[cfg(unix)]
        let terminate = async {
            match terminate {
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
}
