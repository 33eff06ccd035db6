//! The platform phone's sensors, without I/O: the samples a phone sends, their validation, the last
//! minute of them, the derived signals (bump, tilt, shake), the alignment of the phone's axes with the
//! robot's, the planner's commanded acceleration to compare with, a simulated phone and the CSV export.
//! The server runs the hub with it; the browser can run the same code compiled to WASM.

pub mod align;
pub mod align_plan;
pub mod clock;
pub mod commanded;
pub mod config;
pub mod csv;
pub mod detector;
pub mod detector_config;
pub mod filter;
pub mod noise;
pub mod rate_limit;
pub mod refusal;
pub mod ring;
pub mod sample;
#[cfg(test)]
mod scenarios;
pub mod signal;
pub mod sim_phone;
pub mod stream;
pub mod validator;

pub use align::{align, AlignOptions, AlignRefusal, Alignment, AlignmentPair};
pub use align_plan::{align_moves, AlignAxis, AlignMove, DEFAULT_ALIGN_DISTANCE_M, MAX_ALIGN_DISTANCE_M};
pub use clock::PhoneClock;
pub use commanded::{AccelStep, CommandedAcceleration};
pub use config::{History, SensorConfig, MAX_SPAN_S};
pub use csv::{write_csv, RecordedRow, CSV_HEADER};
pub use detector::{Detector, DetectorLevels};
pub use detector_config::DetectorConfig;
pub use noise::Noise;
pub use rate_limit::MAX_SAMPLES_PER_S;
pub use refusal::{RefusalCode, SampleCounts, SampleField, SampleRefusal};
pub use ring::{SampleRing, TimeRing, Timed};
pub use sample::{Axes, MotionSample, Orientation, RotationRate, STANDARD_GRAVITY_M_S2};
pub use signal::Signal;
pub use sim_phone::{SimPhoneConfig, SimulatedPhone, MAX_PENDING_KNOCKS};
pub use stream::PhoneStream;
pub use validator::{SampleLimits, SampleValidator, ValidSample};
