//! `GET /api/events`: Server-Sent Events. `state` at every new state (50 Hz in motion, 2 Hz idle), and the
//! discrete motion and coil events as they happen. Browsers' `EventSource` reconnects by itself.

use crate::motion::MotionService;
use crate::session::{Client, Sessions};
use axum::extract::State;
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::Extension;
use futures::stream::Stream;
use std::convert::Infallible;
use std::time::{Duration, Instant};
use tokio::sync::broadcast::error::RecvError;

pub async fn stream(
    State(service): State<MotionService>,
    Extension(sessions): Extension<Sessions>,
    Extension(client): Extension<Client>,
) -> Sse<impl Stream<Item = Result<Event, Infallible>>> {
    let mut states = service.handle().watch_state();
    // While its stream is open, a device counts as connected (the teacher's list of devices).
    let mut touched = Instant::now();
    let mut events = service.handle().events();
    let stream = async_stream::stream! {
        // The current state at once, so a new client draws the robot without waiting.
        let first = states.borrow_and_update().clone();
        if let Ok(event) = Event::default().event("state").json_data(&first) {
            yield Ok(event);
        }
        loop {
            tokio::select! {
                changed = states.changed() => {
                    if changed.is_err() {
                        break;
                    }
                    let state = states.borrow_and_update().clone();
                    if touched.elapsed() >= Duration::from_secs(1) {
                        sessions.touch(&client.id);
                        touched = Instant::now();
                    }
                    if let Ok(event) = Event::default().event("state").json_data(&state) {
                        yield Ok(event);
                    }
                }
                event = events.recv() => match event {
                    Ok(event) => {
                        if let Ok(event) = Event::default().event("motion").json_data(&event) {
                            yield Ok(event);
                        }
                    }
                    // A slow client missed some events: the next state tells it where things are.
                    Err(RecvError::Lagged(_)) => continue,
                    Err(RecvError::Closed) => break,
                },
            }
        }
    };
    Sse::new(stream).keep_alive(KeepAlive::new().interval(Duration::from_secs(15)))
}
