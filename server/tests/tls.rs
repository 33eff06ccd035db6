//! HTTPS beside HTTP (`--tls`, docs/CONFIG.md "HTTPS"), against the real binary: both ports answer, the
//! HTTPS one with the certificate the server made beside its configuration, which a client trusting that file
//! accepts for `127.0.0.1` and `localhost`; a second start reuses it; the guard takes `https://` + `Host` for
//! the own origin on the TLS port and still refuses other sites; a certificate that cannot be kept leaves HTTPS
//! off with the path and the reason, and HTTP serving.

mod common;

use common::{server_command, temp_config, Server};
use rustls::pki_types::pem::PemObject;
use rustls::pki_types::{CertificateDer, ServerName};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::sync::Arc;
use std::time::Duration;

/// A server started with `args`, and the lines it printed on stdout before the first `open in a browser`.
struct Started {
    server: Server,
    /// The second line: `cablebot listening on https://…` or `cablebot: HTTPS is off: …`.
    tls_line: String,
    /// Every `open on the platform phone:` line.
    phone_lines: Vec<String>,
}

fn start(config: &Path, args: &[&str]) -> Started {
    let mut child = server_command(config, args, &[])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("the server starts");
    let mut stdout = BufReader::new(child.stdout.take().expect("stdout is piped"));
    let mut next = || {
        let mut line = String::new();
        stdout.read_line(&mut line).expect("stdout readable");
        line.trim_end().to_string()
    };
    // Bound to 127.0.0.1: one HTTP address, and with HTTPS on one HTTPS address for the phone.
    let mut lines = vec![next(), next()];
    if lines[1].starts_with("cablebot listening on https://") {
        lines.extend([next(), next()]);
    } else if lines[1].starts_with("cablebot: HTTPS is off") {
        lines.push(next());
    }
    let addr = lines[0]
        .strip_prefix("cablebot listening on http://")
        .unwrap_or_else(|| panic!("unexpected first line {:?}", lines[0]))
        .to_string();
    let phone_lines = lines
        .iter()
        .filter(|line| line.starts_with("open on the platform phone:"))
        .cloned()
        .collect();
    Started {
        server: Server::adopt(child, addr),
        tls_line: lines[1].clone(),
        phone_lines,
    }
}

fn https_addr(tls_line: &str) -> String {
    tls_line
        .strip_prefix("cablebot listening on https://")
        .unwrap_or_else(|| panic!("HTTPS did not start: {tls_line:?}"))
        .to_string()
}

fn tls_folder(config: &Path) -> PathBuf {
    config.parent().expect("a folder").join("tls")
}

/// One HTTP/1.1 request over TLS to `addr`, checking the server's certificate against `cert_pem` only, for
/// `name` (an address or `localhost`). Returns the status and the body.
fn https_request(addr: &str, name: &str, cert_pem: &Path, request: &str) -> Result<(u16, String), String> {
    let mut roots = rustls::RootCertStore::empty();
    for cert in CertificateDer::pem_file_iter(cert_pem).map_err(|e| e.to_string())? {
        roots.add(cert.map_err(|e| e.to_string())?).map_err(|e| e.to_string())?;
    }
    let config = rustls::ClientConfig::builder_with_provider(Arc::new(cablebot::tls::provider()))
        .with_safe_default_protocol_versions()
        .map_err(|e| e.to_string())?
        .with_root_certificates(roots)
        .with_no_client_auth();
    let server_name = ServerName::try_from(name.to_string()).map_err(|e| e.to_string())?;
    let connection = rustls::ClientConnection::new(Arc::new(config), server_name).map_err(|e| e.to_string())?;
    let socket = TcpStream::connect(addr).map_err(|e| e.to_string())?;
    socket
        .set_read_timeout(Some(Duration::from_secs(20)))
        .map_err(|e| e.to_string())?;
    let mut stream = rustls::StreamOwned::new(connection, socket);
    stream.write_all(request.as_bytes()).map_err(|e| e.to_string())?;
    let mut raw = Vec::new();
    match stream.read_to_end(&mut raw) {
        Ok(_) => {}
        // A server that closes without TLS's close_notify: what came before is the whole answer.
        Err(error) if error.kind() == std::io::ErrorKind::UnexpectedEof && !raw.is_empty() => {}
        Err(error) => return Err(error.to_string()),
    }
    let text = String::from_utf8_lossy(&raw).to_string();
    let (head, body) = text
        .split_once("\r\n\r\n")
        .ok_or_else(|| format!("no headers: {text}"))?;
    let status = head
        .split(' ')
        .nth(1)
        .and_then(|code| code.parse().ok())
        .ok_or_else(|| format!("no status: {head}"))?;
    Ok((status, body.to_string()))
}

fn get(addr: &str, path: &str) -> String {
    format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n")
}

fn post_from(addr: &str, path: &str, origin: &str) -> String {
    format!(
        "POST {path} HTTP/1.1\r\nHost: {addr}\r\nOrigin: {origin}\r\nContent-Type: application/json\r\n\
         Connection: close\r\nContent-Length: 2\r\n\r\n{{}}"
    )
}

#[test]
fn https_serves_the_same_router_beside_http_with_a_certificate_kept_beside_the_configuration() {
    let config = temp_config("tls");
    let started = start(&config, &["--tls", "--tls-addr", "127.0.0.1:0"]);
    let (server, secure) = (&started.server, https_addr(&started.tls_line));
    assert_eq!(
        started.phone_lines,
        [format!("open on the platform phone: https://{secure}/platform")]
    );

    // HTTP as before.
    assert_eq!(server.get("/api/state").status, 200);

    // The certificate and its key, beside the configuration; the key for the server's user only.
    let cert = tls_folder(&config).join("cert.pem");
    let key = tls_folder(&config).join("key.pem");
    assert!(std::fs::read_to_string(&cert)
        .expect("cert.pem")
        .starts_with("-----BEGIN CERTIFICATE-----"));
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&key).expect("key.pem").permissions().mode();
        assert_eq!(mode & 0o777, 0o600, "key.pem mode {mode:o}");
    }

    // HTTPS, the certificate trusted for both local names; the page and the API.
    let (status, page) = https_request(&secure, "localhost", &cert, &get(&secure, "/")).expect("GET / over TLS");
    assert_eq!(status, 200, "{page}");
    assert!(page.contains("<html"), "{page}");
    let (status, state) =
        https_request(&secure, "127.0.0.1", &cert, &get(&secure, "/api/state")).expect("GET /api/state over TLS");
    assert_eq!(status, 200, "{state}");
    let state: serde_json::Value = serde_json::from_str(&state).expect("JSON");
    assert!(state["position"].is_array(), "{state}");
    // A name the certificate was not made for is refused by the client: the check is real.
    let wrong = https_request(&secure, "robot.example", &cert, &get(&secure, "/"));
    assert!(wrong.is_err(), "{wrong:?}");

    // Both ports give the HTTPS address, and the QR code of the phone's page there.
    let addresses = server.get("/api/addresses").json();
    assert_eq!(
        addresses["urls"],
        serde_json::json!([format!("http://{}", server.addr)])
    );
    assert_eq!(
        addresses["https_urls"],
        serde_json::json!([format!("https://{secure}")])
    );
    let (_, over_tls) = https_request(&secure, "127.0.0.1", &cert, &get(&secure, "/api/addresses")).expect("TLS");
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(&over_tls).expect("JSON"),
        addresses
    );
    let qr = server.get(&format!("/api/addresses/qr.svg?url=https://{secure}/platform"));
    assert_eq!(qr.status, 200, "{}", qr.text());

    // The guard on the TLS port: the own origin is https:// + Host; another site, or the http:// origin of the
    // same address and port, is refused.
    let own = format!("https://{secure}");
    let (status, body) =
        https_request(&secure, "127.0.0.1", &cert, &post_from(&secure, "/api/stop", &own)).expect("TLS");
    assert_eq!(status, 200, "own origin: {body}");
    let same_address_over_http = format!("http://{secure}");
    for origin in ["https://attacker.example", same_address_over_http.as_str()] {
        let (status, body) =
            https_request(&secure, "127.0.0.1", &cert, &post_from(&secure, "/api/stop", origin)).expect("TLS");
        assert_eq!(status, 403, "{origin}: {body}");
        assert!(body.contains("cross_site"), "{origin}: {body}");
    }
    // And the HTTP port keeps its own origin.
    let plain = server.raw(&post_from(&server.addr, "/api/stop", &own));
    assert_eq!(plain.status, 403, "{}", plain.text());
}

#[test]
fn a_second_start_reuses_the_certificate_and_the_configuration_key_turns_tls_on() {
    let config = temp_config("tls-reuse");
    let first = start(&config, &["--tls", "--tls-addr", "127.0.0.1:0"]);
    https_addr(&first.tls_line);
    let cert = tls_folder(&config).join("cert.pem");
    let made = std::fs::read(&cert).expect("cert.pem");
    let status = first.server.terminate();
    assert!(status.success(), "{status:?}");

    // `tls = true` in the file, no flag.
    let text = std::fs::read_to_string(&config).expect("the configuration");
    std::fs::write(&config, format!("tls = true\n{text}")).expect("written");
    let second = start(&config, &["--tls-addr", "127.0.0.1:0"]);
    let secure = https_addr(&second.tls_line);
    assert_eq!(
        std::fs::read(&cert).expect("cert.pem"),
        made,
        "the certificate was made anew"
    );
    let (status, _) = https_request(&secure, "localhost", &cert, &get(&secure, "/api/state")).expect("TLS");
    assert_eq!(status, 200);
    drop(second);

    // The flag wins over the key.
    let third = start(&config, &["--tls", "false", "--tls-addr", "127.0.0.1:0"]);
    assert!(third.tls_line.starts_with("open in a browser:"), "{}", third.tls_line);
    assert!(third.phone_lines.is_empty());
    assert_eq!(
        third.server.get("/api/addresses").json()["https_urls"],
        serde_json::json!([])
    );
}

#[test]
fn a_certificate_that_cannot_be_kept_leaves_https_off_naming_the_path_and_http_serving() {
    let config = temp_config("tls-blocked");
    // A file where the certificate's folder should be.
    let blocked = tls_folder(&config);
    std::fs::write(&blocked, "not a folder").expect("written");
    let started = start(&config, &["--tls", "--tls-addr", "127.0.0.1:0"]);
    let line = &started.tls_line;
    assert!(line.starts_with("cablebot: HTTPS is off: "), "{line}");
    assert!(line.contains(&blocked.join("cert.pem").display().to_string()), "{line}");
    assert!(line.contains("Not a directory"), "{line}");
    assert!(started.phone_lines.is_empty());
    assert_eq!(started.server.get("/api/state").status, 200);
    assert_eq!(
        started.server.get("/api/addresses").json()["https_urls"],
        serde_json::json!([])
    );
    // The file is left as it was.
    assert_eq!(std::fs::read_to_string(&blocked).expect("still there"), "not a folder");
}
