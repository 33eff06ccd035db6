//! Step 2 of the self-calibration: what was measured by hand — the tape distances between coils and their
//! heights above the floor, each with its σ. They fix what the poses alone cannot see (the weak shape mode
//! of a near-flat robot). Prefilled from the session, else from the Setup page's trilateration.

use super::super::tape::{TapeMeasurements, PAIRS};
use super::state::{use_selfcal, PriorsForm, SelfCal};
use crate::client::{self, Failure};
use crate::components::decimal_input::DecimalInput;
use crate::format::{fixed, parse_number};
use crate::i18n::*;
use crate::live::{use_live, Live, Notice};
use crate::text::{text, ErrorLine};
use crate::wire::{HeightPriorEntry, Priors, PriorsRequest, TapePrior};
use cablebot_shared::coil_name;
use leptos::prelude::*;

type I18n = leptos_i18n::I18nContext<Locale>;

#[component]
pub fn Priors() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let selfcal = use_selfcal();
    let form = selfcal.priors;
    let error = RwSignal::new(None::<String>);
    let from_setup = RwSignal::new(false);
    // Once the session is read: its priors if it has some, else what the Setup page measured.
    Effect::new(move |filled: Option<bool>| {
        if filled == Some(true) || !selfcal.loaded.get() {
            return filled.unwrap_or(false);
        }
        let priors = selfcal.session.with_untracked(|s| s.priors.clone());
        if priors.tape.is_empty() && priors.heights.is_empty() {
            if let Some(typed) = TapeMeasurements::recall() {
                form.fill_from_setup(&typed);
                from_setup.set(true);
            }
        } else {
            form.fill_from_session(&priors);
        }
        true
    });
    let save = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        match form.parse(i18n) {
            Err(reason) => error.set(Some(reason)),
            Ok(request) => {
                error.set(None);
                send_priors(live, selfcal, request, move |live, priors: Priors| {
                    live.notice.set(Some(Notice::Done {
                        what: t_string!(
                            i18n,
                            selfcal.priors_saved,
                            tape = priors.tape.len(),
                            heights = priors.heights.len()
                        )
                        .to_string(),
                    }));
                });
            }
        }
    };
    let field = move |id: String, label: String, signal: RwSignal<String>| {
        view! {
            <label for=id.clone()>{label}</label>
            <DecimalInput value={signal} {..} id=id />
        }
    };
    view! {
        <>
            // Every order here is the teacher's: the server refuses the others, the page says so and greys it.
            <fieldset class="teacher-only" disabled=move || !live.may_set_up()>
            <p class="help">{text(i18n, |l| td_string!(l, selfcal.priors_help))}</p>
            <Show when=move || from_setup.get()>
                <p class="hint" id="selfcal-priors-from-setup">{text(i18n, |l| td_string!(l, selfcal.priors_from_setup))}</p>
            </Show>
            <form class="priors" on:submit=save novalidate>
                <fieldset>
                    <legend>{text(i18n, |l| td_string!(l, setup.distances))}</legend>
                    <div class="pairs">
                        {PAIRS
                            .into_iter()
                            .zip(form.distances)
                            .map(|(pair, signal)| field(format!("prior-{}", pair.to_lowercase()), format!("{pair} (m)"), signal))
                            .collect_view()}
                        {field("prior-tape-sigma".into(), "σ (mm)".into(), form.tape_sigma_mm)}
                    </div>
                </fieldset>
                <fieldset>
                    <legend>{text(i18n, |l| td_string!(l, selfcal.heights))}</legend>
                    <div class="pairs">
                        {form
                            .heights
                            .into_iter()
                            .enumerate()
                            .map(|(i, signal)| {
                                let name = coil_name(i);
                                field(format!("prior-h{}", name.to_ascii_lowercase()), format!("{name} (m)"), signal)
                            })
                            .collect_view()}
                        {field("prior-height-sigma".into(), "σ (mm)".into(), form.height_sigma_mm)}
                    </div>
                </fieldset>
                <ErrorLine error />
                <button type="submit" class="primary wide" id="selfcal-save-priors">
                    {text(i18n, |l| td_string!(l, selfcal.save_priors))}
                </button>
            </form>
            </fieldset>
        </>
    }
}

/// Sends the priors with the page's notice for a refusal; `done` gets what the server kept.
fn send_priors(live: Live, selfcal: SelfCal, request: PriorsRequest, done: impl FnOnce(Live, Priors) + 'static) {
    live.notice.set(None);
    leptos::task::spawn_local(async move {
        match post_priors(selfcal, &request).await {
            Ok(priors) => done(live, priors),
            Err(failure) => live.notice.set(Some(Notice::from(failure))),
        }
    });
}

/// Sends the priors; the session keeps them (and drops its fit).
pub async fn post_priors(selfcal: SelfCal, request: &PriorsRequest) -> Result<Priors, Failure> {
    let priors = client::post::<_, Priors>("/api/calibration/priors", request).await?;
    selfcal.session.update(|s| {
        s.priors = priors.clone();
        s.report = None;
    });
    selfcal.applied.set(None);
    Ok(priors)
}

impl PriorsForm {
    fn fill_from_setup(&self, typed: &TapeMeasurements) {
        for (k, signal) in self.distances.iter().enumerate() {
            signal.set(typed.distance(k));
        }
        for (i, signal) in self.heights.iter().enumerate() {
            signal.set(typed.height(i));
        }
    }

    fn fill_from_session(&self, priors: &Priors) {
        for (k, signal) in self.distances.iter().enumerate() {
            let found = priors.tape.iter().find(|t| t.pair == PAIRS[k]);
            signal.set(found.map(|t| fixed(t.distance_m, 4)).unwrap_or_default());
        }
        for (i, signal) in self.heights.iter().enumerate() {
            let found = priors.heights.iter().find(|h| h.coil == coil_name(i).to_string());
            signal.set(found.map(|h| fixed(h.height_m, 4)).unwrap_or_default());
        }
        let sigma_mm = |s: Option<f64>| fixed(s.unwrap_or(0.001) * 1000.0, 1);
        if let Some(t) = priors.tape.first() {
            self.tape_sigma_mm.set(sigma_mm(t.sigma_m));
        }
        if let Some(h) = priors.heights.first() {
            self.height_sigma_mm.set(sigma_mm(h.sigma_m));
        }
    }

    /// The typed priors as a request: blank fields are left out; a bad one is named.
    pub fn parse(&self, i18n: I18n) -> Result<PriorsRequest, String> {
        let sigma = |signal: RwSignal<String>, field: &str| -> Result<f64, String> {
            signal
                .with_untracked(|t| parse_number(t))
                .filter(|mm| *mm > 0.0 && *mm <= 1000.0)
                .map(|mm| mm / 1000.0)
                .ok_or_else(|| t_string!(i18n, selfcal.bad_sigma, field = field.to_string()).to_string())
        };
        let tape_sigma = sigma(self.tape_sigma_mm, t_string!(i18n, setup.distances))?;
        let height_sigma = sigma(self.height_sigma_mm, t_string!(i18n, selfcal.heights))?;
        let mut request = PriorsRequest::default();
        for (k, signal) in self.distances.iter().enumerate() {
            if let Some(distance_m) = typed(signal, PAIRS[k], i18n)? {
                request.tape.push(TapePrior {
                    pair: PAIRS[k].to_string(),
                    distance_m,
                    sigma_m: Some(tape_sigma),
                });
            }
        }
        for (i, signal) in self.heights.iter().enumerate() {
            let name = format!("{} ({})", coil_name(i), t_string!(i18n, setup.height));
            if let Some(height_m) = typed(signal, &name, i18n)? {
                request.heights.push(HeightPriorEntry {
                    coil: coil_name(i).to_string(),
                    height_m,
                    sigma_m: Some(height_sigma),
                });
            }
        }
        Ok(request)
    }
}

/// A typed number, `None` when blank.
fn typed(signal: &RwSignal<String>, field: &str, i18n: I18n) -> Result<Option<f64>, String> {
    signal.with_untracked(|text| {
        if text.trim().is_empty() {
            return Ok(None);
        }
        parse_number(text)
            .map(Some)
            .ok_or_else(|| t_string!(i18n, setup.not_a_number, field = field.to_string()).to_string())
    })
}
