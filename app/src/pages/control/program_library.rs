//! The one list of the programs the robot keeps (`[[programs]]`), whatever wrote them — the step editor, the
//! text editor, a script, or the server from an older configuration's sequences: Run starts one by its name,
//! Edit puts it in the editor (as steps if it is made only of steps), Delete removes it.

use crate::i18n::*;
use crate::live::{use_live, ControlKind};
use crate::text::text;
use crate::wire::{run_steps, ListedProgram, ProgramName};
use cablebot_shared::program_steps::read;
use leptos::prelude::*;

#[component]
pub fn ProgramLibrary(
    /// The saved programs, as the block last fetched them …
    programs: RwSignal<Vec<ListedProgram>>,
    /// … and how to fetch them again.
    refresh: Callback<()>,
    /// Runs the saved program of this name.
    run: Callback<String>,
    /// Puts this program in the editor.
    edit: Callback<ListedProgram>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let running = move || live.state.with(|s| s.program.as_ref().is_some_and(|p| p.running));
    let delete = move |name: String| {
        live.send_then(
            "/api/programs/delete",
            ProgramName { name },
            move |_, _: serde_json::Value| refresh.run(()),
        )
    };
    let rows = move || {
        programs.with(|list| {
            list.iter()
                .map(|program| {
                    let steps = read(&program.source).map(|(p, _)| run_steps(&p.steps));
                    let kind = if steps.is_some() { "steps" } else { "text" };
                    let (for_run, for_delete, for_edit) = (program.name.clone(), program.name.clone(), program.clone());
                    view! {
                        <li class="program" data-name=program.name.clone() data-kind=kind>
                            <span class="name">{program.name.clone()}</span>
                            <span class="where">
                                {move || match steps {
                                    Some(count) => t_string!(i18n, sequence.step_count, count = count).to_string(),
                                    None => t_string!(i18n, program.as_text_kind).to_string(),
                                }}
                            </span>
                            <div class="sequence-actions">
                                <button
                                    type="button"
                                    class="run primary"
                                    disabled=move || running() || live.lock(ControlKind::Other).is_some()
                                    on:click=move |_| run.run(for_run.clone())
                                >
                                    {text(i18n, |l| td_string!(l, program.run))}
                                </button>
                                <button type="button" class="edit" on:click=move |_| edit.run(for_edit.clone())>
                                    {text(i18n, |l| td_string!(l, program.edit))}
                                </button>
                                <button
                                    type="button"
                                    class="delete"
                                    disabled=move || !live.may_set_up()
                                    on:click=move |_| delete(for_delete.clone())
                                >
                                    {text(i18n, |l| td_string!(l, program.delete))}
                                </button>
                            </div>
                        </li>
                    }
                })
                .collect_view()
        })
    };
    view! {
        <h3 class="programs-title" id="program-library-title">{text(i18n, |l| td_string!(l, program.library))}</h3>
        <Show
            when=move || programs.with(|list| !list.is_empty())
            fallback=move || view! { <p class="empty">{text(i18n, |l| td_string!(l, program.library_empty))}</p> }
        >
            <ul class="sequence-list" id="program-list" aria-labelledby="program-library-title">{rows}</ul>
        </Show>
    }
}
