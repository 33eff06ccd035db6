//! This machine's host names, read once when the server starts: the kernel's host name (Linux:
//! `/proc/sys/kernel/hostname`, else `/etc/hostname`), its first label when it is a full name, and
//! `LABEL.local`, the name mDNS (Avahi, Bonjour) gives it on the school's network. On a system with neither
//! file, the configuration's `allowed_hosts` names the machine.

/// Every name a browser on the local network may use for this machine.
pub fn names() -> Vec<String> {
    host_name().map(|name| names_of(&name)).unwrap_or_default()
}

/// The kernel's host name as it is set (also what the start prints for a phone to type), if any.
pub fn host_name() -> Option<String> {
    ["/proc/sys/kernel/hostname", "/etc/hostname"].iter().find_map(|path| {
        std::fs::read_to_string(path)
            .ok()
            .map(|text| text.trim().to_string())
            .filter(|name| !name.is_empty())
    })
}

/// `robot.school.example` → itself, `robot` and `robot.local`.
fn names_of(host_name: &str) -> Vec<String> {
    let host_name = host_name.to_ascii_lowercase();
    let label = host_name.split('.').next().unwrap_or_default().to_string();
    let mut names = vec![host_name, format!("{label}.local"), label];
    names.retain(|name| !name.is_empty() && name != ".local");
    names
}

#[cfg(test)]
mod tests {
    use super::names_of;

    #[test]
    fn a_host_name_is_also_known_by_its_first_label_and_its_mdns_name() {
        assert_eq!(names_of("Robot"), ["robot", "robot.local", "robot"]);
        assert_eq!(names_of("pi.school.example"), ["pi.school.example", "pi.local", "pi"]);
    }
}
