//! Sequences: the stored ones with Run, Edit and Delete; the running one's progress with Pause / Resume and
//! Abort, and why the last one stopped (the emergency stop, a refused step, a coil fault, the tension limit);
//! the editor.

mod draft;
mod editor;

use crate::client;
use crate::components::session::LockNote;
use crate::i18n::*;
use crate::live::{use_live, ControlKind, Live};
use crate::text::text;
use crate::wire::{Deleted, Role, Sequence, SequenceCause, SequenceNameRequest, SequenceRun};
use editor::{Editor, SequenceEditor};
use leptos::prelude::*;
use leptos::task::spawn_local;

#[component]
pub fn Sequences(
    /// The Programs editor's text: "As a program" writes a sequence there …
    program: RwSignal<String>,
    /// … and then shows the editor (unfolding its block, whose code may not be here yet).
    show_program: Callback<()>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let sequences = RwSignal::new(Vec::<Sequence>::new());
    let refresh = move || {
        spawn_local(async move {
            if let Ok(list) = client::get::<Vec<Sequence>>("/api/sequences").await {
                sequences.set(list);
            }
        })
    };
    // Only the browser asks: the server's page is rendered before any list is needed.
    Effect::new(move |_| refresh());
    let editor = Editor::new();
    let on_saved = Callback::new(move |saved: Sequence| {
        editor.load(&saved);
        refresh();
    });
    let run = move |name: String| live.send("/api/sequences/run", SequenceNameRequest { name });
    let delete = move |name: String| {
        live.send_then(
            "/api/sequences/delete",
            SequenceNameRequest { name },
            move |_, _: Deleted| refresh(),
        )
    };
    let rows = move || {
        sequences.with(|list| {
            list.iter()
                .map(|sequence| {
                    let (for_run, for_delete) = (sequence.name.clone(), sequence.name.clone());
                    let for_edit = sequence.clone();
                    let as_program = sequence.clone();
                    let steps = sequence.run_steps();
                    view! {
                        <li class="sequence" data-name=sequence.name.clone()>
                            <span class="name">{sequence.name.clone()}</span>
                            <span class="where">{t!(i18n, sequence.step_count, count = steps)}</span>
                            <div class="sequence-actions">
                                <button
                                    type="button"
                                    class="run primary"
                                    disabled=move || live.lock(ControlKind::Other).is_some()
                                    on:click=move |_| run(for_run.clone())
                                >
                                    {text(i18n, |l| td_string!(l, sequence.run))}
                                </button>
                                <button type="button" class="edit" on:click=move |_| editor.load(&for_edit)>
                                    {text(i18n, |l| td_string!(l, sequence.edit))}
                                </button>
                                <button
                                    type="button"
                                    class="as-program"
                                    on:click=move |_| {
                                        let lang = crate::program_said::lang(i18n.get_locale());
                                        program.set(crate::sequence_program::program_source(&as_program, lang));
                                        show_program.run(());
                                    }
                                >
                                    {text(i18n, |l| td_string!(l, sequence.as_program))}
                                </button>
                                <button
                                    type="button"
                                    class="delete"
                                    disabled=move || !live.may_set_up()
                                    on:click=move |_| delete(for_delete.clone())
                                >
                                    {text(i18n, |l| td_string!(l, sequence.delete))}
                                </button>
                            </div>
                        </li>
                    }
                })
                .collect_view()
        })
    };
    view! {
        <>
            <RunProgress />
            <LockNote kind=ControlKind::Other />
            <Show
                when=move || sequences.with(|list| !list.is_empty())
                fallback=move || view! { <p class="empty">{text(i18n, |l| td_string!(l, sequence.empty))}</p> }
            >
                <ul class="sequence-list" id="sequence-list">{rows}</ul>
            </Show>
            <SequenceEditor editor on_saved />
        </>
    }
}

/// The running sequence (step, repetition, what it does) with Pause / Resume and Abort, or how the last one
/// ended.
#[component]
fn RunProgress() -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    // A memo: the state comes 50 times a second, the progress changes once a step.
    let run = Memo::new(move |_| live.state.with(|state| state.sequence_run.clone()));
    let viewer = move || live.role() == Some(Role::Viewer);
    let order = move |path: &'static str| {
        live.send_then(path, serde_json::json!({}), |_: Live, _: SequenceRun| {});
    };
    move || {
        run.get().map(|run| {
            let state = if run.running {
                if run.paused {
                    "paused"
                } else {
                    "running"
                }
            } else {
                "ended"
            };
            let cause = run.ended.as_ref().map(|end| cause_name(end.cause)).unwrap_or_default();
            let percent = if run.steps == 0 {
                100.0
            } else {
                100.0 * run.step as f64 / run.steps as f64
            };
            let running = run.running;
            let paused = run.paused;
            let what = progress_text(i18n, &run);
            let ended = run.ended.clone().map(|end| {
                let said = cause_text(i18n, end.cause);
                // The emergency stop's reason only repeats its name; the others say which step and why.
                let detailed = !matches!(end.cause, SequenceCause::Finished | SequenceCause::EmergencyStop);
                let finished = end.cause == SequenceCause::Finished;
                view! {
                    <p class="sequence-ended" class:preempted=!finished id="sequence-ended">
                        <strong>{said}</strong>
                        {detailed.then_some(move || format!(" — {}", crate::said::said(i18n.get_locale(), &end.said)))}
                    </p>
                }
            });
            let controls = running.then(|| {
                let pause_or_resume = move |_| {
                    if paused {
                        order("/api/sequences/resume")
                    } else {
                        order("/api/sequences/pause")
                    }
                };
                view! {
                    <progress max="100" value=format!("{percent:.0}")></progress>
                    <div class="run-actions">
                        <button type="button" id="sequence-pause" disabled=viewer on:click=pause_or_resume>
                            {move || {
                                if paused {
                                    t_string!(i18n, sequence.resume)
                                } else {
                                    t_string!(i18n, sequence.pause)
                                }
                            }}
                        </button>
                        <button
                            type="button"
                            id="sequence-abort"
                            class="danger"
                            disabled=viewer
                            on:click=move |_| order("/api/sequences/abort")
                        >
                            {text(i18n, |l| td_string!(l, sequence.abort))}
                        </button>
                    </div>
                }
            });
            view! {
                <div class="sequence-run" id="sequence-run" data-state=state data-cause=cause aria-live="polite">
                    <p class="sequence-doing">{what}</p>
                    {controls}
                    {ended}
                </div>
            }
        })
    }
}

/// "“square”: step 2 of 3 · repetition 1 of 2, step 1 of 5 · move by (…)"
fn progress_text(i18n: leptos_i18n::I18nContext<Locale>, run: &SequenceRun) -> String {
    let mut text = t_string!(
        i18n,
        sequence.progress,
        name = run.name.clone(),
        step = run.step + 1,
        steps = run.steps
    )
    .to_string();
    if let Some(repeat) = &run.repeat {
        text.push_str(" · ");
        text.push_str(
            &t_string!(
                i18n,
                sequence.repetition,
                iteration = repeat.iteration,
                times = repeat.times,
                step = repeat.step + 1,
                steps = repeat.steps
            )
            .to_string(),
        );
    }
    if run.running {
        text.push_str(" · ");
        match &run.doing_step {
            Some(step) => text.push_str(&crate::said::step(i18n.get_locale(), step)),
            None => text.push_str(&run.doing),
        }
    }
    if run.paused {
        text.push_str(" · ");
        text.push_str(t_string!(i18n, sequence.paused));
    }
    text
}

fn cause_name(cause: SequenceCause) -> &'static str {
    match cause {
        SequenceCause::Finished => "finished",
        SequenceCause::Aborted => "aborted",
        SequenceCause::EmergencyStop => "emergency_stop",
        SequenceCause::Workspace => "workspace",
        SequenceCause::TensionLimit => "tension_limit",
        SequenceCause::CoilFault => "coil_fault",
        SequenceCause::Invalid => "invalid",
    }
}

fn cause_text(i18n: leptos_i18n::I18nContext<Locale>, cause: SequenceCause) -> String {
    match cause {
        SequenceCause::Finished => t_string!(i18n, sequence.cause_finished),
        SequenceCause::Aborted => t_string!(i18n, sequence.cause_aborted),
        SequenceCause::EmergencyStop => t_string!(i18n, sequence.cause_emergency_stop),
        SequenceCause::Workspace => t_string!(i18n, sequence.cause_workspace),
        SequenceCause::TensionLimit => t_string!(i18n, sequence.cause_tension_limit),
        SequenceCause::CoilFault => t_string!(i18n, sequence.cause_coil_fault),
        SequenceCause::Invalid => t_string!(i18n, sequence.cause_invalid),
    }
    .to_string()
}
