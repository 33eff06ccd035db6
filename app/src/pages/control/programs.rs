//! Programs — the one way to script the robot (docs/REACTIVE.md): the saved ones in one list (Run, Edit,
//! Delete), the running one with Pause / Resume and Abort and why it ended, and the editor, which shows a
//! program in one of two views of its one text. A program made only of steps (go to a saved or an absolute
//! point, a shift, a wait, a repeat) shows as steps, which a student on a phone picks without typing
//! (`step_editor`); any other shows as text, checked as the student types by the same compiler the server runs
//! (in WASM). "Edit as text" and "Edit as steps" switch. Below: the buttons the running program awaits, the
//! listing with the lines it waits in highlighted, the live chronogram and the dry run.

use super::chronogram::{Chronogram, Rows};
use super::program_library::ProgramLibrary;
use super::step_editor::{refusal_at_step, step_on_line, Editor, StepEditor};
use crate::client::{self, Failure};
use crate::components::session::LockNote;
use crate::i18n::*;
use crate::live::{use_live, ControlKind, Notice};
use crate::program_said::{diagnostic, lang};
use crate::text::text;
use crate::wire::{
    ListedProgram, ProgramButton, ProgramCause, ProgramRun, ProgramRunRequest, Role, SavedProgram, Step, StepProgram,
};
use cablebot_shared::program_steps::{has_inner_comments, read, read_loose, step_at_line};
use cablebot_shared::reactive::{compile, examples::EXAMPLES, Builtin, Diagnostic, Lang, Signal};
use leptos::prelude::*;
use leptos::task::spawn_local;

/// The chronogram's width in instants (5 s at 20 ms).
const WINDOW: u64 = 250;

/// Which view of the program's text the editor shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum View {
    Steps,
    Text,
}

/// Brings the editor into view (after a saved program was put into it).
fn show_editor() {
    #[cfg(feature = "hydrate")]
    if let Some(editor) = document().get_element_by_id("program-editor") {
        editor.scroll_into_view();
    }
}

/// The language a program that is not exactly steps is written in, for "edit as steps": French if it has a
/// French motion or wait keyword, English otherwise.
fn written_in(source: &str) -> Lang {
    let lower = source.to_lowercase();
    let french = ["aller", "attendre", "répéter", "repeter", "déplacer", "deplacer"];
    if lower
        .split(|c: char| !c.is_alphanumeric())
        .any(|word| french.contains(&word))
    {
        Lang::Fr
    } else {
        Lang::En
    }
}

#[component]
pub fn Programs(
    /// The program's text, which both views edit.
    source: RwSignal<String>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let page_lang = move || lang(i18n.get_locale_untracked());
    let programs = RwSignal::new(Vec::<ListedProgram>::new());
    let refresh = move || {
        spawn_local(async move {
            if let Ok(list) = client::get::<Vec<ListedProgram>>("/api/programs").await {
                programs.set(list);
            }
        })
    };
    // Only the browser asks: the server's page is rendered before any list is needed.
    Effect::new(move |_| refresh());
    let name = RwSignal::new(String::new());
    let editor = Editor::new(page_lang());
    let view_as = RwSignal::new(View::Text);
    // The steps view writes the text: at every change of a step, once its fields read as numbers.
    Effect::new(move |_| {
        editor.track();
        if view_as.get() != View::Steps {
            return;
        }
        if let Some(text) = editor.text() {
            if source.with_untracked(|s| *s != text) {
                source.set(text);
            }
        }
    });
    // A program into the editor: as steps if it is exactly steps, as text otherwise.
    let open_program = move |text: String, saved_as: Option<String>| {
        editor.error.set(None);
        match read(&text) {
            Some((steps, lang)) => {
                editor.load(&steps, lang);
                view_as.set(View::Steps);
            }
            None => view_as.set(View::Text),
        }
        source.set(text);
        if let Some(saved_as) = saved_as {
            name.set(saved_as);
            // After the frame that shows it: a hidden editor cannot be scrolled to.
            request_animation_frame(show_editor);
        }
    };
    let new_program = move |_| {
        name.set(String::new());
        editor.clear(lang(i18n.get_locale()));
        view_as.set(View::Steps);
        source.set(String::new());
    };
    let as_text = move |_| match editor.text() {
        Some(text) => {
            source.set(text);
            view_as.set(View::Text);
        }
        None => {
            if let Err(error) = editor.checked_text() {
                editor.error.set(Some(error));
            }
        }
    };
    let steps_possible = move || source.with(|text| !has_inner_comments(text) && read_loose(text).is_some());
    let as_steps = move |_| {
        let text = source.get_untracked();
        let (steps, lang) = match read(&text) {
            Some(exact) => exact,
            None => match read_loose(&text) {
                Some(steps) => (steps, written_in(&text)),
                None => return,
            },
        };
        editor.load(&steps, lang);
        view_as.set(View::Steps);
    };

    let diagnostics = Memo::new(move |_| {
        source.with(|text| match compile(text) {
            Ok(program) => program.warnings().to_vec(),
            Err(list) => list,
        })
    });
    let has_errors = move || diagnostics.with(|list| list.iter().any(Diagnostic::is_error));
    let running = move || live.state.with(|s| s.program.as_ref().is_some_and(|p| p.running));
    let locked = move || live.lock(ControlKind::Other).is_some();
    let load_example = move |id: &'static str| {
        if let Some(example) = EXAMPLES.iter().find(|e| e.id == id) {
            open_program(example.source(lang(i18n.get_locale())).to_string(), None);
        }
    };
    let example_buttons = EXAMPLES
        .iter()
        .map(|example| {
            let id = example.id;
            view! {
                <button type="button" class="example" data-example=id on:click=move |_| load_example(id)>
                    {move || example_title(i18n, id)}
                </button>
            }
        })
        .collect_view();
    let messages = move || {
        diagnostics.with(|list| {
            list.iter()
                .map(|d| {
                    let class = if d.is_error() { "error" } else { "warning" };
                    let words = diagnostic(i18n.get_locale(), d);
                    view! { <li class=class>{words}</li> }
                })
                .collect_view()
        })
    };
    let gutter = NodeRef::<leptos::html::Pre>::new();
    let line_numbers = move || {
        let lines = source.with(|text| text.split('\n').count());
        (1..=lines).map(|n| n.to_string()).collect::<Vec<_>>().join("\n")
    };
    let save = move |event: leptos::ev::SubmitEvent| {
        event.prevent_default();
        let steps_view = view_as.get_untracked() == View::Steps;
        if steps_view {
            match editor.checked_text() {
                Ok(text) => source.set(text),
                Err(error) => return editor.error.set(Some(error)),
            }
        }
        editor.error.set(None);
        let program = SavedProgram {
            name: name.get_untracked().trim().to_string(),
            source: source.get_untracked(),
        };
        live.notice.set(None);
        spawn_local(async move {
            match client::post::<_, SavedProgram>("/api/programs/save", &program).await {
                Ok(saved) => {
                    let what = t_string!(i18n, program.saved, name = saved.name.clone()).to_string();
                    live.notice.set(Some(Notice::Done { what }));
                    refresh();
                }
                Err(Failure::Refused(body)) if steps_view && body.field.as_deref() == Some("source") => {
                    let at_step = read(&program.source).and_then(|(steps, _)| refusal_at_step(&steps, &body.said));
                    match at_step {
                        Some(error) => editor.error.set(Some(error)),
                        None => live.notice.set(Some(Notice::from(Failure::Refused(body)))),
                    }
                }
                Err(failure) => live.notice.set(Some(Notice::from(failure))),
            }
        });
    };
    let run_text = move |_| {
        if view_as.get_untracked() == View::Steps && editor.text().is_none() {
            if let Err(error) = editor.checked_text() {
                editor.error.set(Some(error));
            }
            return;
        }
        live.send(
            "/api/programs/run",
            ProgramRunRequest {
                source: Some(source.get_untracked()),
                name: None,
            },
        )
    };
    let run_saved = Callback::new(move |name: String| {
        live.send(
            "/api/programs/run",
            ProgramRunRequest {
                source: None,
                name: Some(name),
            },
        )
    });
    let edit_saved = Callback::new(move |program: ListedProgram| open_program(program.source, Some(program.name)));
    view! {
        <>
            <p class="help">{text(i18n, |l| td_string!(l, program.help))}</p>
            <super::program_help::ProgramHelp />
            <LockNote kind=ControlKind::Other />
            <ProgramLibrary programs refresh=Callback::new(move |()| refresh()) run=run_saved edit=edit_saved />
            <RunPanel programs source />
            <form class="program-editor-form" id="program-editor" on:submit=save novalidate>
                <h3>{text(i18n, |l| td_string!(l, program.editor))}</h3>
                <div class="program-name-row">
                    <label for="program-name">{text(i18n, |l| td_string!(l, program.name))}</label>
                    <input
                        id="program-name"
                        type="text"
                        maxlength="60"
                        autocomplete="off"
                        prop:value=move || name.get()
                        on:input=move |event| name.set(event_target_value(&event))
                    />
                </div>
                <div class="program-views" role="group" aria-label=move || t_string!(i18n, program.views)>
                    <span class="program-view-name" id="program-view" data-view=move || match view_as.get() {
                        View::Steps => "steps",
                        View::Text => "text",
                    }>
                        {move || match view_as.get() {
                            View::Steps => t_string!(i18n, program.view_steps),
                            View::Text => t_string!(i18n, program.view_text),
                        }}
                    </span>
                    <Show
                        when=move || view_as.get() == View::Steps
                        fallback=move || {
                            view! {
                                <button
                                    type="button"
                                    id="program-as-steps"
                                    disabled=move || !steps_possible()
                                    title=move || {
                                        if steps_possible() { String::new() } else { t_string!(i18n, program.not_steps).to_string() }
                                    }
                                    on:click=as_steps
                                >
                                    {text(i18n, |l| td_string!(l, program.as_steps))}
                                </button>
                            }
                        }
                    >
                        <button type="button" id="program-as-text" on:click=as_text>
                            {text(i18n, |l| td_string!(l, program.as_text))}
                        </button>
                    </Show>
                    <button type="button" id="program-new" on:click=new_program>
                        {text(i18n, |l| td_string!(l, program.new_program))}
                    </button>
                </div>
                <Show when=move || view_as.get() == View::Steps>
                    <StepEditor editor />
                </Show>
                <div class="program-text-view" id="program-text-view" hidden=move || view_as.get() == View::Steps>
                    <div class="program-examples" role="group" aria-label=move || t_string!(i18n, program.examples)>
                        {example_buttons}
                    </div>
                    <label for="program-source">{text(i18n, |l| td_string!(l, program.source))}</label>
                    // Line numbers beside the text, for the line:column of every message; the lines do not
                    // wrap, so each number stays level with its line, and the numbers scroll with the text.
                    <div class="program-editor">
                        <pre class="program-gutter" id="program-gutter" aria-hidden="true" node_ref=gutter>
                            {line_numbers}
                        </pre>
                        <textarea
                            id="program-source"
                            class="program-source"
                            rows="12"
                            wrap="off"
                            spellcheck="false"
                            autocomplete="off"
                            autocapitalize="off"
                            prop:value=move || source.get()
                            on:input=move |event| source.set(event_target_value(&event))
                            on:scroll=move |event| follow_scroll(&event, gutter)
                            aria-describedby="program-diagnostics"
                        ></textarea>
                    </div>
                </div>
                <ul class="program-diagnostics" id="program-diagnostics" aria-live="polite">
                    <Show when=move || diagnostics.with(Vec::is_empty)>
                        <li class="ok">{text(i18n, |l| td_string!(l, program.no_errors))}</li>
                    </Show>
                    {messages}
                </ul>
                <div class="program-actions">
                    <button
                        type="button"
                        class="primary"
                        id="program-run"
                        disabled=move || has_errors() || running() || locked()
                        on:click=run_text
                    >
                        {text(i18n, |l| td_string!(l, program.run))}
                    </button>
                    <button
                        type="submit"
                        id="program-save"
                        disabled=move || !live.may_set_up() || name.with(|n| n.trim().is_empty())
                    >
                        {text(i18n, |l| td_string!(l, program.save))}
                    </button>
                </div>
            </form>
            <Listing source />
            <LiveChronogram />
            <super::program_dry_run::DryRun source />
        </>
    }
}

/// The running program — its name, where it is (as a step, for a program of steps), Pause / Resume, Abort and
/// the buttons it awaits — or how the last one ended and why.
#[component]
fn RunPanel(programs: RwSignal<Vec<ListedProgram>>, source: RwSignal<String>) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    // A memo without the instant, which changes every 20 ms: the panel changes when a statement does.
    let run = Memo::new(move |_| {
        live.state.with(|state| {
            state.program.as_ref().map(|p| ProgramRun {
                instant: 0,
                ..p.clone()
            })
        })
    });
    // The running program's steps: the saved one it was run by, or the editor's (a text run as it is).
    let steps = Memo::new(move |_| {
        let text = match run.with(|r| r.as_ref().and_then(|r| r.name.clone())) {
            Some(name) => programs.with(|list| list.iter().find(|p| p.name == name).map(|p| p.source.clone())),
            None => Some(source.get()),
        };
        text.and_then(|text| read(&text)).map(|(steps, _)| steps)
    });
    let viewer = move || live.role() == Some(Role::Viewer);
    let locked = move || live.lock(ControlKind::Other).is_some() || viewer();
    move || {
        run.get().map(|run| {
            let state = match (run.running, run.paused) {
                (true, true) => "paused",
                (true, false) => "running",
                (false, _) => "ended",
            };
            let cause = run.ended.as_ref().map(|end| end.cause.as_str()).unwrap_or_default();
            let doing = progress_text(i18n, &run, steps.get().as_ref());
            let paused = run.paused;
            let controls = run.running.then(|| {
                let pause_or_resume = move |_| {
                    let path = if paused {
                        "/api/programs/resume"
                    } else {
                        "/api/programs/pause"
                    };
                    live.send(path, serde_json::json!({}))
                };
                view! {
                    <div class="run-actions program-run-actions">
                        <button
                            type="button"
                            id="program-pause"
                            aria-pressed=paused.to_string()
                            disabled=locked
                            on:click=pause_or_resume
                        >
                            {move || {
                                if paused {
                                    text(i18n, |l| td_string!(l, program.resume))
                                } else {
                                    text(i18n, |l| td_string!(l, program.pause))
                                }
                            }}
                        </button>
                        <button
                            type="button"
                            class="danger"
                            id="program-abort"
                            disabled=locked
                            on:click=move |_| live.send("/api/programs/abort", serde_json::json!({}))
                        >
                            {text(i18n, |l| td_string!(l, program.abort))}
                        </button>
                    </div>
                    <ProgramButtons />
                }
            });
            let ended = run.ended.clone().map(|end| {
                // The emergency stop's and an abort's reason only repeat their name; the others say where and why.
                let detailed = !matches!(
                    end.cause,
                    ProgramCause::Finished | ProgramCause::EmergencyStop | ProgramCause::Aborted
                );
                let detail = detailed.then(|| format!(" — {}", ended_said(i18n, &end.said, steps.get().as_ref())));
                let finished = end.cause == ProgramCause::Finished;
                view! {
                    <p class="program-ended" class:preempted=!finished id="program-ended">
                        <strong>{cause_text(i18n, end.cause)}</strong>
                        {detail}
                    </p>
                }
            });
            view! {
                <div class="program-run" id="program-run-state" data-state=state data-cause=cause aria-live="polite">
                    {doing.map(|doing| view! { <p class="program-doing">{doing}</p> })}
                    {controls}
                    {ended}
                </div>
            }
        })
    }
}

/// "“square”: step 2 of 3 · in the repeat, step 1 of 2 · move by (…) · paused", as far as it is known: the
/// name if the program was run by it, the step for a program of steps.
fn progress_text(
    i18n: leptos_i18n::I18nContext<Locale>,
    run: &ProgramRun,
    steps: Option<&StepProgram>,
) -> Option<String> {
    if !run.running {
        return None;
    }
    let mut parts = Vec::new();
    if let Some(name) = &run.name {
        parts.push(t_string!(i18n, program.running_named, name = name.clone()).to_string());
    }
    let place = steps.and_then(|steps| {
        run.active
            .iter()
            .find_map(|span| step_at_line(steps, span.start.line))
            .map(|place| (steps, place))
    });
    if let Some((steps, place)) = place {
        parts.push(t_string!(i18n, program.step_of, step = place.top + 1, steps = steps.steps.len()).to_string());
        let top = &steps.steps[place.top];
        let doing = match (place.inner, top) {
            (Some(inner), Step::Repeat { steps: block, .. }) => {
                parts.push(t_string!(i18n, program.in_repeat, step = inner + 1, steps = block.len()).to_string());
                block.get(inner)
            }
            _ => Some(top),
        };
        if let Some(doing) = doing {
            parts.push(crate::said::step(i18n.get_locale(), doing));
        }
    }
    if run.paused {
        parts.push(t_string!(i18n, sequence.paused).to_string());
    }
    (!parts.is_empty()).then(|| parts.join(" · "))
}

/// What ended a run, in the page's language; a line of a program of steps is said as its step.
fn ended_said(i18n: leptos_i18n::I18nContext<Locale>, said: &crate::wire::Said, steps: Option<&StepProgram>) -> String {
    let locale = i18n.get_locale();
    use crate::wire::Said::{AtColumn, InLine};
    // A step is a whole line: its column says nothing more.
    if let (InLine { line, said: inner } | AtColumn { line, said: inner, .. }, Some(steps)) = (said, steps) {
        if let Some(step) = step_on_line(locale, steps, *line) {
            let inner = crate::said::said(locale, inner);
            return t_string!(i18n, program.at_step, step = step, said = inner).to_string();
        }
    }
    crate::said::said(locale, said)
}

fn cause_text(i18n: leptos_i18n::I18nContext<Locale>, cause: ProgramCause) -> String {
    match cause {
        ProgramCause::Finished => t_string!(i18n, sequence.cause_finished),
        ProgramCause::Aborted => t_string!(i18n, sequence.cause_aborted),
        ProgramCause::EmergencyStop => t_string!(i18n, sequence.cause_emergency_stop),
        ProgramCause::Workspace => t_string!(i18n, sequence.cause_workspace),
        ProgramCause::TensionLimit => t_string!(i18n, sequence.cause_tension_limit),
        ProgramCause::CoilFault => t_string!(i18n, sequence.cause_coil_fault),
        ProgramCause::Invalid => t_string!(i18n, sequence.cause_invalid),
        ProgramCause::Refused => t_string!(i18n, program.cause_refused),
    }
    .to_string()
}

/// Keeps the line numbers level with the text as it scrolls.
fn follow_scroll(event: &leptos::ev::Event, gutter: NodeRef<leptos::html::Pre>) {
    #[cfg(feature = "hydrate")]
    if let Some(gutter) = gutter.get_untracked() {
        gutter.set_scroll_top(event_target::<web_sys::Element>(event).scroll_top());
    }
    #[cfg(not(feature = "hydrate"))]
    let _ = (event, gutter);
}

fn example_title(i18n: leptos_i18n::I18nContext<Locale>, id: &str) -> String {
    match id {
        "square_tour" => t_string!(i18n, program.example_square_tour),
        "bump_and_go_on" => t_string!(i18n, program.example_bump_and_go_on),
        "abro" => t_string!(i18n, program.example_abro),
        "seat_belt" => t_string!(i18n, program.example_seat_belt),
        "runner" => t_string!(i18n, program.example_runner),
        "stopwatch" => t_string!(i18n, program.example_stopwatch),
        "three_bumps" => t_string!(i18n, program.example_three_bumps),
        _ => t_string!(i18n, program.example_countdown),
    }
    .to_string()
}

/// The buttons the running program awaits, big enough for a thumb, for every phone that may drive.
#[component]
fn ProgramButtons() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let buttons = move || {
        live.state
            .with(|s| s.program.as_ref().map(|p| p.buttons.clone()).unwrap_or_default())
    };
    view! {
        <div class="program-buttons" role="group" aria-label=move || t_string!(i18n, program.buttons)>
            <For each=buttons key=|name| name.clone() let:name>
                {
                    let (pressed, label) = (name.clone(), name.clone());
                    view! {
                        <button
                            type="button"
                            class="program-button"
                            data-button=name
                            on:click=move |_| live.send("/api/programs/button", ProgramButton { button: pressed.clone() })
                        >
                            {label}
                        </button>
                    }
                }
            </For>
        </div>
    }
}

/// The source with line numbers, the lines the running program waits in marked.
#[component]
fn Listing(source: RwSignal<String>) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let active_lines = Memo::new(move |_| {
        live.state.with(|s| {
            s.program
                .as_ref()
                .filter(|p| p.running)
                .map(|p| p.active.iter().map(|span| span.start.line).collect::<Vec<_>>())
                .unwrap_or_default()
        })
    });
    let lines = move || {
        source.with(|text| {
            text.lines()
                .enumerate()
                .map(|(i, line)| {
                    let number = i as u32 + 1;
                    let active = move || active_lines.with(|lines| lines.contains(&number));
                    view! {
                        <li class:active=active data-line=number>
                            <code>{line.to_string()}</code>
                        </li>
                    }
                })
                .collect_view()
        })
    };
    view! {
        <h3 class="sub">{text(i18n, |l| td_string!(l, program.listing))}</h3>
        <ol class="program-listing" id="program-listing" tabindex="0" aria-label=move || t_string!(i18n, program.listing)>
            {lines}
        </ol>
    }
}

/// The running (or last) program's chronogram: the last five seconds.
#[component]
fn LiveChronogram() -> impl IntoView {
    let live = use_live();
    let rows = Memo::new(move |_| {
        let mut rows = Rows {
            signals: [Builtin::Arrived, Builtin::Bump, Builtin::Tilt, Builtin::Shake]
                .into_iter()
                .map(Signal::Builtin)
                .collect(),
            variables: Vec::new(),
        };
        live.state.with(|s| {
            if let Some(p) = &s.program {
                rows.signals.extend(p.buttons.iter().cloned().map(Signal::Button));
                rows.signals.extend(p.emitted.iter().cloned().map(Signal::Emitted));
                rows.variables = p.variables.clone();
            }
        });
        rows
    });
    let now = move || live.state.with(|s| s.program.as_ref().map_or(0, |p| p.instant));
    view! {
        <Chronogram
            rows=rows.into()
            trace=live.program_trace.into()
            first=leptos::prelude::Signal::derive(move || now().saturating_sub(WINDOW))
            window=leptos::prelude::Signal::derive(|| WINDOW)
            id="program-chronogram"
        />
    }
}
