//! Sending orders: every button goes through here, so every refusal ends up in the same notice.

use super::{Live, Notice};
use crate::client;
use crate::wire::{DriveFault, Said, SavedPosition, Stopped};
use leptos::prelude::*;
use leptos::task::spawn_local;
use serde::de::DeserializeOwned;
use serde::Serialize;

impl Live {
    /// Posts `body` to `path`; a refusal or failure becomes the notice, an answer goes to `done`.
    pub fn send_then<B, A>(self, path: &'static str, body: B, done: impl FnOnce(Live, A) + 'static)
    where
        B: Serialize + 'static,
        A: DeserializeOwned + 'static,
    {
        // Cleared now, not when the answer comes: what the event stream says meanwhile (e.g. "stopped") stays.
        self.notice.set(None);
        spawn_local(async move {
            match client::post::<B, A>(path, &body).await {
                Ok(answer) => done(self, answer),
                Err(failure) => {
                    // Refused for who this device is: the hand-off may have changed, ask again.
                    if let client::Failure::Refused(body) = &failure {
                        if matches!(body.error.as_str(), "viewer" | "teacher_only") {
                            self.refresh_session();
                        }
                    }
                    self.notice.set(Some(Notice::from(failure)))
                }
            }
        });
    }

    /// Posts an order whose answer needs nothing more than clearing the notice.
    pub fn send<B: Serialize + 'static>(self, path: &'static str, body: B) {
        self.send_then::<B, serde::de::IgnoredAny>(path, body, |_, _| {});
    }

    /// The emergency stop: sent at once, never waits for anything else. A coil whose drive did not take it
    /// (a hung link, a board gone) is named: that motor may still turn.
    pub fn stop(self) {
        self.send_then("/api/stop", serde_json::json!({}), |live, answer: Stopped| {
            if answer.failures.is_empty() {
                return;
            }
            let coils = answer
                .failures
                .into_iter()
                .map(|failure| Said::CoilFault {
                    coil: failure.coil,
                    fault: match failure.said {
                        Said::Fault { fault } => fault,
                        _ => DriveFault::Communication { detail: failure.reason },
                    },
                })
                .collect();
            live.notice.set(Some(Notice::StopFailed { coils }));
        });
    }

    /// The name typed in `field`, trimmed; when it is empty, a refusal naming the `name` field with `missing`
    /// (the form then sends nothing).
    pub fn typed_name(self, field: RwSignal<String>, missing: impl FnOnce() -> String) -> Option<String> {
        let name = field.get_untracked().trim().to_string();
        if name.is_empty() {
            self.notice.set(Some(Notice::Refused {
                field: Some("name".into()),
                said: missing().into(),
            }));
            return None;
        }
        Some(name)
    }

    /// Reads the saved positions again (after a save or a delete).
    pub fn refresh_positions(self) {
        spawn_local(async move {
            if let Ok(positions) = client::get::<Vec<SavedPosition>>("/api/positions").await {
                self.positions.set(positions);
            }
        });
    }
}
