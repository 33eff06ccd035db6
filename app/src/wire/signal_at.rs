//! A platform phone's signal edge with when the server saw it: `{"signal": "bump", "t_ms": 1520.0,
//! "magnitude_m_s2": 4.2, "at_ms": 81234.0}`, the event stream's `platform_signal`.

use cablebot_shared::sensors::Signal;
use cablebot_shared::tagged::{Error, Value};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SignalAt {
    #[serde(flatten)]
    pub signal: Signal,
    /// On the server's clock (ms).
    pub at_ms: f64,
}

/// Read by hand: serde's derive of a `flatten` buffers the object first (`cablebot_shared::tagged`).
impl<'de> Deserialize<'de> for SignalAt {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        fn decode(value: Value) -> Result<SignalAt, Error> {
            #[derive(Deserialize)]
            struct At {
                at_ms: f64,
            }
            let At { at_ms } = At::deserialize(&value)?;
            Ok(SignalAt {
                signal: Signal::deserialize(value)?,
                at_ms,
            })
        }
        cablebot_shared::tagged::through_value(deserializer, decode)
    }
}
