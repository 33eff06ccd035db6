//! `cablebot-bundle-names PKG HASH_FILE`: see the library's documentation.

use cablebot_bundle_names::site::{rename_site, Outcome};
use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;

/// Names the WASM chunks' loader and the main script after their content, and says so in the hash list.
#[derive(Parser)]
#[command(version)]
struct Args {
    /// The bundle's folder (`target/site/pkg`).
    pkg: PathBuf,
    /// The hash list cargo-leptos wrote beside the server (`target/release/hash.txt`).
    hash_file: PathBuf,
}

fn main() -> ExitCode {
    let args = Args::parse();
    match rename_site(&args.pkg, &args.hash_file) {
        Ok(Outcome::Renamed { main, loader }) => {
            println!("bundle names: {} -> {}, {} -> {}", main.0, main.1, loader.0, loader.1);
            ExitCode::SUCCESS
        }
        Ok(Outcome::NoChunks) => {
            println!("bundle names: no chunks' loader in {}", args.hash_file.display());
            ExitCode::SUCCESS
        }
        Ok(Outcome::AlreadyNamed) => {
            println!("bundle names: already named after their content");
            ExitCode::SUCCESS
        }
        Err(error) => {
            eprintln!("bundle names: {error}");
            ExitCode::FAILURE
        }
    }
}
