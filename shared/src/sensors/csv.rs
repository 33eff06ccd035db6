//! A recorded run as CSV for a worksheet: one line per sample, time and the measured and commanded
//! accelerations in the robot's frame. Comma-separated with a dot for decimals (what spreadsheets import
//! in any locale through their CSV dialog), numbers written in Rust's shortest exact form, so reading the
//! file back gives the same numbers.

use std::fmt::Write;

use serde::{Deserialize, Serialize};

use crate::point::Vec3;

/// The first line of the file.
pub const CSV_HEADER: &str =
    "t_s,measured_x_m_s2,measured_y_m_s2,measured_z_m_s2,commanded_x_m_s2,commanded_y_m_s2,commanded_z_m_s2";

/// One line of a recorded run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RecordedRow {
    /// Time since the start of the recording (s).
    pub t_s: f64,
    /// Measured acceleration without gravity, robot frame (m/s²).
    pub measured_m_s2: Vec3,
    /// Commanded acceleration, robot frame (m/s²).
    pub commanded_m_s2: Vec3,
}

/// The whole file: the header, then one line per row, each ended by a newline.
pub fn write_csv(rows: &[RecordedRow]) -> String {
    // About 7 numbers of ~20 characters per line.
    let mut out = String::with_capacity(CSV_HEADER.len() + 1 + rows.len() * 140);
    out.push_str(CSV_HEADER);
    out.push('\n');
    for r in rows {
        let (m, c) = (&r.measured_m_s2, &r.commanded_m_s2);
        // Writing to a String cannot fail.
        let _ = writeln!(out, "{},{},{},{},{},{},{}", r.t_s, m.x, m.y, m.z, c.x, c.y, c.z);
    }
    out
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::super::noise::Noise;
    use super::*;

    /// A plain reader, as a worksheet script would write one.
    fn read(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(str::to_owned).collect();
        let rows = lines
            .map(|l| l.split(',').map(|f| f.parse::<f64>().unwrap()).collect())
            .collect();
        (header, rows)
    }

    #[test]
    fn a_run_reads_back_to_the_same_numbers() {
        let mut n = Noise::new(5);
        let rows: Vec<RecordedRow> = (0..500)
            .map(|k| RecordedRow {
                t_s: k as f64 / 60.0,
                measured_m_s2: n.normal_vector(0.3),
                commanded_m_s2: if k % 3 == 0 {
                    Vec3::zeros()
                } else {
                    n.normal_vector(1e-7)
                },
            })
            .collect();
        let text = write_csv(&rows);
        assert!(text.ends_with('\n'));
        let (header, back) = read(&text);
        assert_eq!(header.len(), 7);
        assert_eq!(header[0], "t_s");
        assert_eq!(header[4], "commanded_x_m_s2");
        assert_eq!(back.len(), rows.len());
        for (r, b) in rows.iter().zip(&back) {
            let m = &r.measured_m_s2;
            let c = &r.commanded_m_s2;
            assert_eq!(b, &vec![r.t_s, m.x, m.y, m.z, c.x, c.y, c.z]);
        }
        assert_eq!(write_csv(&[]), format!("{CSV_HEADER}\n"));
    }
}
