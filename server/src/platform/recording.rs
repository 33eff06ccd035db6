//! A recorded run for a worksheet: one row per accepted sample of the platform phone — time, the measured
//! acceleration without gravity, the planner's commanded one — in the robot's axes when the phone was aligned
//! at the start (else in the phone's), written as CSV by `write_csv` (docs/PLATFORM_PHONE.md, "CSV export").

use cablebot_app::wire::{PlatformFrame, PlatformRecording};
use cablebot_shared::sensors::{write_csv, RecordedRow};
use cablebot_shared::Vec3;
use nalgebra::Rotation3;

/// The longest recording (s at the largest sample rate): then it stops by itself, `full`.
pub const MAX_RECORD_S: usize = 600;

#[derive(Debug, Default)]
pub struct Recording {
    pub on: bool,
    /// The alignment's rotation when it started (none: the phone's axes).
    rotation: Option<Rotation3<f64>>,
    /// The server time of the first row (ms).
    first_ms: Option<f64>,
    rows: Vec<RecordedRow>,
    most: usize,
    full: bool,
}

impl Recording {
    /// A new recording, of at most `most` rows.
    pub fn start(rotation: Option<Rotation3<f64>>, most: usize) -> Self {
        Self {
            on: true,
            rotation,
            most,
            ..Self::default()
        }
    }

    pub fn stop(&mut self) {
        self.on = false;
    }

    /// One sample taken at `at_ms` (server clock): measured (phone frame) and commanded (robot frame).
    pub fn push(&mut self, at_ms: f64, measured_phone: Vec3, commanded: Vec3) {
        if !self.on {
            return;
        }
        if self.rows.len() >= self.most {
            self.on = false;
            self.full = true;
            return;
        }
        let first = *self.first_ms.get_or_insert(at_ms);
        self.rows.push(RecordedRow {
            t_s: (at_ms - first) / 1000.0,
            measured_m_s2: self
                .rotation
                .map_or(measured_phone, |rotation| rotation * measured_phone),
            commanded_m_s2: commanded,
        });
    }

    pub fn csv(&self) -> String {
        write_csv(&self.rows)
    }

    pub fn summary(&self) -> PlatformRecording {
        PlatformRecording {
            on: self.on,
            rows: self.rows.len(),
            duration_s: self.rows.last().map_or(0.0, |row| row.t_s),
            frame: if self.rotation.is_some() {
                PlatformFrame::Robot
            } else {
                PlatformFrame::Phone
            },
            full: self.full,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_timed_from_the_first_turned_by_the_alignment_and_stop_when_full() {
        let quarter = Rotation3::from_axis_angle(&Vec3::z_axis(), std::f64::consts::FRAC_PI_2);
        let mut r = Recording::start(Some(quarter), 2);
        r.push(1000.0, Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.2, 0.0, 0.0));
        r.push(1016.5, Vec3::new(0.0, 0.0, 0.0), Vec3::zeros());
        r.push(1033.0, Vec3::new(0.0, 0.0, 0.0), Vec3::zeros());
        let s = r.summary();
        assert_eq!((s.on, s.rows, s.full, s.frame), (false, 2, true, PlatformFrame::Robot));
        let csv = r.csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 3);
        let first: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
        // The phone's x is the robot's y after a quarter turn about z.
        assert_eq!(first[0], 0.0);
        assert!(first[1].abs() < 1e-12 && (first[2] - 1.0).abs() < 1e-12, "{first:?}");
        assert_eq!(first[4], 0.2);
        assert!(lines[2].starts_with("0.0165,"), "{}", lines[2]);
        // Stopped, it records nothing more.
        let mut stopped = Recording::start(None, 10);
        stopped.stop();
        stopped.push(0.0, Vec3::zeros(), Vec3::zeros());
        assert_eq!(stopped.summary().rows, 0);
    }
}
