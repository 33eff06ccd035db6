//! Trilateration: measure the six distances between the coils with a tape (and, better, their heights above
//! the floor), and get their coordinates, with how well the measurements agree.

use crate::components::block::Block;
use crate::format::{fixed3, millimetres, parse_number};
use crate::i18n::*;
use crate::live::use_live;
use cablebot_shared::{
    coil_name, trilaterate, trilaterate_with_heights, TetraDistances, Trilateration, TrilaterationOptions,
};
use leptos::either::Either;
use leptos::prelude::*;

const PAIRS: [&str; 6] = ["AB", "AC", "AD", "BC", "BD", "CD"];

/// Above this rms residual the tape measurements do not describe one rigid set of coils.
const RMS_WARNING_MM: f64 = 10.0;

#[component]
pub fn TrilaterationBlock() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let distances = PAIRS.map(|_| RwSignal::new(String::new()));
    let heights = [0; 4].map(|_| RwSignal::new(String::new()));
    let result = RwSignal::new(None::<Result<(Trilateration, bool), String>>);

    let solve = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        result.set(Some(solve_typed(i18n, &distances, &heights)));
    };
    let save = move |_| {
        if let Some(Ok((solution, true))) = result.get_untracked() {
            let coils = solution.coils.iter().map(|c| [c.x, c.y, c.z]).collect();
            super::save_coils(live, coils, t_string!(i18n, setup.coils_saved).to_string());
        }
    };

    let input = move |id: String, label: String, signal: RwSignal<String>| {
        view! {
            <label for=id.clone()>{label}</label>
            <input
                id=id
                type="text"
                inputmode="decimal"
                autocomplete="off"
                prop:value=move || signal.get()
                on:input=move |event| signal.set(event_target_value(&event))
            />
        }
    };

    view! {
        <Block id="trilateration" title=move || t!(i18n, setup.trilateration_title)>
            <p class="help">{t!(i18n, setup.trilateration_help)}</p>
            <form class="trilateration" on:submit=solve novalidate>
                <fieldset>
                    <legend>{t!(i18n, setup.distances)}</legend>
                    <div class="pairs">
                        {PAIRS
                            .into_iter()
                            .zip(distances)
                            .map(|(pair, signal)| input(format!("tri-{}", pair.to_lowercase()), format!("{pair} (m)"), signal))
                            .collect_view()}
                    </div>
                </fieldset>
                <fieldset>
                    <legend>{t!(i18n, setup.heights)}</legend>
                    <p class="help">{t!(i18n, setup.heights_why)}</p>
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
                <button type="submit" class="primary wide" id="tri-solve">
                    {t!(i18n, setup.solve)}
                </button>
            </form>
            <div class="tri-result" id="tri-result" aria-live="polite">
                {move || {
                    result
                        .get()
                        .map(|outcome| match outcome {
                            Err(reason) => Either::Left(view! { <p class="refused" id="tri-error">{reason}</p> }),
                            Ok((solution, with_heights)) => Either::Right(view! { <SolutionView solution with_heights /> }),
                        })
                }}
            </div>
            <Show when=move || matches!(result.get(), Some(Ok((_, true))))>
                <button type="button" class="primary wide" id="tri-save" on:click=save>
                    {t!(i18n, setup.use_coordinates)}
                </button>
            </Show>
        </Block>
    }
}

/// Solves what was typed: heights all given → the robust solution; none → the plain one; some → an error.
fn solve_typed(
    i18n: leptos_i18n::I18nContext<Locale>,
    distances: &[RwSignal<String>; 6],
    heights: &[RwSignal<String>; 4],
) -> Result<(Trilateration, bool), String> {
    let mut d = [0.0; 6];
    for (i, signal) in distances.iter().enumerate() {
        d[i] = signal
            .with_untracked(|text| parse_number(text))
            .ok_or_else(|| t_string!(i18n, setup.not_a_number, field = PAIRS[i]).to_string())?;
    }
    let typed: Vec<Option<f64>> = heights
        .iter()
        .map(|h| h.with_untracked(|text| parse_number(text)))
        .collect();
    let blank = heights
        .iter()
        .filter(|h| h.with_untracked(|text| text.trim().is_empty()))
        .count();
    if blank == 4 {
        let distances = TetraDistances {
            ab: d[0],
            ac: d[1],
            ad: d[2],
            bc: d[3],
            bd: d[4],
            cd: d[5],
        };
        return trilaterate(&distances, &TrilaterationOptions::default())
            .map(|s| (s, false))
            .map_err(|error| error.to_string());
    }
    let mut h = Vec::new();
    for (i, value) in typed.into_iter().enumerate() {
        let name = format!("{} ({})", coil_name(i), t_string!(i18n, setup.height));
        h.push(value.ok_or_else(|| t_string!(i18n, setup.not_a_number, field = name).to_string())?);
    }
    trilaterate_with_heights(&d, &h)
        .map(|s| (s, true))
        .map_err(|error| error.to_string())
}

#[component]
fn SolutionView(solution: Trilateration, with_heights: bool) -> impl IntoView {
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
        <p class="residuals" class:warn={rms_mm > RMS_WARNING_MM}>
            {t!(i18n, setup.residuals)}
            " "
            {solution
                .residuals
                .iter()
                .map(|r| format!("{} {:+.1} mm", r.pair, r.residual_m * 1000.0))
                .collect::<Vec<_>>()
                .join(" · ")}
            " — rms "
            {millimetres(rms_mm)}
        </p>
        {(!with_heights).then(|| view! { <p class="hint">{t!(i18n, setup.heights_needed_to_save)}</p> })}
    }
}
