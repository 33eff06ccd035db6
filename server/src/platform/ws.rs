//! `GET /api/platform/ws`: the platform phone's WebSocket. The phone sends samples (one JSON
//! [`MotionSample`](cablebot_shared::sensors::MotionSample) per message, or a list); every message is answered
//! with an `ack` (or `malformed`) and the counters. A device that may not be the platform phone gets a
//! `refused` message, then a close frame with the same reason.

use super::hub::{Hub, Received};
use super::incoming::{self, MAX_BATCH};
use crate::session::{Client, Sessions};
use axum::extract::ws::{CloseFrame, Message, Utf8Bytes, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::response::Response;
use axum::Extension;
use cablebot_app::wire::{PlatformMessage, Said};
use std::time::{Duration, Instant};

/// Largest message (bytes): a full batch of samples with every field fits in a third of it.
const MAX_MESSAGE_BYTES: usize = 64 * 1024;
/// Refusals listed in one `ack` (the counters count them all).
const MAX_LISTED_REFUSALS: usize = 10;
/// Close code "policy violation" (RFC 6455): this device may not be the platform phone.
const POLICY: u16 = 1008;
/// A close frame's reason holds at most this many bytes.
const MAX_CLOSE_REASON: usize = 123;

pub async fn connect(
    State(hub): State<Hub>,
    Extension(client): Extension<Client>,
    Extension(sessions): Extension<Sessions>,
    upgrade: WebSocketUpgrade,
) -> Response {
    upgrade
        .max_message_size(MAX_MESSAGE_BYTES)
        .max_frame_size(MAX_MESSAGE_BYTES)
        .on_upgrade(move |socket| run(hub, client, sessions, socket))
}

async fn run(hub: Hub, client: Client, sessions: Sessions, mut socket: WebSocket) {
    let claim = match hub.claim(&client.id, client.role, false) {
        Ok(claim) => claim,
        Err(said) => {
            tracing::info!(client = %client.id, reason = %said, "platform phone refused");
            return refuse(&mut socket, said).await;
        }
    };
    let (connection, mut kicked) = (claim.connection, claim.kicked);
    let welcome = PlatformMessage::Welcome {
        client: client.id.clone(),
        max_samples_per_s: hub.config().limits.max_samples_per_s,
        max_batch: MAX_BATCH,
    };
    let mut touched = Instant::now();
    if send(&mut socket, &welcome).await {
        loop {
            let message = tokio::select! {
                why = &mut kicked => {
                    // The hub already forgot this connection.
                    return refuse(&mut socket, why.unwrap_or(Said::PlatformReplaced)).await;
                }
                message = socket.recv() => message,
            };
            let answer = match message {
                Some(Ok(Message::Text(text))) => match incoming::parse(text.as_str()) {
                    Ok(samples) => match hub.receive(connection, &samples).await {
                        Ok(received) => ack(received),
                        // Replaced meanwhile: the kick is waiting in the channel.
                        Err(_) => continue,
                    },
                    Err(reason) => PlatformMessage::Malformed {
                        reason,
                        counts: hub.malformed(connection),
                    },
                },
                Some(Ok(Message::Binary(_))) => PlatformMessage::Malformed {
                    reason: "a binary message: samples are JSON text".into(),
                    counts: hub.malformed(connection),
                },
                Some(Ok(Message::Ping(_) | Message::Pong(_))) => continue,
                Some(Ok(Message::Close(_)) | Err(_)) | None => break,
            };
            // While it streams, the phone counts as connected (the teacher's list of devices).
            if touched.elapsed() >= Duration::from_secs(1) {
                sessions.touch(&client.id);
                touched = Instant::now();
            }
            if !send(&mut socket, &answer).await {
                break;
            }
        }
    }
    hub.leave(connection);
}

fn ack(received: Received) -> PlatformMessage {
    let mut refused = received.refused;
    refused.truncate(MAX_LISTED_REFUSALS);
    PlatformMessage::Ack {
        accepted: received.accepted,
        refused,
        counts: received.counts,
    }
}

/// Sends one message as JSON text; false when the socket is gone.
async fn send(socket: &mut WebSocket, message: &PlatformMessage) -> bool {
    match serde_json::to_string(message) {
        Ok(text) => socket.send(Message::Text(text.into())).await.is_ok(),
        Err(_) => false,
    }
}

/// The `refused` message, then the close frame with the same reason in English.
async fn refuse(socket: &mut WebSocket, said: Said) {
    let reason = said.to_string();
    let refused = PlatformMessage::Refused {
        error: error_code(&said).into(),
        reason: reason.clone(),
        said,
    };
    if send(socket, &refused).await {
        let frame = CloseFrame {
            code: POLICY,
            reason: Utf8Bytes::from(close_reason(&reason)),
        };
        let _ = socket.send(Message::Close(Some(frame))).await;
    }
}

/// The short code of a refusal, as the API's `error`.
fn error_code(said: &Said) -> &'static str {
    match said {
        Said::PlatformTaken { .. } | Said::SimulatedPhoneOnPlatform => "platform_taken",
        Said::PlatformNotDesignated => "not_designated",
        Said::PlatformReplaced => "replaced",
        Said::PlatformUndesignated => "undesignated",
        _ => "refused",
    }
}

/// `reason` cut to what a close frame holds, at a character boundary.
fn close_reason(reason: &str) -> String {
    let mut end = reason.len().min(MAX_CLOSE_REASON);
    while !reason.is_char_boundary(end) {
        end -= 1;
    }
    reason[..end].to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_close_reason_fits_its_frame_and_cuts_no_character() {
        let long = "é".repeat(100);
        let cut = close_reason(&long);
        assert!(cut.len() <= MAX_CLOSE_REASON && cut.chars().all(|c| c == 'é'));
        assert_eq!(close_reason("short"), "short");
    }
}
