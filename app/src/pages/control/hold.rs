//! Hold-to-jog from the browser: a press starts `POST /api/jog/hold`, a heartbeat goes out every 150 ms while
//! the button is held, and anything that ends the hold — the finger lifted or slid off, the tab hidden, the
//! window losing focus — sends `/api/jog/release`. If the page vanishes without a word the server stops the
//! motion itself when the heartbeats stop (500 ms).

use crate::client;
use crate::live::Live;
use crate::wire::{JogHoldRequest, Started};
use leptos::prelude::*;
use leptos::task::spawn_local;

/// Well under the server's 200 ms, so one late heartbeat does not stop the platform.
pub const HEARTBEAT_MS: u64 = 150;

/// The one press this page may hold.
#[derive(Clone, Copy)]
pub struct Hold {
    live: Live,
    /// The axis and direction held now, for the pressed look of the button.
    pub held: RwSignal<Option<(&'static str, i64)>>,
    /// Bumped by every press and release, so a late answer to an old press does not start heartbeats.
    press: StoredValue<u64>,
    heartbeat: StoredValue<Option<IntervalHandle>>,
}

impl Hold {
    pub fn new(live: Live) -> Self {
        let hold = Self {
            live,
            held: RwSignal::new(None),
            press: StoredValue::new(0),
            heartbeat: StoredValue::new(None),
        };
        // The window losing focus or the tab going to the background ends the hold: no pointerup follows.
        let blur = window_event_listener(leptos::ev::blur, move |_| hold.release());
        let hidden = window_event_listener(leptos::ev::visibilitychange, move |_| hold.release());
        on_cleanup(move || {
            blur.remove();
            hidden.remove();
            hold.release();
        });
        hold
    }

    /// Starts moving along `axis` (`direction` 1 or -1); heartbeats start once the server accepted.
    pub fn press(self, axis: &'static str, direction: i64) {
        if self.held.get_untracked().is_some() {
            return;
        }
        let press = self.press.get_value() + 1;
        self.press.set_value(press);
        self.held.set(Some((axis, direction)));
        let request = JogHoldRequest {
            axis: axis.into(),
            direction,
        };
        self.live.send_then("/api/jog/hold", request, move |_, _: Started| {
            if self.press.get_value() == press {
                self.start_heartbeat(press);
            } else {
                // Released before the server answered: the release may have come first, so say it again.
                send_release();
            }
        });
    }

    /// Ends the hold, if one is held: the platform brakes smoothly to rest on its line.
    pub fn release(self) {
        if self.held.get_untracked().is_none() {
            return;
        }
        self.press.update_value(|press| *press += 1);
        self.held.set(None);
        self.stop_heartbeat();
        send_release();
    }

    fn start_heartbeat(self, press: u64) {
        self.stop_heartbeat();
        let beat = move || {
            spawn_local(async move {
                let answer = client::post::<_, serde_json::Value>("/api/jog/heartbeat", &serde_json::json!({})).await;
                // Refused: the motion ended on its own (the boundary, Stop, a fault): stop holding.
                if answer.is_err() && self.press.get_value() == press {
                    self.press.update_value(|p| *p += 1);
                    self.held.set(None);
                    self.stop_heartbeat();
                }
            })
        };
        // The first one at once: the motion's start is when the page has most to draw, and a timer's first
        // tick would wait behind that drawing, on a phone for longer than the server's 500 ms.
        beat();
        let every = std::time::Duration::from_millis(HEARTBEAT_MS);
        self.heartbeat.set_value(set_interval_with_handle(beat, every).ok());
    }

    fn stop_heartbeat(self) {
        if let Some(handle) = self.heartbeat.get_value() {
            handle.clear();
        }
        self.heartbeat.set_value(None);
    }
}

fn send_release() {
    spawn_local(async {
        let _ = client::post::<_, serde_json::Value>("/api/jog/release", &serde_json::json!({})).await;
    });
}
