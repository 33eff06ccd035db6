//! The docs run: every `curl` example of docs/API.md, in the documented order, against the real server, with
//! real curl. An example must succeed (2xx) unless the comment on it or just above it names the status it
//! answers; so a document that drifts from the server fails here.
//!
//! The sections that unlock with the teacher's PIN run against a server with that PIN, the others against one
//! in demo mode. As a reader would, the test waits for the robot to stand still after a motion, before the
//! next command that needs it (not before Stop, a heartbeat, a release or a program's pause, resume and
//! abort, which act on a running motion), and each section starts with the simulated robot back at home
//! (`POST /api/sim/reset`).

mod common;

use common::{temp_config, Server};
use std::path::Path;
use std::process::Command;
use std::time::Duration;

/// One example: the shell command, the comment around it, and the section it is in.
#[derive(Debug)]
struct Example {
    section: String,
    command: String,
    comment: String,
}

/// Every `curl` command of the `sh` blocks of `markdown`, in order.
fn examples(markdown: &str) -> Vec<Example> {
    let mut found = Vec::new();
    let (mut section, mut comment, mut command) = (String::new(), String::new(), String::new());
    let mut in_block = false;
    for line in markdown.lines() {
        if !in_block {
            if let Some(heading) = line.strip_prefix("## ").or_else(|| line.strip_prefix("### ")) {
                section = heading.to_string();
            }
            in_block = line.trim() == "```sh";
            continue;
        }
        if command.is_empty() {
            let trimmed = line.trim();
            if trimmed == "```" {
                in_block = false;
                comment.clear();
            } else if let Some(text) = trimmed.strip_prefix('#') {
                comment.push_str(text);
                comment.push('\n');
            } else if trimmed.starts_with("curl ") {
                command.push_str(line);
            } else {
                comment.clear();
            }
        } else {
            command.push('\n');
            command.push_str(line);
        }
        if command.is_empty() {
            continue;
        }
        let (code, trailing, quoted) = split_comment(&command);
        if quoted || code.trim_end().ends_with('\\') {
            continue;
        }
        found.push(Example {
            section: section.clone(),
            command: code.trim_end().to_string(),
            comment: format!("{comment}{trailing}"),
        });
        comment.clear();
        command.clear();
    }
    found
}

/// The command without its trailing `# comment`, the comment, and whether a single quote is still open.
fn split_comment(command: &str) -> (&str, &str, bool) {
    let mut quoted = false;
    let mut previous = ' ';
    for (i, c) in command.char_indices() {
        match c {
            '\'' => quoted = !quoted,
            '#' if !quoted && previous.is_whitespace() => return (&command[..i], &command[i + 1..], false),
            _ => {}
        }
        previous = c;
    }
    (command, "", quoted)
}

/// Whether `comment` names `status` (`409`, `404 not_found`) as a word.
fn names_status(comment: &str, status: u16) -> bool {
    comment
        .split(|c: char| !c.is_ascii_digit())
        .any(|word| word == status.to_string())
}

/// The path a command asks for (`/api/move`).
fn path_of(command: &str) -> &str {
    command
        .split_whitespace()
        .find_map(|word| word.strip_prefix("localhost:8080"))
        .unwrap_or_default()
}

/// Commands that act on a running motion: the test does not wait for the robot to stand still before them.
fn acts_on_a_running_motion(command: &str) -> bool {
    [
        "/api/stop",
        "/api/jog/heartbeat",
        "/api/jog/release",
        "/api/programs/pause",
        "/api/programs/resume",
        "/api/challenge/stop",
        "/api/challenge/success",
        "/api/programs/button",
        "/api/programs/abort",
    ]
    .contains(&path_of(command))
}

/// Commands after which something may still move; after any other the robot stands as it stood.
fn may_leave_it_moving(command: &str) -> bool {
    let path = path_of(command);
    acts_on_a_running_motion(command)
        || path.starts_with("/api/jog")
        || path.starts_with("/api/coil/")
        || [
            "/api/move",
            "/api/positions/go",
            "/api/sim/reset",
            "/api/challenge/back_to_start",
            "/api/programs/run",
        ]
        .contains(&path)
}

/// Runs `example` against `server` from `folder` (its cookie jar lives there); returns the HTTP status and body.
fn run(example: &Example, server: &Server, folder: &Path) -> (u16, String) {
    let command = example.command.replace("localhost:8080", &server.addr);
    // The event stream never ends: two seconds of it show that it streams. The align run answers when its
    // moves are done.
    let limit_s = if path_of(&example.command) == "/api/platform/align" {
        30
    } else {
        2
    };
    let output = Command::new("sh")
        .arg("-c")
        .arg(format!("{command} -s -m {limit_s} -o body.out -w '%{{http_code}}'"))
        .current_dir(folder)
        .output()
        .expect("sh and curl run");
    let code = output.status.code().unwrap_or(-1);
    let status: u16 = String::from_utf8_lossy(&output.stdout).trim().parse().unwrap_or(0);
    let body = std::fs::read_to_string(folder.join("body.out")).unwrap_or_default();
    // 28: the time limit, which only the event stream reaches.
    assert!(
        code == 0 || (code == 28 && status == 200),
        "curl failed ({code}) on\n{command}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    (status, body)
}

#[test]
fn every_curl_example_of_the_api_document_runs_as_documented() {
    let markdown = include_str!("../../docs/API.md");
    let examples = examples(markdown);
    assert!(examples.len() > 50, "the examples were not found: {}", examples.len());
    let pin = examples
        .iter()
        .find_map(|example| {
            let rest = example.command.split("/api/session/unlock").nth(1)?;
            let rest = rest.split("\"pin\": \"").nth(1)?;
            Some(rest.split('"').next()?.to_string())
        })
        .expect("the document shows an unlock with a PIN");
    let needs_pin = |section: &str| {
        examples
            .iter()
            .any(|example| example.section == section && example.command.contains("/api/session/unlock"))
    };
    // A robot five times as fast as the default one, so the document's moves take a second or two.
    let fast = "[motion]\nmax_speed_m_s = 0.5\nmax_accel_m_s2 = 1.0\nmax_cable_speed_m_s = 0.5\n\
                max_cable_accel_m_s2 = 1.5\nline_tolerance_m = 0.0001\nrate_hz = 50.0\n";
    let demo_config = temp_config("docs-demo");
    let pin_config = temp_config("docs-pin");
    std::fs::write(&demo_config, fast).expect("written");
    std::fs::write(&pin_config, format!("teacher_pin = \"{pin}\"\n{fast}")).expect("written");
    let demo = Server::start_with(&demo_config, 5.0);
    let with_pin = Server::start_with(&pin_config, 5.0);
    let folder_of = |config: &Path| config.parent().expect("a folder").to_path_buf();
    let mut section = String::new();
    let mut failures = Vec::new();
    let mut moved = false;
    for example in &examples {
        let (server, folder) = if needs_pin(&example.section) {
            (&with_pin, folder_of(&pin_config))
        } else {
            (&demo, folder_of(&demo_config))
        };
        let posts = example.command.contains(" -d ") || example.command.contains("-X POST");
        if example.section != section && !needs_pin(&example.section) {
            section = example.section.clone();
            server.wait_until_idle(Duration::from_secs(60));
            assert_eq!(server.post("/api/sim/reset", "").status, 200, "reset before {section}");
        } else if posts && moved && !acts_on_a_running_motion(&example.command) {
            server.wait_until_idle(Duration::from_secs(60));
            moved = false;
        }
        let (status, body) = run(example, server, &folder);
        moved |= may_leave_it_moving(&example.command);
        let documented = (200..300).contains(&status) || names_status(&example.comment, status);
        if !documented {
            failures.push(format!(
                "[{}] {}\n  → {status} {body}",
                example.section, example.command
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "examples refused where the document does not say so:\n{}",
        failures.join("\n")
    );
}

#[test]
fn commands_comments_and_continued_lines_are_read_as_a_shell_reads_them() {
    let markdown =
        "## A\n```sh\n# Go (409 busy while moving)\ncurl -s localhost:8080/api/move \\\n  -d '{\"a\": [1,\n 2]}'  # there\n\
                    curl -s -X POST localhost:8080/api/stop\n```\ntext\n```sh\ncurl -s x/api/state\n```\n";
    let found = examples(markdown);
    assert_eq!(found.len(), 3, "{found:?}");
    assert_eq!(
        found[0].command,
        "curl -s localhost:8080/api/move \\\n  -d '{\"a\": [1,\n 2]}'"
    );
    assert!(names_status(&found[0].comment, 409) && found[0].comment.contains("there"));
    assert!(
        !names_status(&found[1].comment, 409),
        "a comment belongs to the next command only"
    );
    assert!(acts_on_a_running_motion(&found[1].command));
    assert_eq!(path_of("curl -s localhost:8080/api/jog -d '{}'"), "/api/jog");
    assert_eq!(found[2].section, "A");
}
