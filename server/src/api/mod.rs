//! The JSON API (`/api/...`): what the UI and student scripts call. Documented in docs/API.md.

mod addresses;
mod calibration;
mod challenge;
mod events;
mod form;
mod kinematics;
mod motion;
mod positions;
mod programs;
mod robot;
mod sequences;
mod session;
pub mod sim;

pub use crate::json::ApiError;
// The API's handlers take their bodies as `super::body::Body`.
pub(crate) use crate::json::body;
pub use robot::robot_info;

use crate::motion::MotionService;
use axum::routing::{any, get, post};
use axum::Router;

pub fn router() -> Router<MotionService> {
    Router::new()
        .route("/api/state", get(motion::state))
        .route("/api/robot", get(robot::info))
        .route("/api/addresses", get(addresses::list))
        .route("/api/addresses/qr.svg", get(addresses::qr))
        .route("/api/robot/coils", post(robot::set_coils))
        .route("/api/robot/drum", post(robot::set_drum))
        .route("/api/move", post(motion::move_to))
        .route("/api/jog", post(motion::jog))
        .route("/api/jog/hold", post(motion::jog_hold))
        .route("/api/jog/heartbeat", post(motion::jog_heartbeat))
        .route("/api/jog/release", post(motion::jog_release))
        .route("/api/stop", post(motion::stop))
        .route("/api/coil/step", post(motion::step_coil))
        .route("/api/coil/run", post(motion::run_coil))
        .route("/api/coil/zero", post(motion::zero_coil))
        .route("/api/coil/restore", post(motion::restore))
        .route("/api/positions", get(positions::list))
        .route("/api/positions/save", post(positions::save))
        .route("/api/positions/delete", post(positions::delete))
        .route("/api/positions/go", post(positions::go))
        // Gone: the sequences are programs (`410`, naming `/api/programs`).
        .route("/api/sequences", any(sequences::gone))
        .route("/api/sequences/{*rest}", any(sequences::gone))
        .route("/api/challenge/start", post(challenge::start))
        .route("/api/challenge/stop", post(challenge::stop))
        .route("/api/challenge/success", post(challenge::success))
        .route("/api/challenge/back_to_start", post(challenge::back_to_start))
        .route("/api/challenge/summary", get(challenge::summary))
        .route("/api/challenge/results", get(challenge::results))
        .route("/api/challenge/results.csv", get(challenge::results_as_csv))
        .route("/api/kinematics/ik", post(kinematics::inverse))
        .route("/api/kinematics/fk", post(kinematics::forward))
        .route("/api/programs", get(programs::list))
        .route("/api/programs/save", post(programs::save))
        .route("/api/programs/delete", post(programs::delete))
        .route("/api/programs/examples", get(programs::examples))
        .route("/api/programs/check", post(programs::check))
        .route("/api/programs/run", post(programs::run))
        .route("/api/programs/button", post(programs::button))
        .route("/api/programs/pause", post(programs::pause))
        .route("/api/programs/resume", post(programs::resume))
        .route("/api/programs/abort", post(programs::abort))
        .route("/api/trilaterate", post(kinematics::trilaterate))
        .route("/api/trilaterate/report", post(kinematics::trilateration_report_route))
        .route("/api/calibration", get(calibration::session))
        .route("/api/calibration/propose", post(calibration::propose))
        .route("/api/calibration/record", post(calibration::record))
        .route("/api/calibration/priors", post(calibration::priors))
        .route("/api/calibration/fit", post(calibration::fit))
        .route("/api/calibration/apply", post(calibration::apply))
        .route("/api/calibration/undo", post(calibration::undo))
        .route("/api/calibration/clear", post(calibration::clear))
        .route("/api/events", get(events::stream))
        .route("/api/session", get(session::info))
        .route("/api/session/unlock", post(session::unlock))
        .route("/api/session/lock", post(session::lock))
        .route("/api/session/name", post(session::name))
        .route("/api/session/clients", get(session::clients))
        .route("/api/session/hand", post(session::hand))
        .route("/api/session/take", post(session::take))
}
