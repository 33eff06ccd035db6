//! The platform phone, as the class sees it (docs/PLATFORM_PHONE.md): how a phone joins (its page's link and QR
//! code), whether one is on the platform and what it sends, the tilt, the obstacle-stop switch, the teacher's
//! choice of the phone, the align run, the plot of the last seconds over the commanded acceleration, read from
//! `GET /api/platform?since_ms=`, and the recording with its CSV.

use super::platform_designate::DesignateList;
use super::platform_plot::{geometry, PlatformPlot, WINDOW_MS};
use crate::client;
use crate::i18n::*;
use crate::live::use_live;
use crate::text::{text, text_with, SaidErrorLine};
use crate::wire::{
    Addresses, PlatformAlignment, PlatformCommandedLine, PlatformFrame, PlatformObstacleRequest, PlatformRecordRequest,
    PlatformSample, PlatformState, Role, Said,
};
use leptos::prelude::*;
use leptos::task::spawn_local;
use std::time::Duration;

/// How often the block asks while a phone is on the platform (the plot moves on at this pace) …
const POLL_MS: u64 = 250;
/// … and, in ticks of `POLL_MS`, while none is (a phone joining shows within a second).
const IDLE_TICKS: u32 = 4;

/// The block's body (its block, folded at first and fetched when first unfolded, is in `lazy_bodies.rs`).
#[component]
pub fn Platform(
    /// Whether the block is unfolded: folded, the body asks nothing.
    open: RwSignal<bool>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let state = RwSignal::new(None::<PlatformState>);
    // The samples of the plot's window, oldest first; each poll asks only for what came after the last one.
    let samples = RwSignal::new(Vec::<PlatformSample>::new());
    // The commanded lines of the window, by their start: a line braked since the last poll comes again, amended.
    let commanded = RwSignal::new(Vec::<PlatformCommandedLine>::new());
    let error = RwSignal::new(None::<Said>);
    let align_error = RwSignal::new(None::<Said>);
    let aligning = RwSignal::new(false);
    let page_url = RwSignal::new(None::<String>);

    let busy = StoredValue::new(false);
    // The obstacle switch's value while its POST is on its way.
    let switching = StoredValue::new(None::<bool>);
    let ticks = StoredValue::new(0u32);
    // Folded, the block asks nothing: thirty phones in a class need not all fetch a plot nobody looks at.
    let poll = move || {
        if !open.get_untracked() {
            return;
        }
        let connected = state.with_untracked(|s| s.as_ref().is_some_and(|s| s.phone.is_some()));
        let tick = ticks.get_value().wrapping_add(1);
        ticks.set_value(tick);
        if busy.get_value() || (!connected && tick % IDLE_TICKS != 1) {
            return;
        }
        busy.set_value(true);
        let since = samples.with_untracked(|list| list.last().map(|s| s.at_ms));
        let path = match since {
            Some(ms) => format!("/api/platform?since_ms={ms}"),
            None => "/api/platform".to_string(),
        };
        spawn_local(async move {
            if let Ok(mut answer) = client::get::<PlatformState>(&path).await {
                // An answer written before the switch's own POST arrived must not flip the box back meanwhile.
                if let Some(on) = switching.get_value() {
                    answer.obstacle_stop = on;
                }
                let fresh = std::mem::take(&mut answer.samples);
                let start = answer.now_ms - WINDOW_MS;
                // Samples of another frame (the phone was just aligned, or left) are not drawn with these.
                let frame = answer.frame;
                let frame_changed = state.with_untracked(|s| s.as_ref().is_some_and(|s| s.frame != frame));
                samples.update(|list| {
                    if frame_changed {
                        list.clear();
                    }
                    list.extend(fresh);
                    list.retain(|s| s.at_ms >= start);
                });
                let lines = std::mem::take(&mut answer.commanded);
                commanded.update(|list| merge_lines(list, lines, start));
                state.set(Some(answer));
            }
            busy.set_value(false);
        });
    };
    Effect::new(move |_| {
        poll();
        if let Ok(handle) = set_interval_with_handle(poll, Duration::from_millis(POLL_MS)) {
            on_cleanup(move || handle.clear());
        }
        // The phone's page at this robot's first address, for the QR code: the HTTPS one when TLS is on
        // (phones give motion sensors only to secure pages).
        spawn_local(async move {
            if let Ok(addresses) = client::get::<Addresses>("/api/addresses").await {
                let first = addresses.https_urls.first().or(addresses.urls.first());
                page_url.set(first.map(|url| format!("{url}/platform")));
            }
        });
    });

    let phone_line = move || {
        state.with(|s| {
            let phone = s.as_ref().and_then(|s| s.phone.clone());
            match phone {
                None => t_string!(i18n, platform.not_connected).to_string(),
                Some(phone) if phone.simulated => t_string!(
                    i18n,
                    platform.connected_simulated,
                    rate = format!("{:.0}", phone.rate_hz)
                )
                .to_string(),
                Some(phone) => t_string!(
                    i18n,
                    platform.connected,
                    client = phone.client.clone(),
                    rate = format!("{:.0}", phone.rate_hz)
                )
                .to_string(),
            }
        })
    };
    let connected = move || state.with(|s| s.as_ref().is_some_and(|s| s.phone.is_some()));
    let silent = move || {
        state.with(|s| {
            s.as_ref()
                .and_then(|s| s.phone.as_ref())
                .filter(|phone| phone.silent_s >= 1.0)
                .map(|phone| t_string!(i18n, platform.silent, seconds = format!("{:.0}", phone.silent_s)).to_string())
        })
    };
    let tilt = move || {
        state.with(|s| {
            match s
                .as_ref()
                .and_then(|s| s.tilt_deg.map(|t| (t, s.thresholds.tilt_threshold_deg)))
            {
                Some((degrees, threshold)) => t_string!(
                    i18n,
                    platform.tilt,
                    degrees = format!("{degrees:.1}"),
                    threshold = format!("{threshold:.0}")
                )
                .to_string(),
                None => t_string!(i18n, platform.tilt_unknown).to_string(),
            }
        })
    };
    let counts = move || {
        state.with(|s| {
            let c = s.as_ref().map(|s| s.counts).unwrap_or_default();
            t_string!(
                i18n,
                platform.counts,
                accepted = c.samples.accepted,
                non_finite = c.samples.non_finite,
                out_of_range = c.samples.out_of_range,
                not_after_previous = c.samples.not_after_previous,
                flood = c.samples.flood,
                malformed = c.malformed,
                second_phone = c.second_phone
            )
            .to_string()
        })
    };
    let threshold = move || state.with(|s| s.as_ref().map_or(3.0, |s| s.thresholds.bump_threshold_m_s2));
    let last_bump = move || {
        state.with(|s| match s.as_ref().and_then(|s| s.bumps.last()) {
            None => t_string!(i18n, platform.no_bump).to_string(),
            Some(bump) => {
                let magnitude = format!("{:.1}", bump.peak_m_s2.unwrap_or(bump.magnitude_m_s2));
                if bump.stopped_motion {
                    t_string!(i18n, platform.last_bump_stopped, magnitude = magnitude).to_string()
                } else {
                    t_string!(i18n, platform.last_bump, magnitude = magnitude).to_string()
                }
            }
        })
    };

    let obstacle_on = move || state.with(|s| s.as_ref().is_some_and(|s| s.obstacle_stop));
    let switch = move |event: leptos::ev::Event| {
        let on = event_target_checked(&event);
        error.set(None);
        switching.set_value(Some(on));
        spawn_local(async move {
            let answer =
                client::post::<_, PlatformState>("/api/platform/obstacle", &PlatformObstacleRequest { on }).await;
            switching.set_value(None);
            match answer {
                Ok(mut answer) => {
                    answer.samples.clear();
                    state.set(Some(answer));
                }
                Err(failure) => {
                    error.set(Some(failure.into()));
                    // The box shows the switch as the server has it again.
                    state.update(|_| {});
                }
            }
        });
    };

    let aligned = move || state.with(|s| s.as_ref().is_some_and(|s| s.frame == PlatformFrame::Robot));
    let plot = Memo::new(move |_| {
        let now = state.with(|s| s.as_ref().map_or(0.0, |s| s.now_ms));
        let bumps = state.with(|s| s.as_ref().map(|s| s.bumps.clone()).unwrap_or_default());
        let per_axis = aligned();
        commanded.with(|lines| samples.with(|list| geometry(list, &bumps, lines, per_axis, now, threshold())))
    });
    let seconds = format!("{:.0}", WINDOW_MS / 1000.0);
    let plot_label = text_with(move || {
        let frame = if aligned() {
            t_string!(i18n, platform.frame_robot).to_string()
        } else {
            t_string!(i18n, platform.frame_phone).to_string()
        };
        t_string!(i18n, platform.plot_title, seconds = seconds.clone(), frame = frame).to_string()
    });
    let commanded_word = text_with(move || {
        if aligned() {
            t_string!(i18n, platform.commanded).to_string()
        } else {
            t_string!(i18n, platform.commanded_size).to_string()
        }
    });
    let align_note = text_with(move || t_string!(i18n, platform.align_to_compare).to_string());

    let align = move |_| {
        align_error.set(None);
        aligning.set(true);
        spawn_local(async move {
            let answer = client::post::<_, PlatformAlignment>("/api/platform/align", &serde_json::json!({})).await;
            aligning.set(false);
            if let Err(failure) = answer {
                align_error.set(Some(failure.into()));
            }
        });
    };
    let alignment_line = move || {
        state.with(|s| match s.as_ref().and_then(|s| s.alignment) {
            Some(a) => t_string!(
                i18n,
                platform.aligned,
                yaw = format!("{:.1}", a.yaw_deg),
                tilt = format!("{:.1}", a.tilt_deg),
                residual = format!("{:.3}", a.rms_residual_m_s2),
                pairs = a.pairs_used
            )
            .to_string(),
            None => t_string!(i18n, platform.not_aligned).to_string(),
        })
    };

    let record_error = RwSignal::new(None::<Said>);
    let recording = move || state.with(|s| s.as_ref().map(|s| s.recording).unwrap_or_default());
    let record = move |_| {
        let on = !recording().on;
        record_error.set(None);
        spawn_local(async move {
            match client::post::<_, PlatformState>("/api/platform/record", &PlatformRecordRequest { on }).await {
                Ok(mut answer) => {
                    answer.samples.clear();
                    answer.commanded.clear();
                    state.set(Some(answer));
                }
                Err(failure) => record_error.set(Some(failure.into())),
            }
        });
    };
    let record_line = move || {
        let r = recording();
        let seconds = format!("{:.1}", r.duration_s);
        match (r.on, r.rows) {
            (true, rows) => t_string!(i18n, platform.recording, seconds = seconds, rows = rows).to_string(),
            (false, 0) => t_string!(i18n, platform.record_empty).to_string(),
            (false, rows) if r.full => {
                t_string!(i18n, platform.recorded_full, seconds = seconds, rows = rows).to_string()
            }
            (false, rows) => t_string!(i18n, platform.recorded, seconds = seconds, rows = rows).to_string(),
        }
    };
    let threshold_word = text_with(move || t_string!(i18n, platform.threshold).to_string());
    let bump_word = text_with(move || t_string!(i18n, platform.bump).to_string());
    let qr = move || {
        page_url.get().map(|url| {
            let src = format!("/api/addresses/qr.svg?url={}", query_escape(&url));
            let alt = t_string!(i18n, platform.qr_alt, url = url.clone()).to_string();
            view! { <img class="platform-qr" id="platform-qr" src=src alt=alt data-url=url width="160" height="160" /> }
        })
    };

    view! {
        <p class="help">{text(i18n, |l| td_string!(l, platform.block_help))}</p>
        <div class="platform-join">
            {qr}
            <a href="/platform" class="platform-link" id="platform-link">
                {text(i18n, |l| td_string!(l, platform.open_page))}
            </a>
        </div>
        <p class="platform-phone" id="platform-phone" data-connected=move || connected().to_string()>
            {phone_line}
            " "
            {silent}
        </p>
        <p class="platform-tilt" id="platform-tilt">{tilt}</p>
        <p class="hint platform-counts" id="platform-counts">{counts}</p>
        <label class="platform-switch">
            <input type="checkbox" id="platform-obstacle" prop:checked=obstacle_on on:change=switch />
            {text(i18n, |l| td_string!(l, platform.obstacle))}
        </label>
        <p class="hint">
            {move || t_string!(i18n, platform.obstacle_help, threshold = format!("{:.1}", threshold())).to_string()}
        </p>
        <SaidErrorLine error id="platform-obstacle-error" />
        <div class="platform-align">
            <button type="button" id="platform-align" on:click=align disabled=move || aligning.get() || !connected()>
                {move || {
                    if aligning.get() {
                        t_string!(i18n, platform.aligning).to_string()
                    } else {
                        t_string!(i18n, platform.align).to_string()
                    }
                }}
            </button>
            <p class="hint">{text(i18n, |l| td_string!(l, platform.align_help))}</p>
            <p class="platform-alignment" id="platform-alignment" data-aligned=move || aligned().to_string()>
                {alignment_line}
            </p>
            <SaidErrorLine error=align_error id="platform-align-error" />
        </div>
        <Show when=move || live.role() == Some(Role::Teacher)>
            <DesignateList state />
        </Show>
        <PlatformPlot geometry=plot label=plot_label threshold_word bump_word commanded_word align_note />
        <p class="platform-last-bump" id="platform-last-bump">{last_bump}</p>
        <div class="platform-record">
            <button type="button" id="platform-record" on:click=record data-on=move || recording().on.to_string()>
                {move || {
                    if recording().on {
                        t_string!(i18n, platform.stop_recording).to_string()
                    } else {
                        t_string!(i18n, platform.record).to_string()
                    }
                }}
            </button>
            <Show when=move || { recording().rows > 0 }>
                <a href="/api/platform/record.csv" download="" class="button-link" id="platform-csv">
                    {text(i18n, |l| td_string!(l, platform.download_csv))}
                </a>
            </Show>
            <p class="hint" id="platform-record-state">{record_line}</p>
            <p class="hint">{text(i18n, |l| td_string!(l, platform.record_help))}</p>
            <SaidErrorLine error=record_error id="platform-record-error" />
        </div>
    }
}

/// Keeps the commanded lines of the window: a line seen again (by its start) replaces the old copy, since it may
/// have been braked meanwhile; lines that ended before `start` go.
fn merge_lines(list: &mut Vec<PlatformCommandedLine>, fresh: Vec<PlatformCommandedLine>, start: f64) {
    for line in fresh {
        match list.iter_mut().find(|old| old.start_at_ms == line.start_at_ms) {
            Some(old) => *old = line,
            None => list.push(line),
        }
    }
    list.retain(|line| {
        let end = line.steps.last().map_or(0.0, |step| step.to_s);
        line.start_at_ms + end * 1000.0 >= start
    });
    list.sort_by(|a, b| a.start_at_ms.total_cmp(&b.start_at_ms));
}

/// `text` as a query value: every byte but the unreserved ones percent-encoded.
fn query_escape(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for byte in text.bytes() {
        if byte.is_ascii_alphanumeric() || b"-._~".contains(&byte) {
            escaped.push(byte as char);
        } else {
            escaped.push_str(&format!("%{byte:02X}"));
        }
    }
    escaped
}

#[cfg(test)]
mod tests {
    use super::{merge_lines, query_escape};
    use crate::wire::PlatformCommandedLine;
    use cablebot_shared::sensors::AccelStep;
    use cablebot_shared::Vec3;

    fn line(start_at_ms: f64, to_s: f64) -> PlatformCommandedLine {
        PlatformCommandedLine {
            start_at_ms,
            steps: vec![AccelStep {
                from_s: 0.0,
                to_s,
                accel_m_s2: Vec3::new(0.2, 0.0, 0.0),
            }],
        }
    }

    #[test]
    fn a_line_seen_again_replaces_its_old_copy_and_lines_before_the_window_go() {
        let mut list = vec![line(1_000.0, 0.5), line(5_000.0, 2.0)];
        merge_lines(&mut list, vec![line(5_000.0, 0.8), line(7_000.0, 1.0)], 2_000.0);
        assert_eq!(list, vec![line(5_000.0, 0.8), line(7_000.0, 1.0)]);
    }

    #[test]
    fn a_url_goes_into_a_query_value_unchanged_once_decoded() {
        assert_eq!(
            query_escape("http://[::1]:8080/platform?a=b&c"),
            "http%3A%2F%2F%5B%3A%3A1%5D%3A8080%2Fplatform%3Fa%3Db%26c"
        );
        assert_eq!(query_escape("é"), "%C3%A9");
    }
}
