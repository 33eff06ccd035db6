//! The live event stream (`GET /api/events`): state many times a second while moving, and motion events.

use super::Live;

/// In the browser: follows the stream for as long as the page lives; `EventSource` reconnects by itself.
pub fn follow(live: Live) {
    #[cfg(feature = "hydrate")]
    browser::follow(live);
    #[cfg(not(feature = "hydrate"))]
    let _ = live;
}

#[cfg(feature = "hydrate")]
mod browser {
    use super::super::{Live, Notice};
    use crate::wire::{MotionEvent, RobotState};
    use futures::{FutureExt, StreamExt};
    use gloo_net::eventsource::futures::EventSource;
    use leptos::prelude::*;
    use leptos::task::spawn_local;

    /// States are drawn at most this often (ms). Drawing one costs a phone tens of milliseconds; at the
    /// server's fifty a second its main thread would be busy all the time, and a hold-to-jog's heartbeat, STOP
    /// and the user's fingers would wait behind the drawing. Ten a second still moves the picture smoothly.
    const DRAW_PERIOD_MS: f64 = 100.0;

    pub fn follow(live: Live) {
        let Ok(mut source) = EventSource::new("/api/events") else {
            live.connected.set(false);
            return;
        };
        let (Ok(mut states), Ok(mut motions)) = (source.subscribe("state"), source.subscribe("motion")) else {
            return;
        };
        spawn_local(async move {
            let mut drawn_at = f64::NEG_INFINITY;
            while let Some(first) = states.next().await {
                // Let the states that came meanwhile arrive, then show only the newest: a phone that cannot
                // draw fifty states a second skips to the present instead of falling further behind it.
                sleep_ms(drawn_at + DRAW_PERIOD_MS - js_sys::Date::now()).await;
                drawn_at = js_sys::Date::now();
                let mut message = first;
                while let Some(Some(newer)) = states.next().now_or_never() {
                    message = newer;
                }
                match message {
                    Ok((_, event)) => {
                        let text = event.data().as_string().unwrap_or_default();
                        if let Ok(state) = crate::json::parse::<RobotState>(&text) {
                            live.connected.set(true);
                            live.state.set(state);
                        }
                    }
                    Err(_) => live.connected.set(false),
                }
            }
        });
        spawn_local(async move {
            while let Some(Ok((_, event))) = motions.next().await {
                let text = event.data().as_string().unwrap_or_default();
                match crate::json::parse::<MotionEvent>(&text) {
                    Ok(MotionEvent::MotionStopped { said, .. }) => live.notice.update(|notice| {
                        // A STOP that did not reach every coil stays said over the motion it ended: that motor
                        // may still turn.
                        if !matches!(notice, Some(Notice::StopFailed { .. })) {
                            *notice = Some(Notice::Stopped { said });
                        }
                    }),
                    Ok(MotionEvent::MotionStarted { .. }) => live.notice.set(None),
                    Ok(MotionEvent::ProgramInstant(instant)) => live.program_trace.update(|trace| {
                        // A new run starts counting from 0 again: its marks replace the last run's.
                        if trace.last().is_some_and(|last| last.instant >= instant.instant) {
                            trace.clear();
                        }
                        if trace.len() >= super::super::TRACE_LIMIT {
                            trace.remove(0);
                        }
                        trace.push(instant);
                    }),
                    _ => {}
                }
            }
            // Keep the source open as long as its streams are read.
            drop(source);
        });
    }

    /// Resolves after `ms` (at once if it is not positive), and after the browser's next task in any case:
    /// every event already queued has been delivered by then.
    async fn sleep_ms(ms: f64) {
        let (done, wait) = futures::channel::oneshot::channel::<()>();
        set_timeout(
            move || {
                let _ = done.send(());
            },
            std::time::Duration::from_millis(ms.max(0.0) as u64),
        );
        let _ = wait.await;
    }
}
