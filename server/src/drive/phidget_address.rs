//! Where a coil's stepper is plugged: what a Phidget channel is matched on when it opens. Always compiled, so
//! a configuration file with Phidget addresses loads in any build.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The addressing of one stepper channel, as the configuration file holds it for each coil.
///
/// A field left out matches any board (`serial`, `hub_port`) or takes the usual value (`channel` 0,
/// `is_hub_port_device` false). For a VINT board (STC100x) the serial is the VINT hub's and `hub_port` the port
/// the board is plugged into; for a USB 1063 leave `hub_port` out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhidgetAddress {
    /// Device serial number (the VINT hub's for a VINT board); `None` = any.
    pub serial: Option<i32>,
    /// VINT hub port; `None` = any.
    pub hub_port: Option<i32>,
    /// Channel index on the board (0 on every stepper board).
    pub channel: i32,
    /// True only to open a VINT hub port itself as the device (not for STC boards).
    pub is_hub_port_device: bool,
}

impl PhidgetAddress {
    /// Board `serial`, any hub port, channel 0 (a USB 1063).
    pub const fn usb(serial: i32) -> Self {
        PhidgetAddress {
            serial: Some(serial),
            hub_port: None,
            channel: 0,
            is_hub_port_device: false,
        }
    }

    /// A VINT board on port `hub_port` of hub `serial`, channel 0 (an STC100x).
    pub const fn vint(serial: i32, hub_port: i32) -> Self {
        PhidgetAddress {
            serial: Some(serial),
            hub_port: Some(hub_port),
            channel: 0,
            is_hub_port_device: false,
        }
    }
}

impl fmt::Display for PhidgetAddress {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.serial {
            Some(serial) => write!(f, "serial {serial}")?,
            None => write!(f, "any serial")?,
        }
        if let Some(port) = self.hub_port {
            write!(f, ", hub port {port}")?;
        }
        write!(f, ", channel {}", self.channel)
    }
}
