//! `/api/session/...`: who this client is, the teacher's PIN, the list of devices, handing control over.

use super::body::Body;
use super::ApiError;
use crate::motion::MotionService;
use crate::session::access::teacher_cookie;
use crate::session::{Client, Sessions, Unlock, TEACHER_COOKIE};
use axum::extract::State;
use axum::http::header::{RETRY_AFTER, SET_COOKIE};
use axum::http::{HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::{Extension, Json};
use cablebot_app::wire::{ClientInfo, ClientNameRequest, HandRequest, Role, Said, SessionInfo, UnlockRequest};

/// `GET /api/session`.
pub async fn info(
    State(service): State<MotionService>,
    Extension(sessions): Extension<Sessions>,
    Extension(client): Extension<Client>,
) -> Json<SessionInfo> {
    Json(describe(&service, &sessions, &client.id, client.role))
}

/// `POST /api/session/unlock {pin}`: a teacher session cookie, or why not.
pub async fn unlock(
    State(service): State<MotionService>,
    Extension(sessions): Extension<Sessions>,
    Extension(client): Extension<Client>,
    Body(request): Body<UnlockRequest>,
) -> Result<Response, ApiError> {
    let Some(pin) = service.handle().config().get().teacher_pin else {
        return Err(demo());
    };
    let ip = client.ip;
    match sessions.unlock(ip, &request.pin, &pin) {
        Ok(token) => {
            tracing::info!(client = %client.id, %ip, "teacher session opened");
            let info = describe(&service, &sessions, &client.id, Role::Teacher);
            Ok(with_cookie(teacher_cookie(Some(&token)), Json(info)))
        }
        Err(Unlock::Wrong { left }) => {
            tracing::warn!(client = %client.id, %ip, "wrong teacher PIN");
            Err(ApiError::new(
                StatusCode::FORBIDDEN,
                "wrong_pin",
                Some("pin"),
                Said::WrongPin { left: left as u32 },
            ))
        }
        Err(Unlock::Limited(limited)) => {
            let wait = limited.wait_s();
            let error = ApiError::new(
                StatusCode::TOO_MANY_REQUESTS,
                "rate_limited",
                Some("pin"),
                Said::RateLimited { wait_s: wait },
            );
            let mut headers = HeaderMap::new();
            headers.insert(RETRY_AFTER, HeaderValue::from(wait));
            Ok((headers, error).into_response())
        }
    }
}

/// `POST /api/session/lock`: ends this device's teacher session (if it has one).
pub async fn lock(
    State(service): State<MotionService>,
    Extension(sessions): Extension<Sessions>,
    Extension(client): Extension<Client>,
    headers: HeaderMap,
) -> Response {
    if let Some(token) = crate::session::cookie(&headers, TEACHER_COOKIE) {
        if sessions.lock(token) {
            tracing::info!(client = %client.id, "teacher session ended");
        }
    }
    let pin_set = service.handle().config().get().teacher_pin.is_some();
    let role = sessions.role(pin_set, false, &client.id);
    with_cookie(
        teacher_cookie(None),
        Json(describe(&service, &sessions, &client.id, role)),
    )
}

/// `POST /api/session/name {name}`: this device's display name.
pub async fn name(
    State(service): State<MotionService>,
    Extension(sessions): Extension<Sessions>,
    Extension(client): Extension<Client>,
    Body(request): Body<ClientNameRequest>,
) -> Result<Json<SessionInfo>, ApiError> {
    let name = request.name.trim();
    if name.is_empty() || name.chars().count() > 40 || name.chars().any(char::is_control) {
        return Err(ApiError::bad_request("name", Said::DeviceName));
    }
    sessions.set_name(&client.id, name);
    Ok(Json(describe(&service, &sessions, &client.id, client.role)))
}

/// `GET /api/session/clients`: devices seen in the last seconds.
pub async fn clients(
    Extension(sessions): Extension<Sessions>,
    Extension(client): Extension<Client>,
) -> Json<Vec<ClientInfo>> {
    Json(sessions.connected(&client.id))
}

/// `POST /api/session/hand {client}`: that device may drive (and no other student device).
pub async fn hand(
    State(service): State<MotionService>,
    Extension(sessions): Extension<Sessions>,
    Extension(client): Extension<Client>,
    Body(request): Body<HandRequest>,
) -> Result<Json<SessionInfo>, ApiError> {
    if service.handle().config().get().teacher_pin.is_none() {
        return Err(demo());
    }
    let Some(driver) = sessions.hand(&request.client) else {
        return Err(ApiError::new(
            StatusCode::NOT_FOUND,
            "not_found",
            Some("client"),
            Said::NoDevice {
                client: request.client.clone(),
                seen_s: crate::session::SEEN_WITHIN.as_secs(),
            },
        ));
    };
    tracing::info!(teacher = %client.id, driver = %driver.id, "control handed over");
    Ok(Json(describe(&service, &sessions, &client.id, client.role)))
}

/// `POST /api/session/take`: no student device drives any more.
pub async fn take(
    State(service): State<MotionService>,
    Extension(sessions): Extension<Sessions>,
    Extension(client): Extension<Client>,
) -> Result<Json<SessionInfo>, ApiError> {
    if service.handle().config().get().teacher_pin.is_none() {
        return Err(demo());
    }
    if let Some(driver) = sessions.take() {
        tracing::info!(teacher = %client.id, %driver, "control taken back");
    }
    Ok(Json(describe(&service, &sessions, &client.id, client.role)))
}

fn describe(service: &MotionService, sessions: &Sessions, id: &str, role: Role) -> SessionInfo {
    let demo = service.handle().config().get().teacher_pin.is_none();
    let client = sessions.client(id, Some(id));
    SessionInfo {
        demo,
        role,
        may_drive: role != Role::Viewer,
        client: id.to_string(),
        name: client.and_then(|client| client.name),
        driver: sessions.driver().and_then(|driver| sessions.client(&driver, Some(id))),
    }
}

fn demo() -> ApiError {
    ApiError::new(StatusCode::CONFLICT, "demo", None, Said::Demo)
}

fn with_cookie(cookie: String, body: impl IntoResponse) -> Response {
    let mut response = body.into_response();
    if let Ok(value) = HeaderValue::from_str(&cookie) {
        response.headers_mut().append(SET_COOKIE, value);
    }
    response
}
