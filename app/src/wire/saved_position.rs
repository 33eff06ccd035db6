//! A position remembered under a name ("Save!"), with the cable lengths it had.

use cablebot_shared::Vec3;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SavedPosition {
    pub name: String,
    /// Platform point, metres.
    pub position: [f64; 3],
    /// Cable lengths at that point, metres, A first.
    pub lengths: Vec<f64>,
}

impl SavedPosition {
    pub fn point(&self) -> Vec3 {
        Vec3::new(self.position[0], self.position[1], self.position[2])
    }

    /// Checks entry `index` of `positions`: a name, finite numbers, one length per coil.
    pub fn validate(&self, index: usize, coils: usize) -> Result<(), String> {
        let field = |what: &str| format!("positions[{index}].{what}");
        if self.name.trim().is_empty() {
            return Err(format!("{} is empty", field("name")));
        }
        for (axis, value) in ["x", "y", "z"].iter().zip(self.position) {
            if !value.is_finite() {
                return Err(format!("{} is not a finite number", field(&format!("position.{axis}"))));
            }
        }
        if self.lengths.len() != coils {
            return Err(format!(
                "{} has {} entries, one per coil ({coils}) expected",
                field("lengths"),
                self.lengths.len()
            ));
        }
        if let Some(bad) = self.lengths.iter().position(|l| !l.is_finite()) {
            return Err(format!("{} is not a finite number", field(&format!("lengths[{bad}]"))));
        }
        Ok(())
    }
}
