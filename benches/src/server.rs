//! The server under test: the release `cablebot` binary with the simulated robot, on a free loopback port,
//! with a fresh configuration file; stopped when dropped.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

pub struct Server {
    child: Child,
    pub addr: String,
    pub folder: PathBuf,
}

/// Resident memory of a process, from `/proc/<pid>/status` (kB there, bytes here).
#[derive(Debug, Clone, Copy, Default)]
pub struct Memory {
    /// `VmRSS`: resident now.
    pub rss: u64,
    /// `VmHWM`: the most that was ever resident (high-water mark).
    pub peak: u64,
}

impl Server {
    /// Starts `binary` with a new configuration in a fresh temporary folder named after `name`.
    pub fn start(binary: &Path, name: &str, extra: &[&str]) -> Result<Server, String> {
        let folder = std::env::temp_dir().join(format!("cablebot-bench-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&folder);
        std::fs::create_dir_all(&folder).map_err(|e| format!("cannot create {}: {e}", folder.display()))?;
        let mut child = Command::new(binary)
            .args(["--addr", "127.0.0.1:0", "--backend", "sim", "--config"])
            .arg(folder.join("cablebot.toml"))
            .arg("--site-root")
            .arg(folder.join("no-site"))
            .args(extra)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("cannot start {}: {e} (build it with `make build`)", binary.display()))?;
        let mut line = String::new();
        if let Some(stdout) = child.stdout.take() {
            let _ = BufReader::new(stdout).read_line(&mut line);
        }
        let Some(addr) = line.trim().strip_prefix("cablebot listening on http://") else {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("the server did not start: first line {line:?}"));
        };
        Ok(Server {
            addr: addr.to_string(),
            child,
            folder,
        })
    }

    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// The server's resident memory now and at its peak.
    pub fn memory(&self) -> Memory {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.pid())).unwrap_or_default();
        let field = |name: &str| {
            status
                .lines()
                .find_map(|line| line.strip_prefix(name))
                .and_then(|rest| rest.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
                .map_or(0, |kb| kb * 1024)
        };
        Memory {
            rss: field("VmRSS:"),
            peak: field("VmHWM:"),
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.folder);
    }
}

/// The machine's load average over 1, 5 and 15 minutes (`/proc/loadavg`), as `uptime` prints it.
pub fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|text| text.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "unknown".into())
}
