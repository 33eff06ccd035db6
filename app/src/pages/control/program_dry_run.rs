//! The dry run: what the program in the editor would do against a list of timed inputs ("button red at 3 s"),
//! computed in the page with the robot's own planner for the moves' durations — nothing is sent to the robot.

use super::chronogram::{Chronogram, Rows};
use crate::components::move_curves::dry_run::{DryRunCurves, DryRunCurvesInput};
use crate::format::fixed;
use crate::i18n::*;
use crate::live::use_live;
use crate::program_said::{diagnostic, lang};
use crate::text::text;
use crate::wire::ProgramInstant;
use cablebot_shared::motion_curves::{DryRunTarget, PlannedDryRun};
use cablebot_shared::reactive::{
    compile, dry_run_with, parse_timed_signals, Builtin, DryRunError, DryRunOptions, Motion, MoveOutcome, PlannedMove,
    Signal as ProgramSignal,
};
use cablebot_shared::Vec3;
use leptos::prelude::*;

/// What the dry run shows: the moves, or why there is nothing to show.
#[derive(Debug, Clone, PartialEq)]
enum Outcome {
    Moves {
        moves: Vec<PlannedMove>,
        ended: bool,
        seconds: f64,
        /// Why the program stopped, in the page's language (a division by zero, …).
        error: Option<String>,
        /// The chronogram's rows and instants, as the robot's run shows them.
        rows: Rows,
        trace: Vec<ProgramInstant>,
    },
    Problem(String),
}

#[component]
pub fn DryRun(source: RwSignal<String>) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let inputs = RwSignal::new(String::new());
    let outcome = RwSignal::new(None::<Outcome>);
    // The cables' lengths over the dry run's timeline (components/move_curves/dry_run.rs).
    let curves = RwSignal::new(None::<DryRunCurvesInput>);
    // A path drawn for another text would mislead: an edit takes it off the picture.
    Effect::new(move |_| {
        source.track();
        live.dry_run_path.set(Vec::new());
    });
    let problem = move |words: String| {
        live.dry_run_path.set(Vec::new());
        curves.set(None);
        outcome.set(Some(Outcome::Problem(words)));
    };
    let run = move |_| {
        let locale = i18n.get_locale();
        let program = match compile(&source.get_untracked()) {
            Ok(program) => program,
            Err(diagnostics) => {
                let first = diagnostics.iter().find(|d| d.is_error()).or(diagnostics.first());
                if let Some(d) = first {
                    problem(diagnostic(locale, d));
                }
                return;
            }
        };
        let timed = match parse_timed_signals(&inputs.get_untracked()) {
            Ok(timed) => timed,
            Err(d) => return problem(diagnostic(locale, &d)),
        };
        let (Some(design), Some(at)) = (live.design(), live.position()) else {
            return problem(t_string!(i18n, program.dry_run_no_position).to_string());
        };
        let limits = live.robot.with_untracked(|info| info.motion);
        let positions = live.positions.get_untracked();
        // Each move a line from where the platform is when it starts (after a brake, where the brake left it),
        // timed by the planner the robot uses (cablebot_shared::motion_curves::PlannedDryRun).
        let resolve = |motion: &Motion, at: &Vec3| match motion {
            Motion::MoveTo { target: [x, y, z] } => DryRunTarget::Line(Vec3::new(*x, *y, *z)),
            Motion::MoveBy { delta: [x, y, z] } => DryRunTarget::Line(at + Vec3::new(*x, *y, *z)),
            Motion::Go { name } => {
                DryRunTarget::Line(positions.iter().find(|p| &p.name == name).map_or(*at, |p| p.point()))
            }
            Motion::Coil { turns, .. } => DryRunTarget::Other {
                seconds: turns.abs() * 2.0,
            },
        };
        let mut host = PlannedDryRun::new(&design, limits, at, resolve);
        let options = DryRunOptions {
            tick_s: 0.02,
            horizon_s: 120.0,
        };
        let mut rows = Rows {
            signals: [Builtin::Arrived, Builtin::Bump, Builtin::Tilt, Builtin::Shake]
                .into_iter()
                .map(ProgramSignal::Builtin)
                .collect(),
            variables: program.variables().to_vec(),
        };
        rows.signals
            .extend(program.buttons().iter().cloned().map(ProgramSignal::Button));
        rows.signals
            .extend(program.emitted().iter().cloned().map(ProgramSignal::Emitted));
        match dry_run_with(&program, &timed, &options, &mut host) {
            Ok(run) => {
                live.dry_run_path.set(host.path());
                let lines = host.lines().to_vec();
                let seconds = run.instants.len() as f64 * options.tick_s;
                let trace = run
                    .instants
                    .iter()
                    .map(|i| ProgramInstant {
                        instant: i.instant,
                        present: i.present.clone(),
                        active: i.active.clone(),
                        values: i.values.clone(),
                        variables: i.variables.clone(),
                    })
                    .collect();
                outcome.set(Some(Outcome::Moves {
                    seconds,
                    moves: run.moves.clone(),
                    ended: run.ended,
                    error: run.error.as_ref().map(|e| crate::program_said::runtime(locale, e)),
                    rows,
                    trace,
                }));
                curves.set(Some(DryRunCurvesInput { run, lines, seconds }));
            }
            Err(DryRunError::InputTime { index, at_s }) => problem(
                t_string!(
                    i18n,
                    program.dry_run_input_late,
                    number = (index + 1).to_string(),
                    at = fixed(at_s, 1),
                    horizon = fixed(options.horizon_s, 0)
                )
                .to_string(),
            ),
            // The page's own tick and horizon are valid: this cannot come from what a person typed.
            Err(error) => problem(error.to_string()),
        }
    };
    let shown = move || {
        outcome.get().map(|outcome| match outcome {
            Outcome::Problem(words) => view! { <p class="error">{words}</p> }.into_any(),
            Outcome::Moves {
                moves,
                ended,
                seconds,
                error,
                rows: chronogram_rows,
                trace,
            } => {
                let instants = trace.len() as u64;
                let language = lang(i18n.get_locale());
                let rows = moves
                    .into_iter()
                    .map(|m| {
                        let end = m.end_s.map(|t| format!("{t:.1}")).unwrap_or_else(|| "…".into());
                        let how = match m.outcome {
                            MoveOutcome::Arrived => t_string!(i18n, program.dry_run_arrived),
                            MoveOutcome::Braked => t_string!(i18n, program.dry_run_braked),
                            MoveOutcome::Unfinished => t_string!(i18n, program.dry_run_unfinished),
                        };
                        view! {
                            <li data-outcome=format!("{:?}", m.outcome).to_lowercase()>
                                {format!("{:.1}–{end} s · ", m.start_s)}
                                {t!(i18n, program.dry_run_line, line = m.span.start.line.to_string())}
                                {format!(" · {} · ", motion_words(&m.motion, language))}
                                {how}
                            </li>
                        }
                    })
                    .collect_view();
                let total = format!("{seconds:.1}");
                view! {
                    <ol class="dry-run-moves" id="program-dry-run-moves">{rows}</ol>
                    <p class="hint">{text(i18n, |l| td_string!(l, program.dry_run_on_picture))}</p>
                    {error.map(|words| view! { <p class="error" id="program-dry-run-error">{words}</p> })}
                    <Chronogram
                        rows=Signal::stored(chronogram_rows)
                        trace=Signal::stored(trace)
                        first=Signal::stored(0)
                        window=Signal::stored(instants)
                        id="program-dry-run-chronogram"
                    />
                    <p class="hint" id="program-dry-run-end">
                        {if ended {
                            t_string!(i18n, program.dry_run_ended, seconds = total).to_string()
                        } else {
                            t_string!(i18n, program.dry_run_horizon, seconds = total).to_string()
                        }}
                    </p>
                }
                .into_any()
            }
        })
    };
    view! {
        <h3 class="sub">{text(i18n, |l| td_string!(l, program.dry_run))}</h3>
        <label for="program-dry-run-inputs">{text(i18n, |l| td_string!(l, program.dry_run_inputs))}</label>
        <textarea
            id="program-dry-run-inputs"
            class="program-source short"
            rows="3"
            spellcheck="false"
            placeholder=move || t_string!(i18n, program.dry_run_placeholder)
            prop:value=move || inputs.get()
            on:input=move |event| inputs.set(event_target_value(&event))
        ></textarea>
        <button type="button" id="program-dry-run" on:click=run>
            {text(i18n, |l| td_string!(l, program.dry_run_button))}
        </button>
        <div aria-live="polite">{shown}</div>
        <DryRunCurves input=curves.into() />
    }
}

/// `move to (1.2, 1.2, 1.0)` as the program's language writes it.
fn motion_words(motion: &Motion, language: cablebot_shared::reactive::Lang) -> String {
    use cablebot_shared::reactive::Keyword;
    match motion {
        Motion::MoveTo { target: [x, y, z] } => format!("{} ({x}, {y}, {z})", Keyword::MoveTo.word(language)),
        Motion::MoveBy { delta: [x, y, z] } => format!("{} ({x}, {y}, {z})", Keyword::MoveBy.word(language)),
        Motion::Go { name } => format!("{} \u{201c}{name}\u{201d}", Keyword::Go.word(language)),
        Motion::Coil { coil, turns } => format!(
            "{} {} {turns}",
            Keyword::Coil.word(language),
            cablebot_shared::coil_name(*coil)
        ),
    }
}
