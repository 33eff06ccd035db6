//! Who may move the robot (web layer): client identities, the teacher's sessions, the student device that was
//! handed control, and the limit on PIN attempts. Enforced for every request by [`access::layer`].
//!
//! Without a `teacher_pin` in the configuration everyone may do everything (demo mode). With one, a client is
//! a viewer unless it carries a teacher session cookie, or is the one device the teacher handed control to.

pub mod access;
mod cookies;
mod limiter;
pub(crate) mod token;

pub use cookies::{get as cookie, CLIENT_COOKIE, TEACHER_COOKIE};
pub use limiter::Limited;

use cablebot_app::wire::{ClientInfo, Role};
use limiter::AttemptLimiter;
use std::collections::HashMap;
use std::net::IpAddr;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// A device counts as connected this long after its last request or event-stream message.
pub const SEEN_WITHIN: Duration = Duration::from_secs(10);
/// Clients not seen for this long are forgotten (the driver excepted).
const FORGET_AFTER: Duration = Duration::from_secs(600);
/// At most this many clients are remembered; the longest unseen go first.
const MAX_CLIENTS: usize = 500;
/// A teacher session ends by itself after this long.
const TEACHER_SESSION: Duration = Duration::from_secs(12 * 3600);

/// The request's client, put into the request's extensions by the access layer.
#[derive(Debug, Clone)]
pub struct Client {
    /// The public id (`c-…`), safe to show to others.
    pub id: String,
    pub role: Role,
    /// The address it connects from.
    pub ip: IpAddr,
}

#[derive(Debug)]
struct Known {
    id: String,
    name: Option<String>,
    ip: IpAddr,
    seen: Instant,
}

#[derive(Debug, Default)]
struct Registry {
    /// By secret cookie token.
    clients: HashMap<String, Known>,
    /// Teacher session tokens, with when each started.
    teachers: HashMap<String, Instant>,
    /// Public id of the device that was handed control.
    driver: Option<String>,
    attempts: AttemptLimiter,
}

/// Shared by every request; cheap to clone.
#[derive(Debug, Clone, Default)]
pub struct Sessions {
    registry: Arc<Mutex<Registry>>,
}

impl Sessions {
    fn registry(&self) -> MutexGuard<'_, Registry> {
        self.registry.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// The client of a request: known by its cookie token, or new. Returns its public id and the token to set
    /// as cookie when it is new.
    pub fn identify(&self, token: Option<&str>, ip: IpAddr) -> (String, Option<String>) {
        let mut registry = self.registry();
        let now = Instant::now();
        if let Some(token) = token.filter(|token| token::is_well_formed(token)) {
            if let Some(known) = registry.clients.get_mut(token) {
                known.seen = now;
                known.ip = ip;
                return (known.id.clone(), None);
            }
            // A token from before a restart: the same device, a new public id.
            let id = registry.insert(token.to_string(), ip, now);
            return (id, None);
        }
        let token = token::new();
        let id = registry.insert(token.clone(), ip, now);
        (id, Some(token))
    }

    /// Marks the client with public id `id` as seen now (the event stream calls it while connected).
    pub fn touch(&self, id: &str) {
        let mut registry = self.registry();
        if let Some(known) = registry.clients.values_mut().find(|known| known.id == id) {
            known.seen = Instant::now();
        }
    }

    /// Whether `token` is a live teacher session.
    pub fn is_teacher(&self, token: Option<&str>) -> bool {
        let Some(token) = token else { return false };
        let mut registry = self.registry();
        registry
            .teachers
            .retain(|_, started| started.elapsed() < TEACHER_SESSION);
        registry.teachers.contains_key(token)
    }

    /// The role of a client, given whether a PIN is set and whether it carries a teacher session.
    pub fn role(&self, pin_set: bool, teacher: bool, id: &str) -> Role {
        if !pin_set {
            Role::Demo
        } else if teacher {
            Role::Teacher
        } else if self.registry().driver.as_deref() == Some(id) {
            Role::Driver
        } else {
            Role::Viewer
        }
    }

    /// Checks a PIN attempt from `ip` against `pin`: a new teacher session token, or why not.
    pub fn unlock(&self, ip: IpAddr, attempt: &str, pin: &str) -> Result<String, Unlock> {
        let mut registry = self.registry();
        registry.attempts.check(ip).map_err(Unlock::Limited)?;
        if !same(attempt.as_bytes(), pin.as_bytes()) {
            registry.attempts.failed(ip);
            return Err(Unlock::Wrong {
                left: registry.attempts.left(ip),
            });
        }
        registry.attempts.succeeded(ip);
        let token = token::new();
        registry.teachers.insert(token.clone(), Instant::now());
        Ok(token)
    }

    /// Ends the teacher session of `token`, if it is one.
    pub fn lock(&self, token: &str) -> bool {
        self.registry().teachers.remove(token).is_some()
    }

    /// Gives control to the connected client `id`; returns it.
    pub fn hand(&self, id: &str) -> Option<ClientInfo> {
        let mut registry = self.registry();
        let found = registry
            .clients
            .values()
            .any(|known| known.id == id && known.seen.elapsed() < SEEN_WITHIN);
        if !found {
            return None;
        }
        registry.driver = Some(id.to_string());
        drop(registry);
        self.client(id, None)
    }

    /// Takes control back; returns the device that had it.
    pub fn take(&self) -> Option<String> {
        self.registry().driver.take()
    }

    pub fn set_name(&self, id: &str, name: &str) {
        let mut registry = self.registry();
        if let Some(known) = registry.clients.values_mut().find(|known| known.id == id) {
            known.name = Some(name.to_string());
        }
    }

    /// The device that has control, if any.
    pub fn driver(&self) -> Option<String> {
        self.registry().driver.clone()
    }

    /// One client's public description; `asking` is the id of the client that asks.
    pub fn client(&self, id: &str, asking: Option<&str>) -> Option<ClientInfo> {
        let registry = self.registry();
        let known = registry.clients.values().find(|known| known.id == id)?;
        Some(registry.describe(known, asking))
    }

    /// Every client seen within [`SEEN_WITHIN`], most recently seen first.
    pub fn connected(&self, asking: &str) -> Vec<ClientInfo> {
        let registry = self.registry();
        let mut list: Vec<(&Known, ClientInfo)> = registry
            .clients
            .values()
            .filter(|known| known.seen.elapsed() < SEEN_WITHIN)
            .map(|known| (known, registry.describe(known, Some(asking))))
            .collect();
        list.sort_by_key(|(known, _)| std::cmp::Reverse(known.seen));
        list.into_iter().map(|(_, info)| info).collect()
    }
}

impl Registry {
    fn insert(&mut self, token: String, ip: IpAddr, now: Instant) -> String {
        let driver = self.driver.clone();
        self.clients
            .retain(|_, known| known.seen.elapsed() < FORGET_AFTER || Some(&known.id) == driver.as_ref());
        while self.clients.len() >= MAX_CLIENTS {
            let oldest = self
                .clients
                .iter()
                .filter(|(_, known)| Some(&known.id) != driver.as_ref())
                .min_by_key(|(_, known)| known.seen)
                .map(|(token, _)| token.clone());
            match oldest {
                Some(oldest) => self.clients.remove(&oldest),
                None => break,
            };
        }
        let id = format!("c-{}", &token::new()[..8]);
        self.clients.insert(
            token,
            Known {
                id: id.clone(),
                name: None,
                ip,
                seen: now,
            },
        );
        id
    }

    /// Roles in the list say demo, driver or viewer: a teacher is known by its session, not by its device.
    fn describe(&self, known: &Known, asking: Option<&str>) -> ClientInfo {
        ClientInfo {
            id: known.id.clone(),
            name: known.name.clone(),
            ip: known.ip.to_string(),
            role: if self.driver.as_deref() == Some(known.id.as_str()) {
                Role::Driver
            } else {
                Role::Viewer
            },
            last_seen_s: known.seen.elapsed().as_secs_f64(),
            you: asking == Some(known.id.as_str()),
        }
    }
}

/// Why an unlock failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Unlock {
    /// The PIN is wrong; `left` attempts remain in this minute.
    Wrong { left: usize },
    /// Too many wrong attempts from this address.
    Limited(Limited),
}

/// Compares in time independent of where the first difference is.
fn same(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::net::Ipv4Addr;

    const IP: IpAddr = IpAddr::V4(Ipv4Addr::LOCALHOST);

    #[test]
    fn a_client_keeps_its_id_with_its_cookie_and_only_the_handed_device_drives() {
        let sessions = Sessions::default();
        let (id, token) = sessions.identify(None, IP);
        let token = token.expect("a new client gets a cookie");
        assert_eq!(sessions.identify(Some(&token), IP), (id.clone(), None));
        let (other, _) = sessions.identify(None, IP);
        assert_ne!(id, other);
        assert_eq!(sessions.role(true, false, &id), Role::Viewer);
        assert!(sessions.hand(&id).is_some());
        assert_eq!(sessions.role(true, false, &id), Role::Driver);
        assert_eq!(sessions.role(true, false, &other), Role::Viewer);
        assert_eq!(sessions.role(false, false, &other), Role::Demo);
        assert!(sessions.hand("c-nobody").is_none());
        assert_eq!(sessions.take(), Some(id.clone()));
        assert_eq!(sessions.role(true, false, &id), Role::Viewer);
    }

    #[test]
    fn the_pin_opens_a_teacher_session_that_lock_ends() {
        let sessions = Sessions::default();
        assert_eq!(sessions.unlock(IP, "1234", "4321"), Err(Unlock::Wrong { left: 4 }));
        let token = sessions.unlock(IP, "4321", "4321").expect("right PIN");
        assert!(sessions.is_teacher(Some(&token)));
        assert!(!sessions.is_teacher(Some("forged")));
        assert!(sessions.lock(&token));
        assert!(!sessions.is_teacher(Some(&token)));
    }

    #[test]
    fn comparison_needs_every_byte() {
        assert!(same(b"2468", b"2468"));
        assert!(!same(b"2468", b"2469"));
        assert!(!same(b"2468", b"24680"));
    }
}
