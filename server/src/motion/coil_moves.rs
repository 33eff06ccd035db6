//! One coil at a time: winding or unwinding it by drum turns, running it until STOP (calibrating by hand),
//! zeroing it at its cable mark, and giving every coil that lost its zero its last known length.

use super::coils::Coil;
use super::error::{drive_error, invalid, not_ready, turning, MotionError};
use super::handle::MotionHandle;
use crate::drive::DriveStatus;
use cablebot_app::wire::{MotionName, Said, Started};
use cablebot_shared::{coil_name, RobotDesign};

#[derive(Clone)]
pub struct CoilMoves {
    handle: MotionHandle,
}

impl CoilMoves {
    pub(super) fn new(handle: MotionHandle) -> Self {
        Self { handle }
    }

    /// Winds (`turns` > 0) or unwinds (`turns` < 0) one coil by a number of drum turns; the others hold.
    pub async fn step(&self, coil: &str, turns: f64) -> Result<Started, MotionError> {
        if !turns.is_finite() || turns == 0.0 || turns.abs() > 1000.0 {
            return Err(invalid("turns", Said::Turns));
        }
        let (index, coil, status) = self.attached_coil(coil)?;
        let counts = coil.counts_for_turns(turns);
        let lease = self.handle.begin(MotionName::StepCoil {
            coil: coil.name.clone(),
            turns,
        })?;
        let duration = counts.abs() / coil.single_speed(self.handle.limits());
        lease
            .turn_coil_to(index, status.position + counts)
            .await
            .map_err(|error| drive_error(coil, error))?;
        let started = lease.started(duration, None);
        tokio::spawn(async move {
            let outcome = lease.wait_for_coils(&[index]).await;
            lease.finish(outcome);
        });
        Ok(started)
    }

    /// Runs one coil continuously (calibration) until the emergency stop.
    pub async fn run(&self, coil: &str, wind: bool) -> Result<Started, MotionError> {
        let (index, coil, _) = self.attached_coil(coil)?;
        let lease = self.handle.begin(MotionName::RunCoil {
            coil: coil.name.clone(),
            wind,
        })?;
        lease
            .run_coil(index, wind)
            .await
            .map_err(|error| drive_error(coil, error))?;
        let started = lease.started(0.0, None);
        tokio::spawn(async move {
            let outcome = lease.wait_for_coils(&[index]).await;
            lease.finish(outcome);
        });
        Ok(started)
    }

    /// Zeroes a coil: its cable mark is at the exit, so its length is the winch's home length l₀.
    pub async fn zero(&self, coil: &str) -> Result<(), MotionError> {
        let index = self.coil_index(coil)?;
        let coil = &self.handle.coils()[index];
        let _held = self.handle.exclusive(MotionName::ZeroCoil {
            coil: coil.name.clone(),
        })?;
        let status = coil.drive.status();
        if status.moving {
            return Err(turning(coil));
        }
        let count = coil
            .winch
            .length_to_steps(coil.winch.home_length_m)
            .map_err(|error| invalid(&format!("winch {}", coil.name), error.to_string()))?;
        coil.drive.zero(count).await.map_err(|error| drive_error(coil, error))?;
        self.handle.remember_lengths()?;
        Ok(())
    }

    /// Gives every attached coil that lost its zero its last known cable length (as zeroing does with the
    /// mark's length): after a restart or a re-plug, when the drums did not turn meanwhile, no re-zero is
    /// needed. Returns the names of the restored coils and the lengths used.
    pub async fn restore_lengths(&self) -> Result<(Vec<String>, Vec<f64>), MotionError> {
        let _held = self.handle.exclusive(MotionName::RestoreLengths)?;
        let Some(lengths) = self.handle.config().get().last_lengths else {
            return Err(not_ready("last_lengths", Said::LastLengthsUnknown));
        };
        let design = self.handle.design();
        let mut orders = Vec::new();
        for ((coil, &length), winch) in self.handle.coils().iter().zip(&lengths).zip(design.winches()) {
            let status = coil.drive.status();
            if !status.attached || status.zeroed {
                continue;
            }
            if status.moving {
                return Err(turning(coil));
            }
            let count = winch
                .length_to_steps(length)
                .map_err(|error| invalid("last_lengths", error.to_string()))?;
            orders.push((coil, count));
        }
        if orders.is_empty() {
            return Err(not_ready("coils", Said::NothingToRestore));
        }
        let mut restored = Vec::new();
        for (coil, count) in orders {
            coil.drive.zero(count).await.map_err(|error| drive_error(coil, error))?;
            restored.push(coil.name.clone());
        }
        tracing::info!(coils = ?restored, ?lengths, "last cable lengths restored");
        self.handle.publish_state();
        self.handle.remember_lengths()?;
        Ok((restored, lengths))
    }

    fn coil_index(&self, coil: &str) -> Result<usize, MotionError> {
        let coils = self.handle.coils();
        coils
            .iter()
            .position(|c| c.name.eq_ignore_ascii_case(coil))
            .ok_or_else(|| {
                let names: Vec<_> = (0..coils.len()).map(|i| coil_name(i).to_string()).collect();
                MotionError::NotFound {
                    field: "coil".into(),
                    said: Said::NoCoil {
                        coil: coil.into(),
                        coils: names.join(", "),
                    },
                }
            })
    }

    /// The coil named `coil`, if its board answers, with its index and status.
    fn attached_coil(&self, coil: &str) -> Result<(usize, &Coil, DriveStatus), MotionError> {
        let index = self.coil_index(coil)?;
        let coil = &self.handle.coils()[index];
        let status = coil.drive.status();
        if !status.attached {
            return Err(not_ready(
                &coil.name,
                Said::CoilNotReady {
                    coil: coil.name.clone(),
                    fault: crate::drive::status_fault(status.error.as_deref()),
                },
            ));
        }
        Ok((index, coil, status))
    }
}
