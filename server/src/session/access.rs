//! The access layer: every request is tied to a client (cookie), and every command is checked against the
//! client's role before any handler runs. Deny by default: a new `POST /api/...` route is the teacher's until
//! it is listed below.

use super::cookies::{self, CLIENT_COOKIE, TEACHER_COOKIE};
use super::{Client, Sessions};
use crate::json::ApiError;
use crate::motion::MotionService;
use axum::extract::{ConnectInfo, Request, State};
use axum::http::header::SET_COOKIE;
use axum::http::{HeaderValue, Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use cablebot_app::wire::{ChallengeMode, Role, Said};
use std::net::{IpAddr, Ipv4Addr, SocketAddr};

/// The client cookie lives a year.
const CLIENT_COOKIE_AGE_S: u64 = 365 * 24 * 3600;

/// What the layer needs: the sessions, and the motion service (the configuration's PIN, the challenge).
#[derive(Clone)]
pub struct Access {
    pub sessions: Sessions,
    pub service: MotionService,
}

/// Who may send a request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// Everyone, always: reading, stopping, the session's own endpoints, geometry on demand.
    Open,
    /// Motion commands: the teacher, or the device that was handed control.
    Drive,
    /// Setting the robot up, sessions and challenges: the teacher only.
    Teach,
}

/// Which kind of control a command is, for the challenge's mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Move, jog, hold-to-jog.
    Cartesian,
    /// One coil's step or run.
    Coils,
    /// Any other motion (go to a saved position, a program): not allowed during a challenge.
    Other,
}

/// The class of a request.
pub fn class(method: &Method, path: &str) -> Class {
    if !path.starts_with("/api/") {
        return Class::Open;
    }
    if *method == Method::GET || *method == Method::HEAD {
        return if path == "/api/session/clients" {
            Class::Teach
        } else {
            Class::Open
        };
    }
    match path {
        "/api/stop"
        | "/api/jog/release"
        | "/api/session/unlock"
        | "/api/session/lock"
        | "/api/session/name"
        | "/api/kinematics/ik"
        | "/api/programs/check"
        | "/api/kinematics/fk"
        | "/api/trilaterate"
        | "/api/said" => Class::Open,
        _ if control(path).is_some() => Class::Drive,
        // Gone (`410`, naming `/api/programs`): everyone gets that answer, whatever they may do.
        "/api/sequences" => Class::Open,
        _ if path.starts_with("/api/sequences/") => Class::Open,
        "/api/programs/button" | "/api/programs/pause" | "/api/programs/resume" | "/api/programs/abort" => Class::Drive,
        // The obstacle stop: whoever may move the robot may make it stop on a bump.
        "/api/platform/obstacle" => Class::Drive,
        // A recording for a worksheet moves nothing, but every client shares it.
        "/api/platform/record" => Class::Drive,
        _ => Class::Teach,
    }
}

/// The kind of motion a `POST` path starts, if it starts one.
pub fn control(path: &str) -> Option<Control> {
    match path {
        "/api/move" | "/api/jog" | "/api/jog/hold" | "/api/jog/heartbeat" => Some(Control::Cartesian),
        "/api/coil/step" | "/api/coil/run" => Some(Control::Coils),
        "/api/positions/go" | "/api/programs/run" | "/api/platform/align" => Some(Control::Other),
        _ => None,
    }
}

/// Why `role` may not send this request, if it may not.
pub fn refusal(method: &Method, path: &str, role: Role, service: &MotionService) -> Option<ApiError> {
    let class = class(method, path);
    let allowed = match (class, role) {
        (Class::Open, _) | (_, Role::Demo | Role::Teacher) | (Class::Drive, Role::Driver) => true,
        (Class::Teach, Role::Driver) => {
            return Some(ApiError::new(
                StatusCode::FORBIDDEN,
                "teacher_only",
                None,
                Said::TeacherOnly { path: path.into() },
            ))
        }
        (_, Role::Viewer) => false,
    };
    if !allowed {
        return Some(ApiError::new(StatusCode::FORBIDDEN, "viewer", None, Said::Viewer));
    }
    // During a challenge the student's controls are the challenge's mode; the teacher is not bound by it.
    if *method == Method::POST && role != Role::Teacher {
        if let (Some(kind), Some(mode)) = (control(path), service.challenge().mode()) {
            return challenge_refusal(mode, kind)
                .map(|reason| ApiError::new(StatusCode::CONFLICT, "challenge", None, reason));
        }
    }
    None
}

/// Why a command of `kind` is off during a challenge in `mode`, if it is.
fn challenge_refusal(mode: ChallengeMode, kind: Control) -> Option<Said> {
    match (mode, kind) {
        (ChallengeMode::Coils, Control::Coils) | (ChallengeMode::Cartesian, Control::Cartesian) => None,
        (ChallengeMode::Coils, Control::Cartesian) => Some(Said::ChallengeCoilsOnly),
        (ChallengeMode::Cartesian, Control::Coils) => Some(Said::ChallengeCartesianOnly),
        (_, Control::Other) => Some(Said::ChallengeOthersOff),
    }
}

/// The middleware: identifies the client (setting its cookie on its first request), works out its role,
/// refuses what the role may not do, and hands the client to the handlers as an extension.
pub async fn layer(State(access): State<Access>, mut request: Request, next: Next) -> Response {
    let ip = request
        .extensions()
        .get::<ConnectInfo<SocketAddr>>()
        .map_or(IpAddr::V4(Ipv4Addr::UNSPECIFIED), |info| info.0.ip());
    let headers = request.headers();
    let (id, new_token) = access.sessions.identify(cookies::get(headers, CLIENT_COOKIE), ip);
    let teacher = access.sessions.is_teacher(cookies::get(headers, TEACHER_COOKIE));
    let pin_set = access.service.handle().config().get().teacher_pin.is_some();
    let role = access.sessions.role(pin_set, teacher, &id);
    let refused = refusal(request.method(), request.uri().path(), role, &access.service);
    request.extensions_mut().insert(Client { id, role, ip });
    request.extensions_mut().insert(access.sessions.clone());
    let mut response = match refused {
        Some(error) => error.into_response(),
        None => next.run(request).await,
    };
    if let Some(token) = new_token {
        if let Ok(value) = HeaderValue::from_str(&cookies::set(CLIENT_COOKIE, &token, CLIENT_COOKIE_AGE_S)) {
            response.headers_mut().append(SET_COOKIE, value);
        }
    }
    response
}

/// The `Set-Cookie` value of a new teacher session, or of its end (`token` None).
pub fn teacher_cookie(token: Option<&str>) -> String {
    match token {
        Some(token) => cookies::set(TEACHER_COOKIE, token, super::TEACHER_SESSION.as_secs()),
        None => cookies::set(TEACHER_COOKIE, "", 0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stopping_reading_and_geometry_are_open_motion_is_driving_the_rest_is_the_teachers() {
        let post = Method::POST;
        for path in [
            "/api/stop",
            "/api/jog/release",
            "/api/session/unlock",
            "/api/kinematics/ik",
        ] {
            assert_eq!(class(&post, path), Class::Open, "{path}");
        }
        for path in [
            "/api/move",
            "/api/jog",
            "/api/jog/hold",
            "/api/coil/step",
            "/api/positions/go",
        ] {
            assert_eq!(class(&post, path), Class::Drive, "{path}");
        }
        for path in [
            "/api/coil/zero",
            "/api/robot/coils",
            "/api/robot/drum",
            "/api/positions/save",
            "/api/sim/fault",
            "/api/new",
        ] {
            assert_eq!(class(&post, path), Class::Teach, "{path}");
        }
        assert_eq!(class(&Method::GET, "/api/state"), Class::Open);
        assert_eq!(class(&Method::GET, "/api/session/clients"), Class::Teach);
        assert_eq!(class(&post, "/control"), Class::Open);
    }
}
