//! The robot's own certificate: made by rcgen on first use for every name and address a phone may open,
//! kept beside the configuration file (`tls/cert.pem`, `tls/key.pem`, the key readable by the server's user
//! only), reused at the next start, and made anew when it no longer covers the machine's names and addresses
//! (another network gave it another address) or expires within a month. A phone warns once for each new one.

use rustls::pki_types::pem::PemObject;
use rustls::pki_types::{CertificateDer, PrivateKeyDer, ServerName, UnixTime};
use std::io::Write;
use std::net::{IpAddr, Ipv4Addr, Ipv6Addr};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How long a certificate made here is valid: iOS refuses a server certificate valid for more than 825 days.
const VALIDITY_DAYS: i64 = 825;
/// A certificate that expires sooner than this is made anew at start.
const RENEW_BEFORE: Duration = Duration::from_secs(30 * 24 * 3600);

#[derive(Debug, thiserror::Error)]
pub enum CertificateError {
    #[error("cannot read the TLS certificate file {path}: {source}")]
    Read { path: String, source: std::io::Error },
    #[error("cannot write the TLS certificate file {path}: {source}")]
    Write { path: String, source: std::io::Error },
    #[error("the TLS certificate file {path} is not usable: {reason}")]
    Invalid { path: String, reason: String },
    #[error("cannot make a TLS certificate: {0}")]
    Make(String),
}

/// A name or an address the certificate must cover.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Name {
    Address(IpAddr),
    Dns(String),
}

impl std::fmt::Display for Name {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Name::Address(ip) => write!(f, "{ip}"),
            Name::Dns(name) => f.write_str(name),
        }
    }
}

/// Every name a phone may reach this machine at: each interface's address (IPv6 link-local ones left out: no
/// URL takes them without an interface name), the loopback addresses, `localhost`, and the host name (also its
/// first label and `LABEL.local`).
pub fn names_of_this_machine() -> Vec<Name> {
    let interfaces = if_addrs::get_if_addrs()
        .map(|list| list.iter().map(if_addrs::Interface::ip).collect())
        .unwrap_or_else(|error| {
            tracing::warn!("cannot list the network interfaces for the TLS certificate: {error}");
            Vec::new()
        });
    names_for(&interfaces, &crate::machine_name::names())
}

fn names_for(interfaces: &[IpAddr], host_names: &[String]) -> Vec<Name> {
    let loopback = [IpAddr::V4(Ipv4Addr::LOCALHOST), IpAddr::V6(Ipv6Addr::LOCALHOST)];
    let addresses = loopback
        .into_iter()
        .chain(interfaces.iter().copied())
        .filter(|ip| match ip {
            IpAddr::V4(v4) => !v4.is_unspecified(),
            IpAddr::V6(v6) => !v6.is_unspecified() && !v6.is_unicast_link_local(),
        });
    let dns = std::iter::once("localhost".to_string()).chain(host_names.iter().cloned());
    let mut names: Vec<Name> = Vec::new();
    for name in addresses.map(Name::Address).chain(dns.map(Name::Dns)) {
        if !names.contains(&name) {
            names.push(name);
        }
    }
    names
}

/// Where the certificate and its key live: `tls/` in the configuration file's folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CertificateFiles {
    pub cert: PathBuf,
    pub key: PathBuf,
}

impl CertificateFiles {
    pub fn beside(config: &Path) -> CertificateFiles {
        let folder = match config.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent.join("tls"),
            _ => PathBuf::from("tls"),
        };
        CertificateFiles {
            cert: folder.join("cert.pem"),
            key: folder.join("key.pem"),
        }
    }

    /// The certificate chain and key to serve: the kept ones when they cover `names` and stay valid for a
    /// month, else new ones, written before they are used (the key first: a crash between the two writes
    /// leaves a pair that does not match, which the next start makes anew).
    pub fn load_or_make(
        &self,
        names: &[Name],
    ) -> Result<(Vec<CertificateDer<'static>>, PrivateKeyDer<'static>), CertificateError> {
        match self.load()? {
            Some((chain, key)) => match why_not_reusable(&chain, &key, names) {
                None => {
                    tracing::info!(path = %self.cert.display(), "HTTPS: reusing the certificate");
                    return Ok((chain, key));
                }
                Some(reason) => tracing::warn!(
                    path = %self.cert.display(),
                    "HTTPS: making a new certificate, phones will warn about it once more: {reason}"
                ),
            },
            None => tracing::info!(path = %self.cert.display(), "HTTPS: making the robot's certificate"),
        }
        let (cert_pem, key_pem) = make(names, VALIDITY_DAYS)?;
        write_atomically(&self.key, key_pem.as_bytes(), 0o600)?;
        write_atomically(&self.cert, cert_pem.as_bytes(), 0o644)?;
        let shown: Vec<String> = names.iter().map(Name::to_string).collect();
        tracing::info!(path = %self.cert.display(), names = %shown.join(", "), "HTTPS: certificate made");
        parse(&self.cert, cert_pem.as_bytes(), &self.key, key_pem.as_bytes())
    }

    /// The kept pair, `None` when either file is missing or is not PEM (then it is made anew); an error when a
    /// file exists but cannot be read (permissions: making a new one would hide the cause).
    fn load(&self) -> Result<Option<(Vec<CertificateDer<'static>>, PrivateKeyDer<'static>)>, CertificateError> {
        let (Some(cert), Some(key)) = (read_if_there(&self.cert)?, read_if_there(&self.key)?) else {
            return Ok(None);
        };
        match parse(&self.cert, &cert, &self.key, &key) {
            Ok(pair) => Ok(Some(pair)),
            Err(error) => {
                tracing::warn!("HTTPS: {error}; a new certificate replaces it");
                Ok(None)
            }
        }
    }
}

fn read_if_there(path: &Path) -> Result<Option<Vec<u8>>, CertificateError> {
    match std::fs::read(path) {
        Ok(bytes) => Ok(Some(bytes)),
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(CertificateError::Read {
            path: path.display().to_string(),
            source,
        }),
    }
}

type Pair = (Vec<CertificateDer<'static>>, PrivateKeyDer<'static>);

fn parse(cert_path: &Path, cert: &[u8], key_path: &Path, key: &[u8]) -> Result<Pair, CertificateError> {
    let invalid = |path: &Path, reason: String| CertificateError::Invalid {
        path: path.display().to_string(),
        reason,
    };
    let chain = CertificateDer::pem_slice_iter(cert)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|error| invalid(cert_path, error.to_string()))?;
    if chain.is_empty() {
        return Err(invalid(cert_path, "holds no certificate".into()));
    }
    let key = PrivateKeyDer::from_pem_slice(key).map_err(|error| invalid(key_path, error.to_string()))?;
    Ok((chain, key))
}

/// Why the kept pair cannot serve `names` any longer, if it cannot.
fn why_not_reusable(chain: &[CertificateDer<'static>], key: &PrivateKeyDer<'static>, names: &[Name]) -> Option<String> {
    let provider = super::provider();
    let Some(leaf) = chain.first() else {
        return Some("it holds no certificate".into());
    };
    if let Err(error) = rustls::sign::CertifiedKey::from_der(chain.to_vec(), key.clone_key(), &provider) {
        return Some(format!("the key does not fit the certificate ({error})"));
    }
    let cert = match webpki::EndEntityCert::try_from(leaf) {
        Ok(cert) => cert,
        Err(error) => return Some(format!("it cannot be read ({error:?})")),
    };
    let missing: Vec<String> = names
        .iter()
        .filter(|name| server_name(name).is_some_and(|server| cert.verify_is_valid_for_subject_name(&server).is_err()))
        .map(Name::to_string)
        .collect();
    if !missing.is_empty() {
        return Some(format!(
            "it does not cover {} (the machine's names or addresses changed)",
            missing.join(", ")
        ));
    }
    // Checked at a month from now against the chain's last certificate (itself, for the self-made one; a
    // school's intermediate for a real one): expired by then, or signed badly, it is made anew.
    let in_a_month = UnixTime::since_unix_epoch(Duration::from_secs(UnixTime::now().as_secs()) + RENEW_BEFORE);
    let last = chain.last().unwrap_or(leaf);
    let anchor = match webpki::anchor_from_trusted_cert(last) {
        Ok(anchor) => anchor,
        Err(error) => return Some(format!("it cannot be read ({error:?})")),
    };
    let between: &[CertificateDer<'static>] = if chain.len() > 2 {
        &chain[1..chain.len() - 1]
    } else {
        &[]
    };
    cert.verify_for_usage(
        provider.signature_verification_algorithms.all,
        &[anchor],
        between,
        in_a_month,
        webpki::KeyUsage::server_auth(),
        None,
        None,
    )
    .err()
    .map(|error| format!("it is not valid a month from now ({error:?})"))
}

fn server_name(name: &Name) -> Option<ServerName<'static>> {
    match name {
        Name::Address(ip) => Some(ServerName::IpAddress((*ip).into())),
        // A host name no DNS name can be (an underscore) is not asked of the certificate.
        Name::Dns(dns) => ServerName::try_from(dns.clone()).ok(),
    }
}

/// A new self-signed certificate for `names`, valid `days` from now, and its key, as PEM: for a TLS server.
fn make(names: &[Name], days: i64) -> Result<(String, String), CertificateError> {
    let fail = |error: rcgen::Error| CertificateError::Make(error.to_string());
    let mut params = rcgen::CertificateParams::default();
    for name in names {
        let san = match name {
            Name::Address(ip) => rcgen::SanType::IpAddress(*ip),
            Name::Dns(dns) => match rcgen::string::Ia5String::try_from(dns.as_str()) {
                Ok(text) => rcgen::SanType::DnsName(text),
                Err(_) => continue,
            },
        };
        params.subject_alt_names.push(san);
    }
    let mut subject = rcgen::DistinguishedName::new();
    subject.push(rcgen::DnType::OrganizationName, "cablebot");
    let common = match crate::machine_name::host_name() {
        Some(host) => format!("cablebot on {host}"),
        None => "cablebot".to_string(),
    };
    subject.push(rcgen::DnType::CommonName, common);
    params.distinguished_name = subject;
    params.extended_key_usages = vec![rcgen::ExtendedKeyUsagePurpose::ServerAuth];
    // A day back: a phone whose clock is a little behind still takes it.
    let now = time::OffsetDateTime::now_utc();
    params.not_before = now - time::Duration::days(1);
    params.not_after = now + time::Duration::days(days);
    // P-256: the curve every phone's TLS takes.
    let key = rcgen::KeyPair::generate_for(&rcgen::PKCS_ECDSA_P256_SHA256).map_err(fail)?;
    let cert = params.self_signed(&key).map_err(fail)?;
    Ok((cert.pem(), key.serialize_pem()))
}

/// Writes `bytes` to `path` as the configuration is written: a temporary file in the same folder (made with
/// `mode` before any byte is in it), flushed, renamed over the old one.
fn write_atomically(path: &Path, bytes: &[u8], mode: u32) -> Result<(), CertificateError> {
    let fail = |source: std::io::Error| CertificateError::Write {
        path: path.display().to_string(),
        source,
    };
    let folder = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(folder).map_err(fail)?;
    let mut builder = tempfile::Builder::new();
    builder.prefix(".cablebot-tls.").suffix(".tmp");
    // The key is never readable by others, not even for the moment before the rename.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(mode));
    }
    #[cfg(not(unix))]
    let _ = mode;
    let mut file = builder.tempfile_in(folder).map_err(fail)?;
    file.write_all(bytes).map_err(fail)?;
    file.as_file().sync_all().map_err(fail)?;
    file.persist(path).map_err(|error| fail(error.error))?;
    if let Ok(dir) = std::fs::File::open(folder) {
        let _ = dir.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("cablebot-tls-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn ip(text: &str) -> IpAddr {
        text.parse().expect("an address")
    }

    #[test]
    fn the_names_are_the_loopbacks_the_lan_addresses_localhost_and_the_host_names() {
        let names = names_for(
            &[ip("127.0.0.1"), ip("192.168.1.23"), ip("fe80::1"), ip("2001:db8::23")],
            &["robot".into(), "robot.local".into()],
        );
        let shown: Vec<String> = names.iter().map(Name::to_string).collect();
        assert_eq!(
            shown,
            [
                "127.0.0.1",
                "::1",
                "192.168.1.23",
                "2001:db8::23",
                "localhost",
                "robot",
                "robot.local"
            ]
        );
    }

    #[test]
    fn a_certificate_is_made_once_kept_and_made_anew_when_an_address_is_not_covered() {
        let files = CertificateFiles::beside(&folder("reuse").join("cablebot.toml"));
        let classroom = names_for(&[ip("192.168.1.23")], &["robot".into()]);
        let (first, _) = files.load_or_make(&classroom).expect("made");
        assert_eq!(files.load_or_make(&classroom).expect("kept").0, first);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&files.key).expect("key written").permissions().mode();
            assert_eq!(mode & 0o777, 0o600);
        }
        // Another network: the new address is not in the kept certificate.
        let elsewhere = names_for(&[ip("10.0.0.5")], &["robot".into()]);
        let (second, _) = files.load_or_make(&elsewhere).expect("made anew");
        assert_ne!(second, first);
        assert!(why_not_reusable(&second, &files.load().expect("read").expect("kept").1, &elsewhere).is_none());
        // A file that is not PEM is replaced too.
        std::fs::write(&files.cert, "not a certificate").expect("written");
        let (third, _) = files.load_or_make(&elsewhere).expect("made anew");
        assert_ne!(third, second);
    }

    #[test]
    fn a_certificate_that_expires_within_a_month_is_made_anew() {
        let files = CertificateFiles::beside(&folder("expiring").join("cablebot.toml"));
        let names = names_for(&[], &[]);
        let (cert, key) = make(&names, 10).expect("made");
        write_atomically(&files.key, key.as_bytes(), 0o600).expect("written");
        write_atomically(&files.cert, cert.as_bytes(), 0o644).expect("written");
        let (kept, kept_key) = files.load().expect("read").expect("there");
        let reason = why_not_reusable(&kept, &kept_key, &names).expect("not reusable");
        assert!(reason.contains("a month from now"), "{reason}");
        let (made, _) = files.load_or_make(&names).expect("made anew");
        assert_ne!(made, kept);
        assert!(why_not_reusable(&made, &files.load().expect("read").expect("there").1, &names).is_none());
    }

    #[cfg(unix)]
    #[test]
    fn a_certificate_that_cannot_be_written_names_the_file_and_the_reason() {
        let dir = folder("unwritable");
        std::fs::create_dir_all(&dir).expect("dir");
        // `tls` points nowhere: nothing to read, and no folder can be made there (even as root).
        std::os::unix::fs::symlink(dir.join("nowhere"), dir.join("tls")).expect("symlink");
        let files = CertificateFiles::beside(&dir.join("cablebot.toml"));
        let error = files.load_or_make(&names_for(&[], &[])).expect_err("cannot write");
        let text = error.to_string();
        assert!(matches!(error, CertificateError::Write { .. }), "{text}");
        assert!(text.contains(&files.key.display().to_string()), "{text}");
        assert!(text.contains("os error"), "{text}");
    }

    #[test]
    fn a_folder_that_cannot_be_made_is_named_with_the_reason() {
        let dir = folder("blocked");
        std::fs::create_dir_all(&dir).expect("dir");
        // A file where the `tls` folder should be.
        std::fs::write(dir.join("tls"), "").expect("file");
        let files = CertificateFiles::beside(&dir.join("cablebot.toml"));
        let error = files.load_or_make(&names_for(&[], &[])).expect_err("cannot write");
        let text = error.to_string();
        assert!(text.contains(&dir.join("tls").display().to_string()), "{text}");
        assert!(text.to_lowercase().contains("not a directory"), "{text}");
    }
}
