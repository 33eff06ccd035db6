//! `/api/programs/...`: the robot's programs (docs/REACTIVE.md), written as text or as steps: the saved ones
//! (list, save, delete), check one, run one — a text, or a saved one by name — (one motion holding the lock),
//! pause and resume it, press its buttons, abort it. The state's `program` and the `program_instant` events
//! show it running.

use super::body::Body;
use super::ApiError;
use crate::motion::{MotionService, Started};
use axum::extract::State;
use axum::Json;
use cablebot_app::wire::{
    ListedProgram, ProgramButton, ProgramChecked, ProgramName, ProgramRequest, ProgramRun, ProgramRunRequest, Said,
    SavedProgram,
};
use cablebot_shared::reactive::examples::EXAMPLES;

pub async fn check(State(service): State<MotionService>, Body(request): Body<ProgramRequest>) -> Json<ProgramChecked> {
    let diagnostics = service.programs().check(&request.source);
    Json(ProgramChecked {
        ok: !diagnostics.iter().any(|d| d.is_error()),
        diagnostics,
    })
}

/// `{"source": …}` runs that text; `{"name": …}` the saved program of that name.
pub async fn run(
    State(service): State<MotionService>,
    Body(request): Body<ProgramRunRequest>,
) -> Result<Json<Started>, ApiError> {
    let programs = service.programs();
    match (request.source, request.name) {
        (Some(source), None) => Ok(Json(programs.run(&source)?)),
        (None, Some(name)) => Ok(Json(programs.run_saved(&name)?)),
        (Some(_), Some(_)) => Err(ApiError::bad_request(
            "name",
            Said::Detail {
                text: "give either a source or the name of a saved program, not both".into(),
            },
        )),
        (None, None) => Err(ApiError::bad_request(
            "source",
            Said::Detail {
                text: "give a source, or the name of a saved program".into(),
            },
        )),
    }
}

pub async fn abort(State(service): State<MotionService>) -> Result<Json<serde_json::Value>, ApiError> {
    service.programs().abort()?;
    Ok(Json(serde_json::json!({ "aborted": true })))
}

pub async fn pause(State(service): State<MotionService>) -> Result<Json<ProgramRun>, ApiError> {
    Ok(Json(service.programs().pause(true)?))
}

pub async fn resume(State(service): State<MotionService>) -> Result<Json<ProgramRun>, ApiError> {
    Ok(Json(service.programs().pause(false)?))
}

pub async fn button(
    State(service): State<MotionService>,
    Body(request): Body<ProgramButton>,
) -> Result<Json<serde_json::Value>, ApiError> {
    service.programs().press_button(&request.button)?;
    Ok(Json(serde_json::json!({ "pressed": request.button })))
}

/// Every saved program, in the order they were saved.
pub async fn list(State(service): State<MotionService>) -> Json<Vec<ListedProgram>> {
    Json(service.programs().list())
}

pub async fn save(
    State(service): State<MotionService>,
    Body(program): Body<SavedProgram>,
) -> Result<Json<SavedProgram>, ApiError> {
    Ok(Json(service.programs().save(program)?))
}

pub async fn delete(
    State(service): State<MotionService>,
    Body(request): Body<ProgramName>,
) -> Result<Json<serde_json::Value>, ApiError> {
    service.programs().delete(&request.name)?;
    Ok(Json(serde_json::json!({ "deleted": request.name })))
}

/// The example programs, in English and French, for a teacher to load.
pub async fn examples() -> Json<serde_json::Value> {
    Json(serde_json::json!(EXAMPLES
        .iter()
        .map(|e| serde_json::json!({ "id": e.id, "en": e.en, "fr": e.fr }))
        .collect::<Vec<_>>()))
}
