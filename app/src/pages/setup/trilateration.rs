//! Trilateration: measure the six distances between the coils with a tape (and, better, their heights above
//! the floor), and get their coordinates with how far to trust them — the residual of every distance, how far
//! a tape error moves each coil, whether the distances alone could tell the heights apart, and the mirror
//! convention. All of it is computed here in the browser by the shared geometry code.

use super::super::tape::{TapeMeasurements, PAIRS};
use crate::components::block::Block;
use crate::components::decimal_input::DecimalInput;
use crate::format::{fixed, fixed3, millimetres, parse_number};
use crate::i18n::*;
use crate::live::use_live;
use crate::text::{text, text_with};
use cablebot_shared::{
    coil_name, coplanarity, trilaterate, trilateration_report, Coplanarity, TetraDistances, Trilateration,
    TrilaterationOptions, TrilaterationReport, DEFAULT_TAPE_ERROR_M,
};
use leptos::either::Either;
use leptos::prelude::*;

/// Above this rms residual the tape measurements do not describe one rigid set of coils.
const RMS_WARNING_MM: f64 = 10.0;

/// What "Solve" found.
#[derive(Debug, Clone, PartialEq)]
enum Solved {
    /// Distances and heights: the least-squares layout with its honesty report.
    WithHeights(TrilaterationReport),
    /// Distances only: the plain 3-D solution, and whether those distances can tell the heights apart.
    DistancesOnly(Trilateration, Option<Coplanarity>),
    /// Distances and the stated assumption that every coil is at one height (identical tripods), m: solved
    /// like measured heights, so the residuals show where the distances contradict the assumption.
    AtOneHeight(TrilaterationReport, f64),
}

#[component]
pub fn TrilaterationBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let distances = PAIRS.map(|_| RwSignal::new(String::new()));
    let heights = [0; 4].map(|_| RwSignal::new(String::new()));
    let one_height = RwSignal::new(String::new());
    let tape_error_mm = RwSignal::new(fixed(DEFAULT_TAPE_ERROR_M * 1000.0, 0));
    let result = RwSignal::new(None::<Result<Solved, String>>);
    // What this browser measured last time comes back, so a page reload does not lose the tape work.
    Effect::new(move |_| {
        if let Some(typed) = TapeMeasurements::recall() {
            for (k, signal) in distances.iter().enumerate() {
                signal.set(typed.distance(k));
            }
            for (i, signal) in heights.iter().enumerate() {
                signal.set(typed.height(i));
            }
        }
    });

    let solve = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        TapeMeasurements {
            distances: distances.iter().map(|s| s.get_untracked()).collect(),
            heights: heights.iter().map(|s| s.get_untracked()).collect(),
        }
        .remember();
        result.set(Some(solve_typed(i18n, &distances, &heights, one_height, tape_error_mm)));
    };
    let save = move |_| {
        if let Some(Ok(Solved::WithHeights(report) | Solved::AtOneHeight(report, _))) = result.get_untracked() {
            let coils = report.solution.coils.iter().map(|c| [c.x, c.y, c.z]).collect();
            super::save_coils(live, coils, t_string!(i18n, setup.coils_saved).to_string());
        }
    };

    let input = move |id: String, label: String, signal: RwSignal<String>| {
        view! {
            <label for=id.clone()>{label}</label>
            <DecimalInput value={signal} {..} id=id />
        }
    };

    view! {
        <Block id="trilateration" title=move || text(i18n, |l| td_string!(l, setup.trilateration_title))>
            <p class="help">{text(i18n, |l| td_string!(l, setup.trilateration_help))}</p>
            <form class="trilateration" on:submit=solve novalidate>
                <fieldset>
                    <legend>{text(i18n, |l| td_string!(l, setup.distances))}</legend>
                    <div class="pairs">
                        {PAIRS
                            .into_iter()
                            .zip(distances)
                            .map(|(pair, signal)| input(format!("tri-{}", pair.to_lowercase()), format!("{pair} (m)"), signal))
                            .collect_view()}
                    </div>
                </fieldset>
                <fieldset>
                    <legend>{text(i18n, |l| td_string!(l, setup.heights))}</legend>
                    <p class="help">{text(i18n, |l| td_string!(l, setup.heights_why))}</p>
                    <div class="pairs">
                        {heights
                            .into_iter()
                            .enumerate()
                            .map(|(i, signal)| {
                                let name = coil_name(i);
                                input(format!("tri-h{}", name.to_ascii_lowercase()), format!("{name} (m)"), signal)
                            })
                            .collect_view()}
                    </div>
                </fieldset>
                <div class="one-height">
                    <p class="help">{text(i18n, |l| td_string!(l, setup.one_height_why))}</p>
                    <label for="tri-one-height">{text(i18n, |l| td_string!(l, setup.one_height))}</label>
                    <DecimalInput value={one_height} {..} id="tri-one-height" />
                </div>
                <div class="tape-error">
                    <label for="tri-tape-error">{text(i18n, |l| td_string!(l, trilat_report.tape_error))}</label>
                    <DecimalInput value={tape_error_mm} {..} id="tri-tape-error" />
                </div>
                <button type="submit" class="primary wide" id="tri-solve">
                    {text(i18n, |l| td_string!(l, setup.solve))}
                </button>
            </form>
            <div class="tri-result" id="tri-result" aria-live="polite">
                {move || {
                    result
                        .get()
                        .map(|outcome| match outcome {
                            Err(reason) => Either::Left(view! { <p class="refused" id="tri-error">{reason}</p> }),
                            Ok(solved) => Either::Right(view! { <SolvedView solved /> }),
                        })
                }}
            </div>
            <Show when=move || matches!(result.get(), Some(Ok(Solved::WithHeights(_) | Solved::AtOneHeight(..))))>
                <button type="button" class="primary wide" id="tri-save" disabled=move || !live.may_set_up() on:click=save>
                    {text(i18n, |l| td_string!(l, setup.use_coordinates))}
                </button>
            </Show>
        </Block>
    }
}

/// Solves what was typed: heights all given → the least-squares solution and its report; none but one height
/// for all → the same under that assumption; none at all → the plain one; some → an error naming the first
/// missing height.
fn solve_typed(
    i18n: leptos_i18n::I18nContext<Locale>,
    distances: &[RwSignal<String>; 6],
    heights: &[RwSignal<String>; 4],
    one_height: RwSignal<String>,
    tape_error_mm: RwSignal<String>,
) -> Result<Solved, String> {
    let mut d = [0.0; 6];
    for (i, signal) in distances.iter().enumerate() {
        d[i] = signal
            .with_untracked(|text| parse_number(text))
            .ok_or_else(|| t_string!(i18n, setup.not_a_number, field = PAIRS[i]).to_string())?;
    }
    let tape_error_m = tape_error_mm
        .with_untracked(|text| parse_number(text))
        .filter(|mm| *mm > 0.0 && *mm <= 500.0)
        .ok_or_else(|| t_string!(i18n, trilat_report.bad_tape_error).to_string())?
        / 1000.0;
    let blank = heights
        .iter()
        .filter(|h| h.with_untracked(|text| text.trim().is_empty()))
        .count();
    let one = one_height.with_untracked(|text| (!text.trim().is_empty()).then(|| parse_number(text)));
    if let (4, Some(one)) = (blank, one) {
        let h = one.ok_or_else(|| {
            t_string!(i18n, setup.not_a_number, field = t_string!(i18n, setup.one_height)).to_string()
        })?;
        return trilateration_report(&d, &[h; 4], tape_error_m)
            .map(|report| Solved::AtOneHeight(report, h))
            .map_err(|error| crate::said::geometry(i18n.get_locale(), &error));
    }
    if blank == 4 {
        let distances = TetraDistances {
            ab: d[0],
            ac: d[1],
            ad: d[2],
            bc: d[3],
            bd: d[4],
            cd: d[5],
        };
        let solution = trilaterate(&distances, &TrilaterationOptions::default())
            .map_err(|error| crate::said::geometry(i18n.get_locale(), &error))?;
        return Ok(Solved::DistancesOnly(solution, coplanarity(&d, tape_error_m).ok()));
    }
    let mut h = Vec::new();
    for (i, signal) in heights.iter().enumerate() {
        let name = format!("{} ({})", coil_name(i), t_string!(i18n, setup.height));
        h.push(
            signal
                .with_untracked(|text| parse_number(text))
                .ok_or_else(|| t_string!(i18n, setup.not_a_number, field = name).to_string())?,
        );
    }
    trilateration_report(&d, &h, tape_error_m)
        .map(Solved::WithHeights)
        .map_err(|error| crate::said::geometry(i18n.get_locale(), &error))
}

#[component]
fn SolvedView(solved: Solved) -> impl IntoView {
    let i18n = use_i18n();
    let assumed = match &solved {
        Solved::AtOneHeight(_, h) => Some(fixed3(*h)),
        _ => None,
    };
    let (solution, report, flat) = match solved {
        Solved::WithHeights(report) | Solved::AtOneHeight(report, _) => {
            (report.solution.clone(), Some(report.clone()), Some(report.coplanarity))
        }
        Solved::DistancesOnly(solution, flat) => (solution, None, flat),
    };
    let with_heights = report.is_some();
    view! {
        {assumed.map(|h| {
            let note = text_with(move || t_string!(i18n, setup.assumed_one_height, height = h.clone()).to_string());
            view! { <p class="assumed" id="tri-assumed">{note}</p> }
        })}
        <SolutionView solution />
        {report.map(|report| view! { <SensitivityView report /> })}
        {flat.map(|flat| view! { <CoplanarityView flat with_heights /> })}
        <p class="convention" id="tri-convention">
            <strong>{text(i18n, |l| td_string!(l, trilat_report.convention_title))}</strong>
            " "
            {text(i18n, |l| td_string!(l, trilat_report.convention))}
            {(!with_heights).then(|| view! { " " {text(i18n, |l| td_string!(l, trilat_report.convention_no_heights))} })}
        </p>
        {(!with_heights).then(|| view! { <p class="hint">{text(i18n, |l| td_string!(l, setup.heights_needed_to_save))}</p> })}
    }
}

#[component]
fn SolutionView(solution: Trilateration) -> impl IntoView {
    let i18n = use_i18n();
    let rms_mm = solution.rms_residual_m * 1000.0;
    view! {
        <table class="coordinate-table" id="tri-coils">
            <super::CoordinateHeader />
            <tbody>
                {solution
                    .coils
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        view! {
                            <tr>
                                <th scope="row">{coil_name(i).to_string()}</th>
                                <td>{fixed3(c.x)}</td>
                                <td>{fixed3(c.y)}</td>
                                <td>{fixed3(c.z)}</td>
                            </tr>
                        }
                    })
                    .collect_view()}
            </tbody>
        </table>
        <p class="residuals" id="tri-residuals" class:warn={rms_mm > RMS_WARNING_MM}>
            {text(i18n, |l| td_string!(l, setup.residuals))}
            " "
            {solution
                .residuals
                .iter()
                .map(|r| format!("{} {} mm", r.pair, fixed(r.residual_m * 1000.0, 1)))
                .collect::<Vec<_>>()
                .join(" · ")}
            " — rms "
            {millimetres(rms_mm)}
        </p>
    }
}

/// How far a tape error moves each coil: one sentence per coil, and the whole table on demand.
#[component]
fn SensitivityView(report: TrilaterationReport) -> impl IntoView {
    let i18n = use_i18n();
    let error_mm = fixed(report.tape_error_m * 1000.0, 1)
        .trim_end_matches(".0")
        .to_string();
    let sentences = report
        .sensitivity
        .iter()
        .map(|s| {
            let coil = s.coil.to_string();
            let (pair, moved, all) = (
                s.worst_pair.clone(),
                fixed(s.worst_displacement_m * 1000.0, 1),
                fixed(s.all_distances_bound_m * 1000.0, 1),
            );
            let (error, name) = (error_mm.clone(), coil.clone());
            let sentence = text_with(move || match &pair {
                Some(pair) => t_string!(
                    i18n,
                    trilat_report.sensitivity,
                    error = error.clone(),
                    pair = pair.clone(),
                    coil = name.clone(),
                    moved = moved.clone(),
                    all = all.clone()
                )
                .to_string(),
                None => t_string!(i18n, trilat_report.frame_coil, coil = name.clone()).to_string(),
            });
            view! { <li data-coil=coil>{sentence}</li> }
        })
        .collect_view();
    let rows = report
        .sensitivity
        .iter()
        .map(|s| {
            view! {
                <tr>
                    <th scope="row">{s.coil.to_string()}</th>
                    {s.per_distance_m.iter().map(|m| view! { <td>{fixed(m * 1000.0, 1)}</td> }).collect_view()}
                </tr>
            }
        })
        .collect_view();
    view! {
        <h3 class="sub">{text(i18n, |l| td_string!(l, trilat_report.sensitivity_title))}</h3>
        <ul class="sensitivity" id="tri-sensitivity">{sentences}</ul>
        <details class="sensitivity-table">
            <summary>
                {
                    let error = error_mm.clone();
                    text_with(move || t_string!(i18n, trilat_report.per_distance, error = error.clone()).to_string())
                }
            </summary>
            <table>
                <thead>
                    <tr>
                        <th scope="col">{text(i18n, |l| td_string!(l, status.coil))}</th>
                        {PAIRS.map(|p| view! { <th scope="col">{p}</th> })}
                    </tr>
                </thead>
                <tbody>{rows}</tbody>
            </table>
        </details>
    }
}

/// Whether the six distances alone could tell the coils' heights apart.
#[component]
fn CoplanarityView(flat: Coplanarity, with_heights: bool) -> impl IntoView {
    let i18n = use_i18n();
    let coils = flat.coils.clone();
    let volume = fixed(flat.relative_volume, 3);
    let noise = fixed(flat.noise_relative_volume, 3);
    let case = (flat.distances_cannot_tell_heights, with_heights);
    let sentence = text_with(move || {
        let (coils, volume, noise) = (coils.clone(), volume.clone(), noise.clone());
        match case {
            (true, true) => t_string!(
                i18n,
                trilat_report.coplanar_measured,
                coils = coils,
                volume = volume,
                noise = noise
            )
            .to_string(),
            (true, false) => t_string!(
                i18n,
                trilat_report.coplanar_warning,
                coils = coils,
                volume = volume,
                noise = noise
            )
            .to_string(),
            (false, _) => t_string!(
                i18n,
                trilat_report.not_coplanar,
                coils = coils,
                volume = volume,
                noise = noise
            )
            .to_string(),
        }
    });
    let warn = flat.distances_cannot_tell_heights && !with_heights;
    view! {
        <p class="coplanarity" id="tri-coplanarity" class:warn=warn class:flat=flat.distances_cannot_tell_heights>
            {sentence}
        </p>
    }
}
