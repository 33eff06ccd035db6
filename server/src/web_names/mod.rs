//! The names and origins the robot answers to, below both the configuration and the request guard: a web
//! origin and a `Host` split into its parts ([`origin`], [`host`]), and the check of the configuration's
//! `allowed_origins` and `allowed_hosts` — the other addresses a school reaches the robot by (a reverse proxy's
//! name), which the guard (`crate::guard`) accepts beside the robot's own.

pub mod host;
pub mod origin;

pub use host::HostNames;
pub use origin::Origin;

/// Checks every entry; the error names the key, the entry and the reason.
pub fn validate(allowed_origins: &[String], allowed_hosts: &[String]) -> Result<(), String> {
    for (i, origin) in allowed_origins.iter().enumerate() {
        Origin::parse(origin).map_err(|reason| format!("allowed_origins[{i}]: {origin:?} {reason}"))?;
    }
    for (i, host) in allowed_hosts.iter().enumerate() {
        if !is_host_name(host) {
            return Err(format!(
                "allowed_hosts[{i}]: {host:?} is not a host name: write the name alone, without scheme, port or \
                 path (e.g. \"robot.school.example\")"
            ));
        }
    }
    Ok(())
}

/// Labels of letters, digits and hyphens (1 to 63 each) joined by dots, 253 characters at most.
fn is_host_name(name: &str) -> bool {
    let name = name.strip_suffix('.').unwrap_or(name);
    !name.is_empty()
        && name.len() <= 253
        && name.split('.').all(|label| {
            (1..=63).contains(&label.len())
                && label.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-')
                && !label.starts_with('-')
                && !label.ends_with('-')
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn origins_and_names_are_checked_naming_the_entry() {
        let ok = |origins: &[&str], hosts: &[&str]| {
            validate(
                &origins.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
                &hosts.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
            )
        };
        assert_eq!(
            ok(
                &["https://robot.school.example", "http://10.0.0.5:8080"],
                &["robot.school.example"]
            ),
            Ok(())
        );
        let error = ok(&["https://robot.school.example/"], &[]).unwrap_err();
        assert!(error.starts_with("allowed_origins[0]: "), "{error}");
        for bad in ["robot:8080", "http://robot", "*.school", "", "a..b", "-robot"] {
            let error = ok(&[], &["fine", bad]).unwrap_err();
            assert!(error.starts_with("allowed_hosts[1]: "), "{bad}: {error}");
        }
    }
}
