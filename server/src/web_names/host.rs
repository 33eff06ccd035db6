//! The names the robot answers to. A DNS rebinding page points a name of its own at the robot's address, so
//! that the browser takes the robot for that page's own site; the browser still sends that name in `Host`.
//! Accepted: an IP address (no DNS involved), `localhost` (and `*.localhost`, which browsers resolve
//! themselves), this machine's host name (also as `NAME.local`, its mDNS name) and the configured names.

/// The accepted names, lower case, without a trailing dot.
#[derive(Debug, Clone, Default)]
pub struct HostNames {
    names: Vec<String>,
}

impl HostNames {
    /// This machine's names and `configured` (the configuration's `allowed_hosts`, allowed origins' hosts).
    pub fn of_this_machine(configured: impl IntoIterator<Item = String>) -> HostNames {
        Self::from_names(crate::machine_name::names().into_iter().chain(configured))
    }

    fn from_names(names: impl IntoIterator<Item = String>) -> HostNames {
        let mut names: Vec<String> = names.into_iter().map(|name| normal(&name)).collect();
        names.sort();
        names.dedup();
        HostNames { names }
    }

    /// Whether a request sent to `host` (a `Host` header: name or address, maybe a port) may be answered.
    pub fn allows(&self, host: &str) -> bool {
        let Some((name, _port)) = split(host) else { return false };
        let name = normal(&name);
        is_address(&name) || name == "localhost" || name.ends_with(".localhost") || self.names.contains(&name)
    }
}

/// A name as compared: lower case, without the trailing dot of a fully qualified name.
fn normal(name: &str) -> String {
    name.trim_end_matches('.').to_ascii_lowercase()
}

fn is_address(name: &str) -> bool {
    let unbracketed = name.strip_prefix('[').and_then(|rest| rest.strip_suffix(']'));
    match unbracketed {
        Some(v6) => v6.parse::<std::net::Ipv6Addr>().is_ok(),
        None => name.parse::<std::net::Ipv4Addr>().is_ok(),
    }
}

/// `host[:port]` (an IPv6 address in brackets) into the host, in lower case, and the port; `None` when it is
/// not that shape (empty, a bad port, characters no host name has).
pub fn split(authority: &str) -> Option<(String, Option<u16>)> {
    let (host, port) = if authority.starts_with('[') {
        let end = authority.find(']')?;
        let rest = &authority[end + 1..];
        let port = match rest.strip_prefix(':') {
            Some(port) => Some(port),
            None if rest.is_empty() => None,
            None => return None,
        };
        (&authority[..=end], port)
    } else {
        match authority.rsplit_once(':') {
            Some((host, port)) => (host, Some(port)),
            None => (authority, None),
        }
    };
    let port = match port {
        Some(port) => Some(port.parse::<u16>().ok()?),
        None => None,
    };
    let well_formed = !host.is_empty()
        && host
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'.' | b'-' | b'_' | b'[' | b']' | b':'));
    well_formed.then(|| (host.to_ascii_lowercase(), port))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addresses_localhost_and_the_known_names_are_accepted_others_not() {
        let names = HostNames::from_names(["robot".to_string(), "robot.local".to_string(), "Proxy.School".into()]);
        for host in [
            "127.0.0.1:8080",
            "192.168.1.20",
            "[::1]:8080",
            "[fe80::1]",
            "localhost:8080",
            "LOCALHOST.",
            "app.localhost",
            "robot:8080",
            "robot.local",
            "proxy.school.",
        ] {
            assert!(names.allows(host), "{host}");
        }
        for host in [
            "attacker.example",
            "robot.attacker.example",
            "127.0.0.1.nip.io",
            "localhost.attacker.example",
            "",
            "robot:http",
            "[::1",
            "a b",
            "\u{fffd}",
        ] {
            assert!(!names.allows(host), "{host}");
        }
    }
}
