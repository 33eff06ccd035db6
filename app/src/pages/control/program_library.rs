//! The programs the robot keeps (`[[programs]]`) and the stored sequences written as programs: Load puts one in
//! the editor, Delete removes a saved one; Save keeps the editor's program under a name (the teacher's, checked
//! by the server as a run is).

use crate::client;
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use crate::wire::{ListedProgram, ProgramName, SavedProgram};
use leptos::prelude::*;
use leptos::task::spawn_local;

#[component]
pub fn ProgramLibrary(
    /// The editor's text, which Load replaces …
    source: RwSignal<String>,
    /// … and then asks the Programs block to bring the editor into view.
    reveal: RwSignal<bool>,
) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let programs = RwSignal::new(Vec::<ListedProgram>::new());
    let name = RwSignal::new(String::new());
    let refresh = move || {
        spawn_local(async move {
            if let Ok(list) = client::get::<Vec<ListedProgram>>("/api/programs").await {
                programs.set(list);
            }
        })
    };
    // Only the browser asks: the server's page is rendered before any list is needed.
    Effect::new(move |_| refresh());
    let save = move || {
        let program = SavedProgram {
            name: name.get().trim().to_string(),
            source: source.get(),
        };
        live.send_then("/api/programs/save", program, move |_, _: SavedProgram| refresh());
    };
    let delete = move |name: String| {
        live.send_then(
            "/api/programs/delete",
            ProgramName { name },
            move |_, _: serde_json::Value| refresh(),
        )
    };
    let rows = move || {
        programs.with(|list| {
            list.iter()
                .map(|program| {
                    let text_of = program.source.clone();
                    let name_of = program.name.clone();
                    let for_delete = program.name.clone();
                    let from_sequence = program.from_sequence;
                    view! {
                        <li class="program" data-name=program.name.clone() class:from-sequence=from_sequence>
                            <span class="name">{program.name.clone()}</span>
                            <Show when=move || from_sequence>
                                <span class="where">{text(i18n, |l| td_string!(l, program.from_sequence))}</span>
                            </Show>
                            <div class="sequence-actions">
                                <button
                                    type="button"
                                    class="load"
                                    on:click=move |_| {
                                        source.set(text_of.clone());
                                        name.set(name_of.clone());
                                        reveal.set(true);
                                    }
                                >
                                    {text(i18n, |l| td_string!(l, program.load))}
                                </button>
                                <Show when=move || !from_sequence>
                                    <button
                                        type="button"
                                        class="delete"
                                        disabled=move || !live.may_set_up()
                                        on:click={
                                            let for_delete = for_delete.clone();
                                            move |_| delete(for_delete.clone())
                                        }
                                    >
                                        {text(i18n, |l| td_string!(l, program.delete))}
                                    </button>
                                </Show>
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
        <form
            class="inline-form"
            on:submit=move |event| {
                event.prevent_default();
                save();
            }
        >
            <label for="program-name">{text(i18n, |l| td_string!(l, program.name))}</label>
            <input
                id="program-name"
                type="text"
                maxlength="60"
                autocomplete="off"
                prop:value=move || name.get()
                on:input=move |event| name.set(event_target_value(&event))
            />
            <button
                type="submit"
                id="program-save"
                disabled=move || !live.may_set_up() || name.with(|n| n.trim().is_empty())
            >
                {text(i18n, |l| td_string!(l, program.save))}
            </button>
        </form>
    }
}
