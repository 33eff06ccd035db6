//! Fault injection into the simulated robot (`--backend sim` only): a test and teaching aid, so that what a
//! detached motor or a slow link does to the robot can be shown without hardware. With another backend
//! every `/api/sim/...` route answers 404 saying so.

use super::body::Body;
use super::ApiError;
use crate::backend::SimRobot;
use crate::drive::DriveError;
use crate::motion::MotionService;
use crate::platform::Hub;
use axum::extract::State;
use axum::http::StatusCode;
use axum::routing::{get, post};
use axum::{Json, Router};
use cablebot_app::wire::{
    Said, SimFault, SimFaultRequest, SimFaulted, SimReset, SimSignalRequest, SimSignaled, SimTruth,
};
use cablebot_shared::reactive::Builtin;
use cablebot_shared::{coil_name, RobotDesign};
use std::sync::Arc;
use std::time::Duration;

/// Longest reply delay a `slow` fault may ask for.
const MAX_DELAY_MS: u64 = 10_000;

/// How long `POST /api/sim/signal {"signal": "bump"}` waits for the simulated phone's knock to come out of
/// the hub's detector as a bump.
const KNOCK_WAIT: Duration = Duration::from_secs(1);

#[derive(Clone)]
struct SimState {
    service: MotionService,
    sim: Arc<SimRobot>,
    platform: Hub,
}

/// The `/api/sim/...` routes: real ones over the simulator, or 404s that say why there are none.
pub fn router(service: MotionService, sim: Option<Arc<SimRobot>>, platform: Hub) -> Router {
    match sim {
        Some(sim) => Router::new()
            .route("/api/sim/fault", post(fault))
            .route("/api/sim/reset", post(reset))
            .route("/api/sim/truth", get(truth))
            .route("/api/sim/signal", post(signal))
            .with_state(SimState { service, sim, platform }),
        None => Router::new()
            .route("/api/sim/fault", post(not_simulated))
            .route("/api/sim/reset", post(not_simulated))
            .route("/api/sim/truth", get(not_simulated))
            .route("/api/sim/signal", post(not_simulated)),
    }
}

async fn not_simulated() -> ApiError {
    ApiError::new(
        StatusCode::NOT_FOUND,
        "not_found",
        None,
        "fault injection exists only in the simulator: start the server with --backend sim",
    )
}

async fn fault(
    State(state): State<SimState>,
    Body(request): Body<SimFaultRequest>,
) -> Result<Json<SimFaulted>, ApiError> {
    let index = (0..state.sim.steppers.len())
        .find(|&i| request.coil.eq_ignore_ascii_case(&coil_name(i).to_string()))
        .ok_or_else(|| {
            let names: Vec<String> = (0..state.sim.steppers.len())
                .map(|i| coil_name(i).to_string())
                .collect();
            ApiError::new(
                StatusCode::NOT_FOUND,
                "not_found",
                Some("coil"),
                format!("no coil {:?}; coils are {}", request.coil, names.join(", ")),
            )
        })?;
    if request.delay_ms.is_some() && request.fault != SimFault::Slow {
        return Err(ApiError::bad_request("delay_ms", "is only for the fault \"slow\""));
    }
    if request.message.is_some() && request.fault != SimFault::FailNext {
        return Err(ApiError::bad_request("message", "is only for the fault \"fail_next\""));
    }
    let stepper = &state.sim.steppers[index];
    match request.fault {
        SimFault::Detach => stepper.detach(),
        SimFault::Attach => stepper.attach(),
        SimFault::FailNext => {
            let message = request.message.clone().unwrap_or_else(|| "injected failure".into());
            stepper.update_faults(|faults| faults.fail_next = Some(DriveError::Communication(message)));
        }
        SimFault::Slow => {
            let Some(delay) = request.delay_ms else {
                return Err(ApiError::bad_request(
                    "delay_ms",
                    "is needed for \"slow\": the delay of every command, in milliseconds (0 ends it)",
                ));
            };
            if delay > MAX_DELAY_MS {
                return Err(ApiError::bad_request(
                    "delay_ms",
                    format!("{delay} is more than {MAX_DELAY_MS} ms"),
                ));
            }
            stepper.update_faults(|faults| faults.reply_delay = Duration::from_millis(delay));
        }
    }
    tracing::warn!(coil = %coil_name(index), fault = ?request.fault, "simulated fault injected");
    state.service.handle().refresh_state()?;
    Ok(Json(SimFaulted {
        coil: coil_name(index).to_string(),
        fault: request.fault,
        delay_ms: request.delay_ms,
    }))
}

/// The simulated robot as at start: every coil attached, no fault, the platform at home, every coil zeroed.
async fn reset(State(state): State<SimState>) -> Result<Json<SimReset>, ApiError> {
    let _guard = state
        .service
        .handle()
        .exclusive(cablebot_app::wire::MotionName::ResetSimulator)?;
    let shafts = SimRobot::home_shafts(&state.sim.truth);
    for (stepper, shaft) in state.sim.steppers.iter().zip(shafts) {
        stepper.reset(shaft);
    }
    tracing::info!("simulator reset");
    state.service.handle().refresh_state()?;
    Ok(Json(SimReset { reset: true }))
}

/// Where the simulated robot's coils and platform really are (`--sim-coil-error-m` makes them differ from
/// what the configuration believes).
async fn truth(State(state): State<SimState>) -> Json<SimTruth> {
    let platform = state.sim.true_platform();
    Json(SimTruth {
        coils: state.sim.truth.coils().iter().map(|c| [c.x, c.y, c.z]).collect(),
        platform: platform.as_ref().map(|s| [s.position.x, s.position.y, s.position.z]),
        slack_mm: platform
            .map(|s| s.spare_m.iter().map(|m| m * 1000.0).collect())
            .unwrap_or_default(),
    })
}

/// What a phone on the platform would signal, or a program's button: to the running program's next instant.
/// A bump is a knock on the simulated phone when it lies on the platform, so it goes through the hub's
/// detector (and the obstacle stop) as a real phone's would; `delivered` then says whether the bump came out
/// and a running program got it.
async fn signal(
    State(state): State<SimState>,
    Body(request): Body<SimSignalRequest>,
) -> Result<Json<SimSignaled>, ApiError> {
    let platform = match request.signal.as_str() {
        "bump" => Some(Builtin::Bump),
        "tilt" => Some(Builtin::Tilt),
        "shake" => Some(Builtin::Shake),
        "button" => None,
        other => {
            return Err(ApiError::new(
                StatusCode::BAD_REQUEST,
                "invalid",
                Some("signal"),
                Said::UnknownSignal { name: other.into() },
            ))
        }
    };
    let delivered = match (platform, request.button) {
        (Some(Builtin::Bump), _) if state.platform.has_simulated_phone() => knock(&state.platform).await,
        (Some(signal), _) => state.service.programs().platform_signal(signal),
        (None, Some(button)) => {
            state.service.programs().press_button(&button)?;
            true
        }
        (None, None) => {
            return Err(ApiError::new(
                StatusCode::BAD_REQUEST,
                "invalid",
                Some("button"),
                Said::NoSuchButton { name: String::new() },
            ))
        }
    };
    Ok(Json(SimSignaled {
        signal: request.signal,
        delivered,
    }))
}

/// Knocks on the simulated phone and waits for the hub to report the bump: whether a running program got it.
async fn knock(platform: &Hub) -> bool {
    let mut edges = platform.edges();
    if !platform.knock() {
        return false;
    }
    let bump = async {
        loop {
            match edges.recv().await {
                Ok(edge) if matches!(edge.signal, cablebot_shared::sensors::Signal::Bump { .. }) => {
                    return edge.delivered
                }
                Ok(_) | Err(tokio::sync::broadcast::error::RecvError::Lagged(_)) => continue,
                Err(tokio::sync::broadcast::error::RecvError::Closed) => return false,
            }
        }
    };
    tokio::time::timeout(KNOCK_WAIT, bump).await.unwrap_or(false)
}
