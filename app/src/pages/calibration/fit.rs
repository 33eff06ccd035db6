//! Step 3 of the self-calibration: fit the coils and the cable zeros to the recorded poses and the measured
//! priors, and say how far to trust the result — residual per pose, 95 % uncertainty per coil and the
//! verdict against the stated thresholds. Data that cannot determine the robot come back with what to add.

use super::priors::post_priors;
use super::state::{refusal_body, use_selfcal, Run};
use crate::client;
use crate::format::{fixed, fixed3};
use crate::i18n::*;
use crate::live::{use_live, Notice};
use crate::text::{text, text_with, ErrorLine, Pick};
use crate::wire::{ErrorBody, FitRequest};
use cablebot_shared::calibration::report::INTERVAL_95;
use cablebot_shared::{coil_name, CalibrationReport, CalibrationVerdict, DrumRadiusFit};
use leptos::prelude::*;

const RADIUS_FITS: [DrumRadiusFit; 3] = [DrumRadiusFit::Fixed, DrumRadiusFit::Shared, DrumRadiusFit::PerWinch];

#[component]
pub fn Fit() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let selfcal = use_selfcal();
    let radius = RwSignal::new(DrumRadiusFit::Fixed);
    let fitting = RwSignal::new(false);
    let form_error = RwSignal::new(None::<String>);

    // The typed priors go first (they may have changed since step 2), then the fit.
    let fit = move |_| {
        let priors = match selfcal.priors.parse(i18n) {
            Ok(request) => request,
            Err(reason) => {
                form_error.set(Some(reason));
                return;
            }
        };
        form_error.set(None);
        fitting.set(true);
        live.notice.set(None);
        leptos::task::spawn_local(async move {
            if let Err(failure) = post_priors(selfcal, &priors).await {
                live.notice.set(Some(Notice::from(failure)));
                fitting.set(false);
                return;
            }
            let request = FitRequest {
                drum_radius: Some(radius.get_untracked()),
                length_sigma_m: None,
            };
            match client::post::<_, CalibrationReport>("/api/calibration/fit", &request).await {
                Ok(report) => {
                    selfcal.refusal.set(None);
                    selfcal.applied.set(None);
                    selfcal.session.update(|s| s.report = Some(report.clone()));
                    selfcal
                        .fitted_from
                        .set(live.robot.with_untracked(|info| info.robot.coils.clone()));
                    selfcal.report.set(Some(report));
                }
                Err(failure) => match refusal_body(&failure) {
                    Some(body) => selfcal.refusal.set(Some(body)),
                    None => live.notice.set(Some(Notice::from(failure))),
                },
            }
            fitting.set(false);
        });
    };

    view! {
        <>
            // Every order here is the teacher's: the server refuses the others, the page says so and greys it.
            <fieldset class="teacher-only" disabled=move || !live.may_set_up()>
            <p class="help">{text(i18n, |l| td_string!(l, selfcal.fit_help))}</p>
            <fieldset class="choices" id="selfcal-radius">
                <legend>{text(i18n, |l| td_string!(l, selfcal.radius))}</legend>
                {RADIUS_FITS
                    .into_iter()
                    .map(|choice| {
                        let pick: Pick = match choice {
                            DrumRadiusFit::Fixed => |l| td_string!(l, selfcal.radius_fixed),
                            DrumRadiusFit::Shared => |l| td_string!(l, selfcal.radius_shared),
                            DrumRadiusFit::PerWinch => |l| td_string!(l, selfcal.radius_per_winch),
                        };
                        let label = text(i18n, pick);
                        let value = serde_json::to_value(choice).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default();
                        view! {
                            <label class="check" class:selected=move || radius.get() == choice>
                                <input
                                    type="radio"
                                    name="selfcal-radius"
                                    value=value
                                    prop:checked=move || radius.get() == choice
                                    on:change=move |_| radius.set(choice)
                                />
                                <span>{label}</span>
                            </label>
                        }
                    })
                    .collect_view()}
            </fieldset>
            <ErrorLine error=form_error />
            <button
                type="button"
                class="primary wide"
                id="selfcal-fit-button"
                disabled=move || fitting.get() || selfcal.run.with(Run::busy)
                on:click=fit
            >
                {text(i18n, |l| td_string!(l, selfcal.fit))}
            </button>
            {move || selfcal.refusal.get().map(|body| view! { <RefusalView body /> })}
            {move || {
                selfcal
                    .report
                    .get()
                    .map(|report| {
                        let stale = selfcal.session.with(|s| s.report.is_none()) && selfcal.applied.with(Option::is_none);
                        view! { <ReportView report stale /> }
                    })
            }}
            </fieldset>
        </>
    }
}

/// The fit was refused: what the server says to add, and where in the procedure to add it.
#[component]
fn RefusalView(body: ErrorBody) -> impl IntoView {
    let i18n = use_i18n();
    let lead: Pick = if body.field.as_deref() == Some("priors") {
        |l| td_string!(l, selfcal.refused_priors)
    } else {
        |l| td_string!(l, selfcal.refused_poses)
    };
    let lead = text(i18n, lead);
    view! {
        <div class="fit-refused" id="selfcal-refused" role="alert">
            <p><strong>{lead}</strong></p>
            <p class="server-reason">{move || crate::said::said(i18n.get_locale(), &body.said)}</p>
        </div>
    }
}

#[component]
fn ReportView(report: CalibrationReport, stale: bool) -> impl IntoView {
    let i18n = use_i18n();
    let configured = use_selfcal().fitted_from.get_untracked();
    let coils = report
        .coils
        .iter()
        .zip(&report.coil_uncertainty)
        .enumerate()
        .map(|(i, (c, u))| {
            let moved_mm = configured.get(i).map(|old| (c - old).norm() * 1000.0);
            view! {
                <tr data-coil=coil_name(i).to_string()>
                    <th scope="row">{coil_name(i).to_string()}</th>
                    <td>{fixed3(c.x)}</td>
                    <td>{fixed3(c.y)}</td>
                    <td>{fixed3(c.z)}</td>
                    <td class="moved">{moved_mm.map(|mm| fixed(mm, 1)).unwrap_or_default()}</td>
                    <td class="u95">{fixed(u.worst_95_m() * 1000.0, 1)}</td>
                </tr>
            }
        })
        .collect_view();
    let offsets = report
        .offsets
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let radius = report.drum_radii.get(i).map(|r| {
                view! {
                    <td>{fixed(r.value_m * 1000.0, 3)} " ± " {fixed(INTERVAL_95 * r.sigma_m * 1000.0, 3)}</td>
                }
            });
            view! {
                <tr>
                    <th scope="row">{coil_name(i).to_string()}</th>
                    <td>{fixed(o.value_m, 4)}</td>
                    <td>{fixed(INTERVAL_95 * o.sigma_m * 1000.0, 1)}</td>
                    {radius}
                </tr>
            }
        })
        .collect_view();
    let radius_header = (!report.drum_radii.is_empty())
        .then(|| view! { <th scope="col">{text(i18n, |l| td_string!(l, selfcal.radius_column))}</th> });
    view! {
        <div class="fit-report" id="selfcal-report">
            {stale.then(|| view! { <p class="hint stale">{text(i18n, |l| td_string!(l, selfcal.stale))}</p> })}
            <VerdictView verdict=report.verdict.clone() />
            <h3 class="sub" id="selfcal-coils-title">{text(i18n, |l| td_string!(l, selfcal.coils_title))}</h3>
            <div class="table-scroll" tabindex="0" role="region" aria-labelledby="selfcal-coils-title">
                <table class="fit-coils" id="selfcal-coils">
                    <thead>
                        <tr>
                            <th scope="col">{text(i18n, |l| td_string!(l, status.coil))}</th>
                            <th scope="col">"x (m)"</th>
                            <th scope="col">"y (m)"</th>
                            <th scope="col">"z (m)"</th>
                            <th scope="col">{text(i18n, |l| td_string!(l, selfcal.moved))}</th>
                            <th scope="col">{text(i18n, |l| td_string!(l, selfcal.u95))}</th>
                        </tr>
                    </thead>
                    <tbody>{coils}</tbody>
                </table>
            </div>
            <p class="hint">{text(i18n, |l| td_string!(l, selfcal.coils_hint))}</p>
            <h3 class="sub">{text(i18n, |l| td_string!(l, selfcal.offsets_title))}</h3>
            <table class="fit-offsets">
                <thead>
                    <tr>
                        <th scope="col">{text(i18n, |l| td_string!(l, status.coil))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, selfcal.offset))}</th>
                        <th scope="col">{text(i18n, |l| td_string!(l, selfcal.offset_95))}</th>
                        {radius_header}
                    </tr>
                </thead>
                <tbody>{offsets}</tbody>
            </table>
            <PoseResiduals report=report.clone() />
            <p class="hint">
                {
                    let (chi2, iterations, rms) = (fixed(report.chi2_per_dof, 2), report.iterations, fixed(report.rms_mm, 2));
                    text_with(move || {
                        t_string!(i18n, selfcal.fit_figures, chi2 = chi2.clone(), iterations = iterations, rms = rms.clone()).to_string()
                    })
                }
            </p>
        </div>
    }
}

/// The verdict: passed or not, and each figure against its threshold.
#[component]
fn VerdictView(verdict: CalibrationVerdict) -> impl IntoView {
    let i18n = use_i18n();
    let v = &verdict;
    let rows = view! {
        {verdict_row(text(i18n, |l| td_string!(l, selfcal.verdict_coil)), v.worst_coil_95_mm, v.coil_95_threshold_mm)}
        {verdict_row(text(i18n, |l| td_string!(l, selfcal.verdict_offset)), v.worst_offset_95_mm, v.offset_95_threshold_mm)}
        {verdict_row(text(i18n, |l| td_string!(l, selfcal.verdict_rms)), v.rms_mm, v.rms_threshold_mm)}
        {verdict_row(text(i18n, |l| td_string!(l, selfcal.verdict_worst)), v.worst_residual_mm, v.residual_threshold_mm)}
    };
    view! {
        <div class="verdict" class:passed=verdict.passed id="selfcal-verdict" data-passed=verdict.passed.to_string()>
            <p class="verdict-line">
                {
                    let line: Pick = if verdict.passed {
                        |l| td_string!(l, selfcal.passed)
                    } else {
                        |l| td_string!(l, selfcal.failed)
                    };
                    text(i18n, line)
                }
            </p>
            <table>
                <tbody>{rows}</tbody>
            </table>
        </div>
    }
}

/// One figure of the verdict against its threshold.
fn verdict_row(label: impl IntoView + 'static, value: f64, threshold: f64) -> impl IntoView {
    let ok = value <= threshold;
    view! {
        <tr class:fails=!ok>
            <th scope="row">{label}</th>
            <td>{fixed(value, 1)} " mm"</td>
            <td>"≤ " {fixed(threshold, 1)} " mm"</td>
            <td>{if ok { "✓" } else { "✗" }}</td>
        </tr>
    }
}

/// Residual per pose: a bar per pose (RMS over its cables), its worst cable against the threshold.
#[component]
fn PoseResiduals(report: CalibrationReport) -> impl IntoView {
    let i18n = use_i18n();
    let threshold = report.verdict.residual_threshold_mm;
    let rows = report
        .poses
        .iter()
        .enumerate()
        .map(|(k, pose)| {
            let worst = pose.residuals_mm.iter().fold(0.0_f64, |w, r| w.max(r.abs()));
            let width = (100.0 * pose.rms_mm / threshold).clamp(0.0, 100.0);
            view! {
                <li class:fails={worst > threshold}>
                    <span class="n">{format!("#{}", k + 1)}</span>
                    <span class="bar"><span style=format!("width: {width:.0}%")></span></span>
                    <span class="mm">{fixed(pose.rms_mm, 2)} " mm"</span>
                </li>
            }
        })
        .collect_view();
    view! {
        <h3 class="sub">{text(i18n, |l| td_string!(l, selfcal.residuals_title))}</h3>
        <p class="hint">{
            let threshold = fixed(threshold, 1);
            text_with(move || t_string!(i18n, selfcal.residuals_help, threshold = threshold.clone()).to_string())
        }</p>
        <ol class="pose-residuals" id="selfcal-pose-residuals">{rows}</ol>
    }
}
