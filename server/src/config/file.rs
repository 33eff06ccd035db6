//! Loading and saving the configuration file. Saving is atomic: a temporary file in the same folder is
//! written, flushed to disk and renamed over the old one, so a crash leaves either the old or the new file.

use super::Config;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read the configuration file {path}: {source}")]
    Read { path: String, source: std::io::Error },
    #[error("the configuration file {path} is not valid: {source}")]
    Parse { path: String, source: Box<toml::de::Error> },
    #[error("the configuration file {path} is not valid: {reason}")]
    Invalid { path: String, reason: String },
    #[error("cannot save the configuration file {path}: {reason}")]
    Write { path: String, reason: String },
}

/// The configuration in memory and on disk, always the same: every change is written before it counts.
///
/// Readers never wait for the disk: a write (which flushes to disk and can take hundreds of milliseconds on a
/// busy machine) holds only `writing`, which orders the writers; `current` is held for a copy or a swap.
/// Every request reads the configuration (the access layer looks for the PIN), the emergency stop too.
#[derive(Debug, Clone)]
pub struct ConfigStore {
    path: PathBuf,
    current: Arc<Mutex<Config>>,
    writing: Arc<Mutex<()>>,
}

impl ConfigStore {
    /// Reads and validates the file; creates it with the documented defaults if it does not exist yet. The
    /// `[[sequences]]` of a file an older version wrote become programs here (`super::sequences`); the file
    /// has them as programs from its next write on.
    pub fn open(path: &Path) -> Result<Self, ConfigError> {
        let shown = path.display().to_string();
        let removed = remove_stale_temporary_files(path);
        if removed > 0 {
            tracing::info!(path = %shown, removed, "removed the temporary files of writes a crash interrupted");
        }
        let config = match std::fs::read_to_string(path) {
            Ok(text) => {
                let mut config: Config = toml::from_str(&text).map_err(|source| ConfigError::Parse {
                    path: shown.clone(),
                    source: Box::new(source),
                })?;
                for migrated in super::sequences::migrate(&mut config) {
                    log_migrated(&shown, &migrated);
                }
                config.validate().map_err(|error| ConfigError::Invalid {
                    path: shown,
                    reason: error,
                })?;
                config
            }
            Err(error) if error.kind() == std::io::ErrorKind::NotFound => {
                let config = Config::default();
                write_atomically(path, &config)?;
                tracing::info!(path = %path.display(), "created the configuration file with defaults");
                config
            }
            Err(source) => return Err(ConfigError::Read { path: shown, source }),
        };
        Ok(Self {
            path: path.to_path_buf(),
            current: Arc::new(Mutex::new(config)),
            writing: Arc::new(Mutex::new(())),
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A copy of the current configuration.
    pub fn get(&self) -> Config {
        self.current
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .clone()
    }

    /// Applies a change, validates it and writes it to disk; only then does it count. On any error the
    /// file and the memory keep the previous configuration.
    pub fn update(&self, change: impl FnOnce(&mut Config)) -> Result<Config, ConfigError> {
        let _writing = self.writing.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let current = self.get();
        let mut next = current.clone();
        change(&mut next);
        if next == current {
            return Ok(next);
        }
        next.validate().map_err(|error| ConfigError::Invalid {
            path: self.path.display().to_string(),
            reason: error,
        })?;
        off_the_workers(|| write_atomically(&self.path, &next))?;
        *self.current.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = next.clone();
        Ok(next)
    }
}

/// What the server's log says of a sequence that became a program.
fn log_migrated(path: &str, migrated: &super::Migrated) {
    use super::Migrated;
    match migrated {
        Migrated::Program { name } => {
            tracing::info!(path, sequence = %name, "the sequence is a program of the same name now")
        }
        Migrated::Same { name } => {
            tracing::info!(path, sequence = %name, "the sequence was a saved program already, with the same steps")
        }
        Migrated::Renamed { name, renamed } => tracing::warn!(
            path,
            sequence = %name,
            program = %renamed,
            "a program had the sequence's name already: the sequence's program has another name"
        ),
        Migrated::Comments { name, program, why } => tracing::warn!(
            path,
            sequence = %name,
            program = %program,
            why = %why,
            "the sequence's steps cannot be a program: the program keeps them as comments"
        ),
    }
}

/// Runs a blocking file write so that it holds up no other task: on tokio's multi-threaded runtime the worker
/// hands its other tasks over first (`block_in_place`); elsewhere (a test, a blocking thread) it just runs.
fn off_the_workers<T>(write: impl FnOnce() -> T) -> T {
    match tokio::runtime::Handle::try_current() {
        Ok(handle) if handle.runtime_flavor() == tokio::runtime::RuntimeFlavor::MultiThread => {
            tokio::task::block_in_place(write)
        }
        _ => write(),
    }
}

fn write_atomically(path: &Path, config: &Config) -> Result<(), ConfigError> {
    let fail = |reason: String| ConfigError::Write {
        path: path.display().to_string(),
        reason,
    };
    let text = toml::to_string(config).map_err(|error| fail(error.to_string()))?;
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&folder).map_err(|error| fail(error.to_string()))?;
    let (prefix, suffix) = temporary_name(path);
    let mut file = tempfile::Builder::new()
        .prefix(&prefix)
        .suffix(suffix)
        .tempfile_in(&folder)
        .map_err(|error| fail(error.to_string()))?;
    file.write_all(HEADER.as_bytes())
        .map_err(|error| fail(error.to_string()))?;
    file.write_all(text.as_bytes())
        .map_err(|error| fail(error.to_string()))?;
    file.as_file().sync_all().map_err(|error| fail(error.to_string()))?;
    file.persist(path).map_err(|error| fail(error.to_string()))?;
    // The rename itself is only durable once the folder is flushed too.
    if let Ok(dir) = std::fs::File::open(&folder) {
        let _ = dir.sync_all();
    }
    Ok(())
}

/// The temporary file of a write is `.<file name>.<random>.tmp` beside the file: a crash (power cut, kill -9)
/// in the middle of a write leaves it behind, and its name tells the next start that it may go.
fn temporary_name(path: &Path) -> (String, &'static str) {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    (format!(".{name}."), ".tmp")
}

/// Removes the temporary files that interrupted writes of this configuration left; returns how many.
fn remove_stale_temporary_files(path: &Path) -> usize {
    let (prefix, suffix) = temporary_name(path);
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let Ok(entries) = std::fs::read_dir(folder) else {
        return 0;
    };
    entries
        .flatten()
        .filter(|entry| {
            let name = entry.file_name().to_string_lossy().into_owned();
            name.len() > prefix.len() + suffix.len() && name.starts_with(&prefix) && name.ends_with(suffix)
        })
        .filter(|entry| entry.file_type().is_ok_and(|kind| kind.is_file()))
        .filter(|entry| std::fs::remove_file(entry.path()).is_ok())
        .count()
}

const HEADER: &str = "# cablebot configuration: metres, z up, coils A, B, C, D counter-clockwise seen from above.\n\
# Written by the server on every change (see docs/CONFIG.md); edit it while the server is stopped.\n\n";

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_path(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("cablebot-config-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir.join("cablebot.toml")
    }

    #[test]
    fn a_missing_file_is_created_with_defaults_that_load_again() {
        let path = temp_path("defaults");
        let store = ConfigStore::open(&path).unwrap();
        assert!(path.exists());
        assert_eq!(store.get(), Config::default());
        assert_eq!(ConfigStore::open(&path).unwrap().get(), Config::default());
    }

    #[test]
    fn a_change_is_on_disk_when_update_returns() {
        let path = temp_path("update");
        let store = ConfigStore::open(&path).unwrap();
        store
            .update(|config| config.last_lengths = Some(vec![1.0, 2.0, 3.0, 4.0]))
            .unwrap();
        assert_eq!(
            ConfigStore::open(&path).unwrap().get().last_lengths,
            Some(vec![1.0, 2.0, 3.0, 4.0])
        );
    }

    #[test]
    fn an_invalid_change_is_refused_and_changes_nothing() {
        let path = temp_path("invalid");
        let store = ConfigStore::open(&path).unwrap();
        let before = std::fs::read_to_string(&path).unwrap();
        let error = store.update(|config| config.robot.coils[2].z = f64::NAN).unwrap_err();
        assert!(error.to_string().contains("not valid"), "{error}");
        assert_eq!(store.get(), Config::default());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), before);
    }

    #[test]
    fn the_sequences_of_an_older_file_are_read_as_programs_and_the_next_write_has_only_programs() {
        let path = temp_path("sequences");
        // The example of docs/CONFIG.md, in the shape older versions wrote (and a PIN, which stays).
        let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/CONFIG.md")).unwrap();
        let example = doc
            .split("```toml\n[[sequences]]")
            .nth(1)
            .and_then(|rest| rest.split("```").next())
            .unwrap();
        std::fs::write(&path, format!("teacher_pin = \"2468\"\n\n[[sequences]]{example}")).unwrap();
        let before = std::fs::read_to_string(&path).unwrap();
        let store = ConfigStore::open(&path).unwrap();
        let read = store.get();
        assert!(read.sequences.is_empty());
        assert_eq!(read.programs.len(), 1, "{:?}", read.programs);
        assert_eq!(read.programs[0].name, "square");
        let (steps, _) = cablebot_shared::program_steps::read(&read.programs[0].source).unwrap();
        assert_eq!(steps.steps.len(), 3, "{}", read.programs[0].source);
        assert_eq!(read.teacher_pin.as_deref(), Some("2468"));
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            before,
            "reading writes nothing"
        );
        store
            .update(|config| config.last_lengths = Some(vec![1.0, 2.0, 3.0, 4.0]))
            .unwrap();
        let written = std::fs::read_to_string(&path).unwrap();
        assert!(
            !written.contains("sequences") && written.contains("[[programs]]"),
            "{written}"
        );
        assert_eq!(ConfigStore::open(&path).unwrap().get(), store.get());
        std::fs::write(&path, "teacher_pin = \"12\"\n").unwrap();
        let error = ConfigStore::open(&path).unwrap_err().to_string();
        assert!(error.contains("teacher_pin"), "{error}");
    }

    #[test]
    fn programs_that_compile_are_read_and_one_that_does_not_is_refused_naming_its_line() {
        let path = temp_path("programs");
        let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/CONFIG.md")).unwrap();
        let example = doc
            .split("```toml\n[[programs]]")
            .nth(1)
            .and_then(|rest| rest.split("```").next())
            .unwrap();
        std::fs::write(&path, format!("[[programs]]{example}")).unwrap();
        let read = ConfigStore::open(&path).unwrap().get();
        assert_eq!(read.programs[0].name, "bump and go on");
        assert!(read.programs[0].source.contains("every bump"));
        std::fs::write(
            &path,
            "[[programs]]\nname = \"p\"\nsource = \"wait 1 s\\nmove to (1, 1)\"\n",
        )
        .unwrap();
        let error = ConfigStore::open(&path).unwrap_err().to_string();
        assert!(
            error.contains("programs[0].source") && error.contains("line 2"),
            "{error}"
        );
    }

    #[test]
    fn reading_never_waits_for_a_change_being_written() {
        let path = temp_path("readers");
        let store = ConfigStore::open(&path).unwrap();
        let (sender, answer) = std::sync::mpsc::channel();
        store
            .update(|config| {
                // A reader on another thread while this change is being made (and then written).
                let reader = store.clone();
                let sender = sender.clone();
                std::thread::spawn(move || sender.send(reader.get().last_lengths).unwrap());
                let read = answer.recv_timeout(std::time::Duration::from_secs(5));
                assert_eq!(read, Ok(None), "the reader saw the old configuration at once");
                config.last_lengths = Some(vec![1.0, 2.0, 3.0, 4.0]);
            })
            .unwrap();
        assert_eq!(store.get().last_lengths, Some(vec![1.0, 2.0, 3.0, 4.0]));
    }

    #[test]
    fn temporary_files_left_by_an_interrupted_write_go_at_the_next_start() {
        let path = temp_path("stale");
        let folder = path.parent().unwrap();
        std::fs::write(folder.join(".cablebot.toml.a1B2c3.tmp"), "robot = [").unwrap();
        std::fs::write(folder.join(".other.toml.a1B2c3.tmp"), "not ours").unwrap();
        std::fs::write(folder.join("notes.tmp"), "not ours either").unwrap();
        let store = ConfigStore::open(&path).unwrap();
        store
            .update(|config| config.last_lengths = Some(vec![1.0, 2.0, 3.0, 4.0]))
            .unwrap();
        let mut names: Vec<String> = std::fs::read_dir(folder)
            .unwrap()
            .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, [".other.toml.a1B2c3.tmp", "cablebot.toml", "notes.tmp"]);
    }

    #[test]
    fn errors_name_the_key() {
        let path = temp_path("typo");
        std::fs::write(&path, "[robot]\nhome = [1.5, 1.5, 1.0]\n[motion]\nmax_sped_m_s = 0.1\n").unwrap();
        let error = ConfigStore::open(&path).unwrap_err().to_string();
        assert!(error.contains("max_sped_m_s"), "{error}");
        std::fs::write(&path, "[motion]\nmax_speed_m_s = -1.0\n").unwrap();
        let error = ConfigStore::open(&path).unwrap_err().to_string();
        assert!(error.contains("speed"), "{error}");
    }
}
