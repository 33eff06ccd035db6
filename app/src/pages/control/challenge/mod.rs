//! The Pythagoras challenge: the teacher sets a target and a radius and picks the mode; while it runs every
//! device sees the timer and the distance to the target, and the student only the mode's controls; the
//! server detects success, or the teacher judges it by eye (a real target shown by hand). Between rounds the
//! platform goes back to the start. The rounds of the session follow as a table, the class summary and a CSV.

mod results;
mod setup;

use crate::client;
use crate::format::{fixed, point};
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use crate::wire::{ChallengeMode, ChallengeResult, ChallengeState, Role};
use leptos::prelude::*;
use leptos::task::spawn_local;
use results::Results;
use setup::SetupForm;

#[component]
pub fn Challenge(
    /// A point tapped on the picture's top view (x, y in metres), for the target.
    picked: RwSignal<Option<[f64; 2]>>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let results = RwSignal::new(Vec::<ChallengeResult>::new());
    let refresh = move || {
        spawn_local(async move {
            if let Ok(list) = client::get::<Vec<ChallengeResult>>("/api/challenge/results").await {
                results.set(list);
            }
        })
    };
    let running = Memo::new(move |_| live.state.with(|state| state.challenge.is_some()));
    // Read at the start, and again whenever a round ends (success or stop): the new row is the last one.
    let ended_here = RwSignal::new(false);
    Effect::new(move |before: Option<bool>| {
        let now = running.get();
        if before.is_none() || (before == Some(true) && !now) {
            refresh();
        }
        if before == Some(true) && !now {
            ended_here.set(true);
        }
        if now {
            ended_here.set(false);
        }
        now
    });
    let last = move || ended_here.get().then(|| results.with(|r| r.last().cloned())).flatten();
    view! {
        <>
            <p class="help">{text(i18n, |l| td_string!(l, challenge.help))}</p>
            <Show
                when=move || running.get()
                fallback=move || {
                    view! {
                        <Show
                            when=move || live.may_set_up()
                            fallback=move || view! { <p class="hint">{text(i18n, |l| td_string!(l, challenge.waiting))}</p> }
                        >
                            <SetupForm picked />
                        </Show>
                    }
                }
            >
                <Running />
            </Show>
            {move || last().map(|result| view! { <LastResult result /> })}
            <Show when=move || !running.get() && live.may_set_up() && results.with(|r| !r.is_empty())>
                <BackToStart />
            </Show>
            <Results results />
        </>
    }
}

/// The round being played: timer, distance, target, mode; the teacher may end it.
#[component]
fn Running() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let challenge = move || live.state.with(|state| state.challenge.clone());
    // What changes rarely is a memo, so only the timer's and the distance's text change 50 times a second.
    let fixed_part = Memo::new(move |_| {
        challenge().map(|c| ChallengeState {
            elapsed_s: 0.0,
            distance_m: None,
            ..c
        })
    });
    let elapsed = move || challenge().map(|c| fixed(c.elapsed_s, 1)).unwrap_or_default();
    let distance = move || {
        challenge()
            .and_then(|c| c.distance_m)
            .map(|d| format!("{} m", fixed(d, 3)))
            .unwrap_or_else(|| "–".into())
    };
    let inside = move || challenge().is_some_and(|c| c.distance_m.is_some_and(|d| d <= c.radius_m));
    let teacher = move || matches!(live.role(), Some(Role::Teacher | Role::Demo));
    view! {
        <div class="challenge-live" id="challenge-live" class:inside=inside>
            <div class="challenge-figures">
                <div>
                    <span class="label">{text(i18n, |l| td_string!(l, challenge.time))}</span>
                    <output class="big" id="challenge-timer">
                        {elapsed}
                        " s"
                    </output>
                </div>
                <div>
                    <span class="label">{text(i18n, |l| td_string!(l, challenge.distance))}</span>
                    <output class="big" id="challenge-distance">
                        {distance}
                    </output>
                </div>
            </div>
            {move || {
                fixed_part
                    .get()
                    .map(|c| {
                        let mode = c.mode;
                        let target = match &c.target_name {
                            Some(name) => format!("\u{201c}{name}\u{201d} ({} m)", point(c.target)),
                            None => format!("({}) m", point(c.target)),
                        };
                        view! {
                            <p class="challenge-about" data-mode=mode.as_str()>
                                {move || mode_label(i18n, mode)}
                                " · "
                                {t!(i18n, challenge.target_is, target = target.clone())}
                                " · "
                                {t!(i18n, challenge.radius_is, cm = fixed(c.radius_m * 100.0, 1))}
                                {c.student.clone().map(|s| format!(" · {s}"))}
                            </p>
                        }
                    })
            }}
            <Show when=teacher>
                <div class="challenge-judge">
                    // A real target shown by hand: only the teacher's eye can tell the robot it was reached.
                    <button
                        type="button"
                        class="wide primary"
                        id="challenge-success"
                        on:click=move |_| live.send("/api/challenge/success", serde_json::json!({}))
                    >
                        {text(i18n, |l| td_string!(l, challenge.judge_success))}
                    </button>
                    <button
                        type="button"
                        class="wide danger"
                        id="challenge-stop"
                        on:click=move |_| live.send("/api/challenge/stop", serde_json::json!({}))
                    >
                        {text(i18n, |l| td_string!(l, challenge.stop))}
                    </button>
                </div>
            </Show>
        </div>
    }
}

/// Between rounds: the platform back where the last round started, so every student starts from the same place.
#[component]
fn BackToStart() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    view! {
        <div class="challenge-back">
            <button
                type="button"
                class="wide"
                id="challenge-back"
                disabled=move || live.state.with(|state| state.motion.is_some())
                on:click=move |_| live.send("/api/challenge/back_to_start", serde_json::json!({}))
            >
                {text(i18n, |l| td_string!(l, challenge.back_to_start))}
            </button>
            <p class="hint">{text(i18n, |l| td_string!(l, challenge.back_hint))}</p>
        </div>
    }
}

#[component]
fn LastResult(result: ChallengeResult) -> impl IntoView {
    let i18n = use_i18n();
    let who = result.student.clone().map(|s| format!("{s}: ")).unwrap_or_default();
    let time = fixed(result.time_s, 1);
    let mode = result.mode;
    let text = move || {
        let mode = mode_label(i18n, mode);
        if result.success {
            t_string!(
                i18n,
                challenge.success,
                who = who.clone(),
                seconds = time.clone(),
                mode = mode
            )
            .to_string()
        } else {
            t_string!(
                i18n,
                challenge.failure,
                who = who.clone(),
                seconds = time.clone(),
                mode = mode
            )
            .to_string()
        }
    };
    view! {
        <p class="challenge-last" class:success=result.success id="challenge-last" role="status">
            {text}
        </p>
    }
}

/// The mode in one word, for the table and the chart.
pub fn mode_word(i18n: leptos_i18n::I18nContext<Locale>, mode: ChallengeMode) -> String {
    match mode {
        ChallengeMode::Coils => t_string!(i18n, challenge.mode_coils_short),
        ChallengeMode::Cartesian => t_string!(i18n, challenge.mode_cartesian_short),
    }
    .to_string()
}

pub fn mode_label(i18n: leptos_i18n::I18nContext<Locale>, mode: ChallengeMode) -> String {
    match mode {
        ChallengeMode::Coils => t_string!(i18n, challenge.mode_coils),
        ChallengeMode::Cartesian => t_string!(i18n, challenge.mode_cartesian),
    }
    .to_string()
}
