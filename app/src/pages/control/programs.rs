//! Reactive programs (docs/REACTIVE.md): the editor, checked as the student types by the same compiler the
//! server runs (in WASM), the three examples, the saved programs, Run, Pause and Abort, the buttons the running program awaits, and the
//! live chronogram — one row per signal, a mark in every instant it was present — with the lines the program
//! waits in highlighted in the listing.

use super::chronogram::{Chronogram, Rows};
use crate::components::session::LockNote;
use crate::i18n::*;
use crate::live::{use_live, ControlKind};
use crate::program_said::{diagnostic, lang};
use crate::text::text;
use crate::wire::{ProgramButton, ProgramRequest};
use cablebot_shared::reactive::{compile, examples::EXAMPLES, Builtin, Diagnostic, Signal};
use leptos::prelude::*;

/// The chronogram's width in instants (5 s at 20 ms).
const WINDOW: u64 = 250;

/// Brings the editor into view (after a sequence or a saved program was written into it).
fn show_editor() {
    #[cfg(feature = "hydrate")]
    if let Some(editor) = document().get_element_by_id("program-source") {
        editor.scroll_into_view();
    }
}

#[component]
pub fn Programs(
    /// The editor's text; the Sequences block may write a sequence into it …
    source: RwSignal<String>,
    /// … and then asks for the editor to be brought into view (once this body is built, if it was not).
    reveal: RwSignal<bool>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    Effect::new(move |_| {
        if reveal.get() {
            reveal.set(false);
            // After the frame that unfolds the block: a hidden editor cannot be scrolled to.
            request_animation_frame(show_editor);
        }
    });
    let diagnostics = Memo::new(move |_| {
        source.with(|text| match compile(text) {
            Ok(program) => program.warnings().to_vec(),
            Err(list) => list,
        })
    });
    let has_errors = move || diagnostics.with(|list| list.iter().any(Diagnostic::is_error));
    let program = move || live.state.with(|state| state.program.clone());
    let running = move || program().is_some_and(|p| p.running);
    let paused = move || program().is_some_and(|p| p.running && p.paused);
    let locked = move || live.lock(ControlKind::Other).is_some();
    let load = move |id: &'static str| {
        if let Some(example) = EXAMPLES.iter().find(|e| e.id == id) {
            source.set(example.source(lang(i18n.get_locale())).to_string());
        }
    };
    let example_buttons = EXAMPLES
        .iter()
        .map(|example| {
            let id = example.id;
            view! {
                <button type="button" class="example" data-example=id on:click=move |_| load(id)>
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
    let ended = move || {
        program()
            .and_then(|p| p.ended)
            .map(|end| crate::said::said(i18n.get_locale(), &end.said))
    };
    let gutter = NodeRef::<leptos::html::Pre>::new();
    let line_numbers = move || {
        let lines = source.with(|text| text.split('\n').count());
        (1..=lines).map(|n| n.to_string()).collect::<Vec<_>>().join("\n")
    };
    view! {
        <>
            <p class="help">{text(i18n, |l| td_string!(l, program.help))}</p>
            <super::program_help::ProgramHelp />
            <LockNote kind=ControlKind::Other />
            <div class="program-examples" role="group" aria-label=move || t_string!(i18n, program.examples)>
                {example_buttons}
            </div>
            <label for="program-source">{text(i18n, |l| td_string!(l, program.source))}</label>
            // Line numbers beside the text, for the line:column of every message; the lines do not wrap,
            // so each number stays level with its line, and the numbers scroll with the text.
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
                    on:click=move |_| live.send("/api/programs/run", ProgramRequest { source: source.get() })
                >
                    {text(i18n, |l| td_string!(l, program.run))}
                </button>
                <button
                    type="button"
                    id="program-pause"
                    aria-pressed=move || paused().to_string()
                    disabled=move || !running() || locked()
                    on:click=move |_| {
                        let path = if paused() { "/api/programs/resume" } else { "/api/programs/pause" };
                        live.send(path, serde_json::json!({}))
                    }
                >
                    {move || {
                        if paused() {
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
                    disabled=move || !running() || locked()
                    on:click=move |_| live.send("/api/programs/abort", serde_json::json!({}))
                >
                    {text(i18n, |l| td_string!(l, program.abort))}
                </button>
            </div>
            <Show when=running>
                <ProgramButtons />
            </Show>
            {move || ended().map(|words| view! { <p class="program-ended" id="program-ended">{words}</p> })}
            <super::program_library::ProgramLibrary source reveal />
            <Listing source />
            <LiveChronogram />
            <super::program_dry_run::DryRun source />
        </>
    }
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
