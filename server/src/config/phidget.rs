//! The `[phidget]` table: where each coil's stepper board is plugged, and how the backend treats the boards.
//! Only `--backend phidget` reads it; any build loads it.

use crate::drive::PhidgetAddress;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhidgetConfig {
    /// One address per coil, A first (`[[phidget.coils]]`). Empty: coil A on port 0 of any VINT hub, B on
    /// port 1, and so on (STC100x boards on one hub).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub coils: Vec<PhidgetAddress>,
    /// How long the start waits for each board before going on without it, milliseconds.
    pub open_timeout_ms: u64,
    /// Failsafe time of the boards that have one (STC100x), milliseconds; 0 turns it off. If the server stops
    /// feeding it, the board releases its motor.
    pub failsafe_ms: u64,
}

impl Default for PhidgetConfig {
    fn default() -> Self {
        Self {
            coils: Vec::new(),
            open_timeout_ms: 500,
            failsafe_ms: 1000,
        }
    }
}

impl PhidgetConfig {
    /// The address of every coil: the configured ones, or hub ports 0, 1, … of any VINT hub.
    pub fn addresses(&self, coils: usize) -> Vec<PhidgetAddress> {
        if !self.coils.is_empty() {
            return self.coils.clone();
        }
        (0..coils)
            .map(|port| PhidgetAddress {
                hub_port: i32::try_from(port).ok(),
                ..PhidgetAddress::default()
            })
            .collect()
    }

    /// Checks the table against the number of coils; the error names the key.
    pub fn validate(&self, coils: usize) -> Result<(), String> {
        if !self.coils.is_empty() && self.coils.len() != coils {
            return Err(format!(
                "phidget.coils has {} entries, one per coil ({coils}) expected",
                self.coils.len()
            ));
        }
        for (i, address) in self.coils.iter().enumerate() {
            if address.channel < 0 || address.hub_port.is_some_and(|port| port < 0) {
                return Err(format!("phidget.coils[{i}]: channel and hub_port must not be negative"));
            }
        }
        if !(1..=60_000).contains(&self.open_timeout_ms) {
            return Err("phidget.open_timeout_ms must be between 1 and 60000".into());
        }
        if self.failsafe_ms != 0 && !(500..=30_000).contains(&self.failsafe_ms) {
            return Err("phidget.failsafe_ms must be 0 (off) or between 500 and 30000".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_addresses_the_coils_are_on_the_ports_of_one_hub() {
        let config = PhidgetConfig::default();
        let addresses = config.addresses(4);
        assert_eq!(addresses.len(), 4);
        assert_eq!(addresses[2].hub_port, Some(2));
        assert_eq!(addresses[2].serial, None);
        assert!(config.validate(4).is_ok());
    }

    #[test]
    fn addresses_read_from_the_file_and_must_be_one_per_coil() {
        let config: PhidgetConfig =
            toml::from_str("[[coils]]\nserial = 1\n[[coils]]\nserial = 2\n[[coils]]\nserial = 3\n").expect("valid");
        assert_eq!(config.addresses(3)[1], PhidgetAddress::usb(2));
        assert!(config.validate(3).is_ok());
        let error = config.validate(4).unwrap_err();
        assert!(error.contains("phidget.coils"), "{error}");
        let bad = PhidgetConfig {
            failsafe_ms: 100,
            ..PhidgetConfig::default()
        };
        assert!(bad.validate(4).unwrap_err().contains("failsafe_ms"));
    }
}
