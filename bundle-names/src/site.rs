//! The bundle's folder and its hash list (`hash.txt`) after `cargo leptos build --split`: the two scripts
//! written under their new names with their compressed copies, the list updated, the old files removed.

use crate::names::{hash_of, rename, Renamed, Script, LOADER_PREFIX};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The line that says the loader's hash is a content hash (the server then lets browsers keep it for good).
pub const CONTENT_NAMED: &str = "split-content-named: true";

/// What was done.
#[derive(Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The old names and the new ones: (main script, loader).
    Renamed {
        main: (String, String),
        loader: (String, String),
    },
    /// A build without chunks (no `split` line): nothing to rename.
    NoChunks,
    /// The list says the names are content names already (this step ran on this build).
    AlreadyNamed,
}

/// Renames the two scripts in `pkg` after their content and rewrites `hashes` to say so.
pub fn rename_site(pkg: &Path, hashes: &Path) -> Result<Outcome, String> {
    let list = read(hashes)?;
    if list.lines().any(|line| line.trim() == CONTENT_NAMED) {
        return Ok(Outcome::AlreadyNamed);
    }
    let (Some(js), Some(split)) = (value(&list, "js"), value(&list, "split")) else {
        return Ok(Outcome::NoChunks);
    };
    let loader_name = format!("{LOADER_PREFIX}{split}.js");
    let main_name = main_script(pkg, js)?;
    let main = Script {
        text: read(&pkg.join(&main_name))?,
        name: main_name,
    };
    let loader = Script {
        text: read(&pkg.join(&loader_name))?,
        name: loader_name,
    };
    let renamed = rename(&main, &loader)?;
    unnamed_elsewhere(pkg, &[&main.name, &loader.name])?;
    for script in [&renamed.main, &renamed.loader] {
        write_compressed(pkg, script)?;
    }
    write_atomically(hashes, &new_list(&list, &renamed)?)?;
    for old in [&main.name, &loader.name] {
        for suffix in ["", ".br", ".gz"] {
            let path = pkg.join(format!("{old}{suffix}"));
            if path.exists() {
                std::fs::remove_file(&path).map_err(|error| format!("{}: {error}", path.display()))?;
            }
        }
    }
    Ok(Outcome::Renamed {
        main: (main.name, renamed.main.name),
        loader: (loader.name, renamed.loader.name),
    })
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|error| format!("{}: {error}", path.display()))
}

/// The value of `key: value` in the hash list.
fn value<'a>(list: &'a str, key: &str) -> Option<&'a str> {
    list.lines().find_map(|line| {
        let (name, value) = line.split_once(':')?;
        (name.trim() == key).then(|| value.trim())
    })
}

/// The main script's file name: the one `.js` in `pkg` with the list's `js` hash that is not the loader.
fn main_script(pkg: &Path, hash: &str) -> Result<String, String> {
    let suffix = format!(".{hash}.js");
    let found: Vec<String> = file_names(pkg)?
        .into_iter()
        .filter(|name| name.ends_with(&suffix) && !name.starts_with(LOADER_PREFIX))
        .collect();
    match found.as_slice() {
        [name] => Ok(name.clone()),
        _ => Err(format!(
            "{}: {} scripts named *{suffix}, one expected",
            pkg.display(),
            found.len()
        )),
    }
}

fn file_names(pkg: &Path) -> Result<Vec<String>, String> {
    let entries = std::fs::read_dir(pkg).map_err(|error| format!("{}: {error}", pkg.display()))?;
    Ok(entries
        .filter_map(Result::ok)
        .filter(|entry| entry.file_type().is_ok_and(|kind| kind.is_file()))
        .filter_map(|entry| entry.file_name().into_string().ok())
        .collect())
}

/// No other text file of the bundle may name the two scripts: it would name files that are gone.
fn unnamed_elsewhere(pkg: &Path, names: &[&str]) -> Result<(), String> {
    for file in file_names(pkg)? {
        let text_file = [".js", ".json", ".css", ".ts"].iter().any(|kind| file.ends_with(kind));
        if !text_file || names.contains(&file.as_str()) {
            continue;
        }
        let text = read(&pkg.join(&file))?;
        if let Some(name) = names.iter().find(|name| text.contains(**name)) {
            return Err(format!("{file} names {name}, which this step renames"));
        }
    }
    Ok(())
}

/// The script and its `.br` and `.gz` beside it, as cargo-leptos's `--precompress` writes them.
fn write_compressed(pkg: &Path, script: &Script) -> Result<(), String> {
    let text = script.text.as_bytes();
    let mut brotli = Vec::new();
    {
        let mut writer = brotli::CompressorWriter::new(&mut brotli, 4096, 11, 22);
        writer.write_all(text).map_err(|error| format!("brotli: {error}"))?;
    }
    let mut gzip = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    gzip.write_all(text).map_err(|error| format!("gzip: {error}"))?;
    let gzip = gzip.finish().map_err(|error| format!("gzip: {error}"))?;
    for (suffix, bytes) in [("", text), (".br", &brotli[..]), (".gz", &gzip[..])] {
        write_atomically(&pkg.join(format!("{}{suffix}", script.name)), bytes)?;
    }
    Ok(())
}

/// The hash list with the two new hashes and the line that says they are content hashes.
fn new_list(list: &str, renamed: &Renamed) -> Result<String, String> {
    let hash = |script: &Script| {
        hash_of(&script.name)
            .map(str::to_string)
            .ok_or(format!("{}: no hash", script.name))
    };
    let (js, split) = (hash(&renamed.main)?, hash(&renamed.loader)?);
    let mut lines: Vec<String> = list
        .lines()
        .map(|line| match line.split_once(':').map(|(key, _)| key.trim()) {
            Some("js") => format!("js: {js}"),
            Some("split") => format!("split: {split}"),
            _ => line.to_string(),
        })
        .collect();
    lines.push(CONTENT_NAMED.to_string());
    Ok(lines.join("\n") + "\n")
}

/// Written beside, then moved: a server starting meanwhile reads the old file or the new one, never half.
fn write_atomically(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), String> {
    let mut partial = PathBuf::from(path);
    partial.as_mut_os_string().push(".partial");
    std::fs::write(&partial, bytes).map_err(|error| format!("{}: {error}", partial.display()))?;
    std::fs::rename(&partial, path).map_err(|error| format!("{}: {error}", path.display()))
}
