//! Who drives: demo mode, or this device's role (teacher, driver, viewer); the teacher's PIN, the device's
//! name, and for the teacher the connected devices to hand control to and take it back from.

use crate::client::{self, Failure};
use crate::i18n::*;
use crate::live::{use_live, ControlKind, Live, Lock, Notice};
use crate::text::text;
use crate::wire::{ChallengeMode, ClientInfo, ClientNameRequest, HandRequest, Role, Said, SessionInfo, UnlockRequest};
use leptos::either::EitherOf3;
use leptos::prelude::*;
use leptos::task::spawn_local;

/// How often the teacher's list of devices is read again.
const DEVICES_POLL_MS: u64 = 2000;

#[component]
pub fn Session() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let role = move || live.role();
    view! {
        <>
            <p class="session-role" id="session-role" data-role=move || role_name(role())>
                {move || role_sentence(i18n, role())}
            </p>
            // The driver reads it in its own role sentence; demo mode has no driver.
            <Show when=move || matches!(role(), Some(Role::Teacher | Role::Viewer))>
                <p class="session-driver" id="session-driver">
                    {move || {
                        live.session
                            .with(|s| s.as_ref().and_then(|s| s.driver.clone()))
                            .map(|driver| {
                                t_string!(i18n, session.driver_now, name = device_label(&driver)).to_string()
                            })
                            .unwrap_or_else(|| t_string!(i18n, session.no_driver).to_string())
                    }}
                </p>
            </Show>
            <Show when=move || role() == Some(Role::Viewer)>
                <PinForm />
            </Show>
            <Show when=move || role() == Some(Role::Teacher)>
                <button
                    type="button"
                    class="wide"
                    id="session-lock"
                    on:click=move |_| {
                        live.send_then("/api/session/lock", serde_json::json!({}), |live, info: SessionInfo| {
                            live.session.set(Some(info))
                        })
                    }
                >
                    {text(i18n, |l| td_string!(l, session.lock))}
                </button>
                <Devices />
            </Show>
            <NameForm />
        </>
    }
}

/// The role next to the navigation, on every page: an icon, and the word where there is room.
#[component]
pub fn RoleBadge() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let role = move || live.role();
    view! {
        <Show when=move || role().is_some()>
            <span
                class=move || format!("role-badge role-{}", role_name(role()))
                id="role-badge"
                role="status"
                title=move || role_sentence(i18n, role())
            >
                <svg class="role-icon" viewBox="0 0 24 24" aria-hidden="true">
                    <path d=move || role_icon(role()) />
                </svg>
                <span class="role-word">
                    {move || match role() {
                        Some(Role::Demo) => t_string!(i18n, session.badge_demo),
                        Some(Role::Teacher) => t_string!(i18n, session.badge_teacher),
                        Some(Role::Driver) => t_string!(i18n, session.badge_driver),
                        _ => t_string!(i18n, session.badge_viewer),
                    }}
                </span>
            </span>
        </Show>
    }
}

/// Line drawings: an open padlock (demo), a key (teacher), a steering wheel (driver), an eye (viewer).
fn role_icon(role: Option<Role>) -> &'static str {
    match role {
        Some(Role::Demo) => "M6 11h12v9H6zM9 11V7a3 3 0 0 1 6 0",
        Some(Role::Teacher) => "M3 12a4 4 0 1 0 8 0a4 4 0 1 0-8 0M11 12h10M18 12v3M15 12v2",
        Some(Role::Driver) => "M3 12a9 9 0 1 0 18 0a9 9 0 1 0-18 0M3 12h18M12 12v9",
        _ => "M2 12s4-6 10-6 10 6 10 6-4 6-10 6S2 12 2 12zM10 12a2 2 0 1 0 4 0a2 2 0 1 0-4 0",
    }
}

/// Why the controls of `kind` are off for this device, or nothing when they are on.
#[component]
pub fn LockNote(kind: ControlKind) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    // A memo: the state comes 50 times a second during a challenge, the lock changes rarely.
    let lock = Memo::new(move |_| live.lock(kind));
    move || {
        lock.get().map(|lock| {
            let text = move || match lock {
                Lock::Viewer => t_string!(i18n, session.locked_viewer),
                Lock::Challenge(ChallengeMode::Coils) => t_string!(i18n, session.locked_challenge_coils),
                Lock::Challenge(ChallengeMode::Cartesian) => t_string!(i18n, session.locked_challenge_cartesian),
            };
            view! { <p class="lock-note" data-lock=lock_name(lock)>{text}</p> }
        })
    }
}

/// On Setup and Calibration, for a device that may not change them (a viewer, or the student who drives):
/// why their buttons are off. The server refuses those requests anyway.
#[component]
pub fn TeacherOnlyNote() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let shown = Memo::new(move |_| !live.may_set_up());
    move || {
        shown.get().then(|| {
            view! { <p class="lock-note" data-lock="teacher-only">{move || t_string!(i18n, session.teacher_only)}</p> }
        })
    }
}

fn lock_name(lock: Lock) -> &'static str {
    match lock {
        Lock::Viewer => "viewer",
        Lock::Challenge(_) => "challenge",
    }
}

fn role_name(role: Option<Role>) -> &'static str {
    match role {
        None => "unknown",
        Some(Role::Demo) => "demo",
        Some(Role::Teacher) => "teacher",
        Some(Role::Driver) => "driver",
        Some(Role::Viewer) => "viewer",
    }
}

fn role_sentence(i18n: leptos_i18n::I18nContext<Locale>, role: Option<Role>) -> String {
    match role {
        None => t_string!(i18n, session.checking),
        Some(Role::Demo) => t_string!(i18n, session.demo),
        Some(Role::Teacher) => t_string!(i18n, session.role_teacher),
        Some(Role::Driver) => t_string!(i18n, session.role_driver),
        Some(Role::Viewer) => t_string!(i18n, session.role_viewer),
    }
    .to_string()
}

/// A device as the teacher sees it: its name, or its id when it gave none.
fn device_label(device: &ClientInfo) -> String {
    device.name.clone().unwrap_or_else(|| device.id.clone())
}

/// What the last unlock attempt said.
#[derive(Clone, PartialEq)]
enum PinMessage {
    Empty,
    Wrong { left: Option<u32>, said: Said },
    Other(Said),
}

/// The PIN, typed on the phone's number pad; wrong attempts say how many are left, the limit how long to wait.
#[component]
fn PinForm() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let pin = RwSignal::new(String::new());
    let message = RwSignal::new(None::<PinMessage>);
    // Seconds still to wait after too many wrong PINs; counted down here, the server counts too.
    let wait_s = RwSignal::new(0u64);
    let countdown = StoredValue::new(None::<IntervalHandle>);
    let start_countdown = move |seconds: u64| {
        wait_s.set(seconds);
        if let Some(handle) = countdown.get_value() {
            handle.clear();
        }
        let tick = move || {
            wait_s.update(|s| *s = s.saturating_sub(1));
            if wait_s.get_untracked() == 0 {
                if let Some(handle) = countdown.get_value() {
                    handle.clear();
                }
            }
        };
        countdown.set_value(set_interval_with_handle(tick, std::time::Duration::from_secs(1)).ok());
    };
    on_cleanup(move || {
        if let Some(handle) = countdown.get_value() {
            handle.clear();
        }
    });
    let unlock = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        let typed = pin.get_untracked().trim().to_string();
        if typed.is_empty() {
            message.set(Some(PinMessage::Empty));
            return;
        }
        message.set(None);
        spawn_local(async move {
            match client::post::<_, SessionInfo>("/api/session/unlock", &UnlockRequest { pin: typed }).await {
                Ok(info) => {
                    pin.set(String::new());
                    live.session.set(Some(info));
                }
                Err(Failure::Refused(body)) if body.error == "rate_limited" => {
                    message.set(None);
                    let wait = match body.said {
                        Said::RateLimited { wait_s } => wait_s,
                        _ => 60,
                    };
                    start_countdown(wait);
                }
                Err(Failure::Refused(body)) if body.error == "wrong_pin" => {
                    pin.set(String::new());
                    let left = match body.said {
                        Said::WrongPin { left } => Some(left),
                        _ => None,
                    };
                    message.set(Some(PinMessage::Wrong { left, said: body.said }));
                }
                Err(failure) => message.set(Some(PinMessage::Other(failure.into()))),
            }
        });
    };
    let message_text = move || {
        message.get().map(|m| match m {
            PinMessage::Empty => t_string!(i18n, session.pin_empty).to_string(),
            PinMessage::Wrong { left: Some(left), .. } => t_string!(i18n, session.wrong_pin, left = left).to_string(),
            PinMessage::Wrong { said, .. } | PinMessage::Other(said) => crate::said::said(i18n.get_locale(), &said),
        })
    };
    view! {
        <form class="pin-form" id="pin-form" on:submit=unlock novalidate>
            <label for="session-pin">{text(i18n, |l| td_string!(l, session.pin_label))}</label>
            <div class="inline-form">
                <input
                    id="session-pin"
                    type="password"
                    inputmode="numeric"
                    autocomplete="off"
                    maxlength="64"
                    prop:value=move || pin.get()
                    on:input=move |event| pin.set(event_target_value(&event))
                />
                <button type="submit" class="primary" id="session-unlock" disabled=move || { wait_s.get() > 0 }>
                    {text(i18n, |l| td_string!(l, session.unlock))}
                </button>
            </div>
            <Show when=move || { wait_s.get() > 0 }>
                <p class="pin-message limited" id="pin-wait" role="alert">
                    {move || t_string!(i18n, session.rate_limited, seconds = wait_s.get()).to_string()}
                </p>
            </Show>
            {move || {
                message_text()
                    .map(|text| view! { <p class="pin-message" id="pin-message" role="alert">{text}</p> })
            }}
        </form>
    }
}

/// "Alice": how this device appears in the teacher's list.
#[component]
fn NameForm() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let name = RwSignal::new(String::new());
    // Filled in once the server says what this device is called.
    Effect::new(move |_| {
        if let Some(known) = live.session.with(|s| s.as_ref().and_then(|s| s.name.clone())) {
            if name.get_untracked().is_empty() {
                name.set(known);
            }
        }
    });
    let save = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        let Some(chosen) = live.typed_name(name, || t_string!(i18n, session.name_needed).to_string()) else {
            return;
        };
        live.send_then(
            "/api/session/name",
            ClientNameRequest { name: chosen },
            move |live: Live, info: SessionInfo| {
                let what = t_string!(i18n, session.name_saved, name = info.name.clone().unwrap_or_default());
                live.notice.set(Some(Notice::Done { what: what.to_string() }));
                live.session.set(Some(info));
            },
        );
    };
    view! {
        <form class="name-form" on:submit=save novalidate>
            <label for="session-name">{text(i18n, |l| td_string!(l, session.name_label))}</label>
            <div class="inline-form">
                <input
                    id="session-name"
                    type="text"
                    autocomplete="off"
                    maxlength="40"
                    prop:value=move || name.get()
                    on:input=move |event| name.set(event_target_value(&event))
                />
                <button type="submit" id="session-name-save">
                    {text(i18n, |l| td_string!(l, session.name_save))}
                </button>
            </div>
        </form>
    }
}

/// The devices the server has seen lately, read again every [`DEVICES_POLL_MS`] while the caller lives (the
/// hand-off's list, and the platform phone's designate); and the reading once more at once, after a change.
pub fn polled_devices() -> (RwSignal<Vec<ClientInfo>>, impl Fn() + Copy + 'static) {
    let devices = RwSignal::new(Vec::<ClientInfo>::new());
    let refresh = move || {
        spawn_local(async move {
            if let Ok(list) = client::get::<Vec<ClientInfo>>("/api/session/clients").await {
                devices.set(list);
            }
        })
    };
    Effect::new(move |_| {
        refresh();
        if let Ok(handle) = set_interval_with_handle(refresh, std::time::Duration::from_millis(DEVICES_POLL_MS)) {
            on_cleanup(move || handle.clear());
        }
    });
    (devices, refresh)
}

/// The teacher's list of connected devices, each with "Hand control" (or "Take back" for the driver).
#[component]
fn Devices() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let (devices, refresh) = polled_devices();
    let driver_id = move || {
        live.session
            .with(|s| s.as_ref().and_then(|s| s.driver.as_ref().map(|d| d.id.clone())))
    };
    let hand = move |id: String| {
        live.send_then(
            "/api/session/hand",
            HandRequest { client: id },
            move |live, info: SessionInfo| {
                live.session.set(Some(info));
                refresh();
            },
        )
    };
    let take = move || {
        live.send_then(
            "/api/session/take",
            serde_json::json!({}),
            move |live, info: SessionInfo| {
                live.session.set(Some(info));
                refresh();
            },
        )
    };
    // A row is keyed by what decides its button, so the poll every two seconds only updates the words:
    // a keyboard user resting on "Hand over" keeps the focus there.
    let rows = move || {
        let driver = driver_id();
        devices.with(|list| {
            list.iter()
                .filter(|device| !device.you)
                .map(|device| {
                    (
                        device.id.clone(),
                        driver.as_deref() == Some(device.id.as_str()),
                        device.role,
                    )
                })
                .collect::<Vec<_>>()
        })
    };
    let row = move |(id, is_driver, role): (String, bool, Role)| {
        let this = id.clone();
        let device = Memo::new(move |_| devices.with(|list| list.iter().find(|d| d.id == this).cloned()));
        let action = if is_driver {
            EitherOf3::A(view! {
                <button type="button" class="take" on:click=move |_| take()>
                    {text(i18n, |l| td_string!(l, session.take))}
                </button>
            })
        } else if role == Role::Teacher {
            // Another teacher device drives anyway: nothing to hand it.
            EitherOf3::B(view! { <span class="hint">{text(i18n, |l| td_string!(l, session.badge_teacher))}</span> })
        } else {
            let to = id.clone();
            EitherOf3::C(view! {
                <button type="button" class="hand primary" on:click=move |_| hand(to.clone())>
                    {text(i18n, |l| td_string!(l, session.hand))}
                </button>
            })
        };
        let name = move || device.get().and_then(|d| d.name).unwrap_or_default();
        view! {
            <li class="device" class:driver=is_driver data-id=id data-name=name>
                <span class="name">{move || device.get().map(|d| device_label(&d)).unwrap_or_default()}</span>
                <span class="where">
                    {move || {
                        device.get()
                            .map(|d| {
                                let seen = format!("{:.0}", d.last_seen_s);
                                format!("{} · {}", d.ip, t_string!(i18n, session.seen, seconds = seen))
                            })
                            .unwrap_or_default()
                    }}
                </span>
                {action}
            </li>
        }
    };
    view! {
        <h3 class="devices-title">{text(i18n, |l| td_string!(l, session.devices))}</h3>
        <Show
            when=move || devices.with(|list| list.iter().any(|d| !d.you))
            fallback=move || view! { <p class="empty">{text(i18n, |l| td_string!(l, session.no_devices))}</p> }
        >
            <ul class="device-list" id="device-list">
                <For each=rows key=|key| key.clone() children=row />
            </ul>
        </Show>
        <Show when=move || driver_id().is_some()>
            <button type="button" class="wide" id="session-take" on:click=move |_| take()>
                {text(i18n, |l| td_string!(l, session.take))}
            </button>
        </Show>
    }
}
