//! The command line: every flag, with the environment variable that can set it instead.

use clap::Parser;
use leptos::prelude::LeptosOptions;
use std::net::SocketAddr;
use std::path::PathBuf;

/// Serve cablebot: the web app for a cable-driven parallel robot, with a simulated robot by default.
///
/// Run it from the repository root after `make build` (or `make run`), or point --site-root at the built site.
#[derive(Debug, Parser)]
#[command(name = "cablebot", version, about, long_about = None)]
pub struct Args {
    /// Address and port to listen on. Port 0 picks a free port (the chosen address is printed on stdout).
    #[arg(long, env = "CABLEBOT_ADDR", default_value = "0.0.0.0:8080")]
    pub addr: SocketAddr,

    /// Serve HTTPS too, on --tls-addr, with a certificate the server makes for its addresses and keeps beside
    /// the configuration file (in `tls/`): phones give their motion sensors only to secure pages. `--tls` alone
    /// means true; without the flag the configuration's `tls` key decides (off by default).
    #[arg(long, env = "CABLEBOT_TLS", num_args = 0..=1, default_missing_value = "true", action = clap::ArgAction::Set)]
    pub tls: Option<bool>,

    /// Address and port of HTTPS when TLS is on. Port 0 picks a free port (printed on stdout).
    #[arg(long, env = "CABLEBOT_TLS_ADDR", default_value = "0.0.0.0:8443")]
    pub tls_addr: SocketAddr,

    /// The robot's configuration file (TOML): coils, winches, limits, saved positions. Created with the
    /// documented defaults when it does not exist; every change is written to it atomically.
    #[arg(long, env = "CABLEBOT_CONFIG", default_value = "cablebot.toml")]
    pub config: PathBuf,

    /// Which drives to use: the simulated robot (default, no hardware needed).
    #[arg(long, env = "CABLEBOT_BACKEND", value_enum, default_value = "sim")]
    pub backend: crate::backend::Backend,

    /// Simulated time runs this many times faster than the clock on the wall (tests use 4 or 10).
    #[arg(long, env = "CABLEBOT_SIM_TIME_SCALE", default_value_t = 1.0)]
    pub sim_time_scale: f64,

    /// The simulated robot's true coils differ from the configured ones by a deterministic offset of up to
    /// this many metres per coordinate (0: they agree), so that a self-calibration has something to find.
    /// A keeps its x and y and B its y (they fix the frame). `GET /api/sim/truth` tells where they are.
    #[arg(
        long,
        env = "CABLEBOT_SIM_COIL_ERROR_M",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub sim_coil_error_m: f64,

    /// With the simulator, a virtual phone lies on the simulated platform and feeds the platform phone's
    /// hub (bump, tilt, the align run and the obstacle stop work with no phone). `--sim-phone false` leaves
    /// the platform free for a real phone's page.
    #[arg(long, env = "CABLEBOT_SIM_PHONE", default_value_t = true, action = clap::ArgAction::Set)]
    pub sim_phone: bool,

    /// Folder with the built site (the WASM bundle, CSS and assets) made by `cargo leptos build`.
    #[arg(long, env = "LEPTOS_SITE_ROOT", default_value = "target/site")]
    pub site_root: String,

    /// Sub-folder of the site root that holds the WASM and JS bundle.
    #[arg(long, env = "LEPTOS_SITE_PKG_DIR", default_value = "pkg")]
    pub site_pkg_dir: String,

    /// Base name of the bundle files (`<name>.js`, `<name>.wasm`, `<name>.css`).
    #[arg(long, env = "LEPTOS_OUTPUT_NAME", default_value = "cablebot")]
    pub output_name: String,

    /// The build's list of content hashes (`cargo leptos build` with `hash-files` writes it beside the server
    /// binary); a relative path is taken from the binary's folder. Without it the bundle keeps its plain names
    /// and is not cached.
    #[arg(long, env = "LEPTOS_HASH_FILE_NAME", default_value = "hash.txt")]
    pub hash_file: String,
}

impl Args {
    /// The Leptos options for rendering pages, taken from the flags rather than from Cargo.toml,
    /// so the binary runs on its own without cargo-leptos.
    pub fn leptos_options(&self) -> LeptosOptions {
        LeptosOptions::builder()
            .output_name(self.output_name.as_str())
            .site_root(self.site_root.as_str())
            .site_pkg_dir(self.site_pkg_dir.as_str())
            .site_addr(self.addr)
            .env(leptos::config::Env::PROD)
            // Use the content-hashed bundle names when the build wrote them (`hash.txt` beside this binary).
            .hash_files(true)
            .hash_file(self.hash_file.as_str().into())
            .build()
    }
}
