//! The addresses a teacher types on a phone to reach the robot: every network address the server is listening
//! on, and the machine's host name. Printed at start and answered by `GET /api/addresses`. They are read from
//! the machine's own interfaces: nothing is sent to the network (no mDNS announcement).

use std::net::{IpAddr, SocketAddr};

/// Where the server listens, as bound (port 0 already replaced by the real port); the `/api/addresses`
/// handler finds it among the request's extensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Listening(pub SocketAddr);

/// Where HTTPS listens when TLS is on (crate::tls): an extension the server adds to both ports' router, so
/// `/api/addresses` gives the same answer on either.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TlsListening(pub SocketAddr);

/// `http` or `https`, the scheme of the URLs made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    Http,
    Https,
}

impl Scheme {
    fn as_str(self) -> &'static str {
        match self {
            Scheme::Http => "http",
            Scheme::Https => "https",
        }
    }
}

/// The addresses now. The interfaces are read at every call: a board that starts before the Wi-Fi gave it an
/// address shows the address on the Control page once it has one.
pub fn current(listening: SocketAddr, scheme: Scheme) -> Vec<String> {
    let interfaces = if_addrs::get_if_addrs()
        .map(|interfaces| interfaces.iter().map(if_addrs::Interface::ip).collect())
        .unwrap_or_else(|error| {
            tracing::warn!("cannot list the network interfaces: {error}");
            Vec::new()
        });
    urls(
        &interfaces,
        crate::machine_name::host_name().as_deref(),
        listening,
        scheme,
    )
}

/// The URLs (`scheme://`) a browser may open for a server listening on `listening`, given this machine's interface addresses
/// and host name. A server bound to one address is reached there only. One bound to every address
/// (`0.0.0.0`, or `[::]`, which on Linux takes IPv4 too) is reached at each interface's address, IPv4 first,
/// and at the host name; loopback (only this machine) and link-local addresses (only on a cable without a
/// DHCP server, and IPv6's need an interface name no phone takes) are left out.
pub fn urls(interfaces: &[IpAddr], host_name: Option<&str>, listening: SocketAddr, scheme: Scheme) -> Vec<String> {
    let port = listening.port();
    let scheme = scheme.as_str();
    let url = |ip: IpAddr| format!("{scheme}://{}", SocketAddr::new(ip, port));
    if !listening.ip().is_unspecified() {
        return vec![url(listening.ip())];
    }
    let takes_ipv6 = listening.is_ipv6();
    let reachable = |ip: &&IpAddr| match ip {
        IpAddr::V4(v4) => !v4.is_loopback() && !v4.is_link_local() && !v4.is_unspecified(),
        IpAddr::V6(v6) => takes_ipv6 && !v6.is_loopback() && !v6.is_unicast_link_local() && !v6.is_unspecified(),
    };
    let ipv4 = interfaces.iter().filter(reachable).filter(|ip| ip.is_ipv4());
    let ipv6 = interfaces.iter().filter(reachable).filter(|ip| ip.is_ipv6());
    let mut found: Vec<String> = Vec::new();
    for address in ipv4.chain(ipv6).map(|ip| url(*ip)) {
        if !found.contains(&address) {
            found.push(address);
        }
    }
    found.extend(
        host_name
            .filter(|name| !name.is_empty())
            .map(|name| format!("{scheme}://{name}:{port}")),
    );
    found
}

#[cfg(test)]
mod tests {
    use super::{urls, Scheme};
    use std::net::{IpAddr, SocketAddr};

    fn ips(list: &[&str]) -> Vec<IpAddr> {
        list.iter().map(|ip| ip.parse().expect("an IP address")).collect()
    }

    fn at(addr: &str) -> SocketAddr {
        addr.parse().expect("a socket address")
    }

    const CLASSROOM: &[&str] = &[
        "127.0.0.1",
        "192.168.1.23",
        "169.254.7.1",
        "::1",
        "fe80::1",
        "2001:db8::23",
        "10.0.0.5",
    ];

    #[test]
    fn every_address_bound_gives_each_lan_address_then_the_host_name() {
        assert_eq!(
            urls(&ips(CLASSROOM), Some("robot"), at("0.0.0.0:8080"), Scheme::Http),
            ["http://192.168.1.23:8080", "http://10.0.0.5:8080", "http://robot:8080"]
        );
    }

    #[test]
    fn ipv6_addresses_come_in_brackets_after_the_ipv4_ones_when_bound_to_ipv6() {
        assert_eq!(
            urls(&ips(CLASSROOM), Some("robot"), at("[::]:8080"), Scheme::Http),
            [
                "http://192.168.1.23:8080",
                "http://10.0.0.5:8080",
                "http://[2001:db8::23]:8080",
                "http://robot:8080"
            ]
        );
    }

    #[test]
    fn a_server_bound_to_one_address_is_reached_there_only() {
        assert_eq!(
            urls(&ips(CLASSROOM), Some("robot"), at("127.0.0.1:18080"), Scheme::Http),
            ["http://127.0.0.1:18080"]
        );
        assert_eq!(
            urls(&ips(CLASSROOM), Some("robot"), at("[::1]:8080"), Scheme::Http),
            ["http://[::1]:8080"]
        );
        assert_eq!(
            urls(&[], None, at("192.168.1.23:80"), Scheme::Http),
            ["http://192.168.1.23:80"]
        );
    }

    #[test]
    fn without_a_network_only_the_host_name_is_left() {
        assert_eq!(
            urls(
                &ips(&["127.0.0.1", "::1"]),
                Some("robot"),
                at("0.0.0.0:8080"),
                Scheme::Http
            ),
            ["http://robot:8080"]
        );
        assert!(urls(&ips(&["127.0.0.1"]), None, at("0.0.0.0:8080"), Scheme::Http).is_empty());
        assert!(urls(&[], Some(""), at("0.0.0.0:8080"), Scheme::Http).is_empty());
    }

    #[test]
    fn the_tls_port_gives_the_same_addresses_over_https() {
        assert_eq!(
            urls(&ips(CLASSROOM), Some("robot"), at("0.0.0.0:8443"), Scheme::Https),
            [
                "https://192.168.1.23:8443",
                "https://10.0.0.5:8443",
                "https://robot:8443"
            ]
        );
    }

    #[test]
    fn an_address_on_two_interfaces_is_listed_once() {
        assert_eq!(
            urls(
                &ips(&["192.168.1.23", "192.168.1.23"]),
                None,
                at("0.0.0.0:8080"),
                Scheme::Http
            ),
            ["http://192.168.1.23:8080"]
        );
    }
}
