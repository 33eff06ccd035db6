//! The step editor, a view of a program: a list of steps (go to a saved or an absolute point, a shift, a
//! wait, a repeat block), each with its fields; add, remove, move up and down — how a student on a phone
//! writes a program without typing. It edits the program's text (`super::super::programs`): the steps are
//! written into it as they change. A bad field is named next to the step and marked, whether this page or the
//! server found it.

use super::draft::{checked_steps, steps_of, Draft, FieldError, Kind, Reason};
use crate::components::decimal_input::DecimalInput;
use crate::i18n::*;
use crate::live::use_live;
use crate::text::text;
use crate::wire::{Step, StepProgram};
use cablebot_shared::program_steps::write;
use cablebot_shared::reactive::Lang;
use leptos::prelude::*;

/// What the step view holds; the Programs block puts a program's steps into it with [`Editor::load`].
#[derive(Clone, Copy)]
pub struct Editor {
    /// The comment lines above the steps, kept as they are.
    pub notes: RwSignal<Vec<String>>,
    pub steps: RwSignal<Vec<Draft>>,
    pub error: RwSignal<Option<FieldError>>,
    /// The keywords the text is written in: the program's own, or the page's for a new one.
    pub lang: RwSignal<Lang>,
    next_id: StoredValue<u64>,
    /// Steps added by a click are owned by the editor, not by whatever runs the click.
    owner: StoredValue<Option<Owner>>,
}

impl Editor {
    pub fn new(lang: Lang) -> Self {
        Self {
            notes: RwSignal::new(Vec::new()),
            steps: RwSignal::new(Vec::new()),
            error: RwSignal::new(None),
            lang: RwSignal::new(lang),
            next_id: StoredValue::new(0),
            owner: StoredValue::new(Owner::current()),
        }
    }

    fn in_owner<T>(self, make: impl FnOnce() -> T) -> T {
        match self.owner.get_value() {
            Some(owner) => owner.with(make),
            None => make(),
        }
    }

    fn new_id(self) -> u64 {
        self.next_id.update_value(|id| *id += 1);
        self.next_id.get_value()
    }

    fn new_step(self, kind: Kind) -> Draft {
        self.in_owner(|| Draft::new(self.new_id(), kind))
    }

    /// Puts a program's steps in the editor, written in `lang`.
    pub fn load(self, program: &StepProgram, lang: Lang) {
        let drafts = self.in_owner(|| {
            let mut next = move || self.new_id();
            program
                .steps
                .iter()
                .map(|step| Draft::from_step(step, &mut next))
                .collect()
        });
        self.notes.set(program.notes.clone());
        self.steps.set(drafts);
        self.error.set(None);
        self.lang.set(lang);
    }

    /// No step, no note: a new program, in `lang`.
    pub fn clear(self, lang: Lang) {
        self.load(&StepProgram::default(), lang);
    }

    /// Makes the caller follow every step and field (an effect that writes the text).
    pub fn track(self) {
        self.notes.track();
        self.lang.track();
        self.steps.with(|steps| steps.iter().for_each(|draft| draft.track()));
    }

    /// The program's text, if every typed field reads as a number.
    pub fn text(self) -> Option<String> {
        let steps = self.steps.with_untracked(|drafts| steps_of(drafts, "steps")).ok()?;
        Some(self.write(steps))
    }

    /// The program's text once its steps pass the step editor's rules; the first bad field otherwise.
    pub fn checked_text(self) -> Result<String, FieldError> {
        let steps = self.steps.with_untracked(|drafts| checked_steps(drafts))?;
        Ok(self.write(steps))
    }

    fn write(self, steps: Vec<Step>) -> String {
        let program = StepProgram {
            notes: self.notes.get_untracked(),
            steps,
        };
        write(&program, self.lang.get_untracked())
    }
}

/// Moves the step `id` of `list` by `by` places (−1 up, +1 down), if it can.
fn shift(list: RwSignal<Vec<Draft>>, id: u64, by: isize) {
    list.update(|steps| {
        if let Some(i) = steps.iter().position(|d| d.id == id) {
            let j = i as isize + by;
            if j >= 0 && (j as usize) < steps.len() {
                steps.swap(i, j as usize);
            }
        }
    });
}

fn remove(list: RwSignal<Vec<Draft>>, id: u64) {
    list.update(|steps| steps.retain(|d| d.id != id));
}

/// The steps view: the notes above, the steps with their fields, a row to add one, the first bad field.
#[component]
pub fn StepEditor(editor: Editor) -> impl IntoView {
    let i18n = use_i18n();
    let add_kind = RwSignal::new(Kind::MoveBy);
    let notes = move || {
        editor.notes.with(|notes| {
            (!notes.is_empty()).then(|| {
                let lines = notes.join("\n");
                view! { <pre class="step-notes" id="program-step-notes">{lines}</pre> }
            })
        })
    };
    view! {
        <div class="step-editor" id="program-steps-view">
            {notes}
            <Show
                when=move || editor.steps.with(|s| !s.is_empty())
                fallback=move || view! { <p class="empty">{text(i18n, |l| td_string!(l, sequence.no_steps))}</p> }
            >
                <ol class="steps" id="program-steps">
                    <For each=move || editor.steps.get() key=|draft| draft.id let:draft>
                        <StepRow editor draft />
                    </For>
                </ol>
            </Show>
            <AddStep editor list=editor.steps kind=add_kind allow_repeat=true id="program-steps-add" />
            {move || {
                editor
                    .error
                    .get()
                    .map(|error| {
                        view! {
                            <p class="field-error" id="program-steps-error" role="alert">
                                {error_text(i18n, &error)}
                            </p>
                        }
                    })
            }}
        </div>
    }
}

/// "steps[1].seconds: is not a number", in the page's language where the words are the page's own.
pub fn error_text(i18n: leptos_i18n::I18nContext<Locale>, error: &FieldError) -> String {
    let reason = match &error.reason {
        Reason::NotANumber => t_string!(i18n, sequence.not_a_number).to_string(),
        Reason::NotAWholeNumber => t_string!(i18n, sequence.not_a_whole_number).to_string(),
        Reason::Said(said) => crate::said::said(i18n.get_locale(), said),
    };
    if error.field.is_empty() {
        reason
    } else {
        format!("{}: {reason}", error.field)
    }
}

/// A kind to add and the button that adds it at the end of `list`.
#[component]
fn AddStep(
    editor: Editor,
    list: RwSignal<Vec<Draft>>,
    kind: RwSignal<Kind>,
    allow_repeat: bool,
    #[prop(into)] id: String,
) -> impl IntoView {
    let i18n = use_i18n();
    let add = move |_| {
        let draft = editor.new_step(kind.get_untracked());
        list.update(|steps| steps.push(draft));
    };
    let kind_id = format!("{id}-kind");
    view! {
        <div class="add-step">
            <label class="visually-hidden" for=kind_id.clone()>
                {text(i18n, |l| td_string!(l, sequence.kind))}
            </label>
            <KindSelect id=kind_id kind allow_repeat />
            <button type="button" id=id.clone() on:click=add>
                {text(i18n, |l| td_string!(l, sequence.add))}
            </button>
        </div>
    }
}

#[component]
fn KindSelect(#[prop(into)] id: String, kind: RwSignal<Kind>, allow_repeat: bool) -> impl IntoView {
    let i18n = use_i18n();
    let options = Kind::ALL
        .into_iter()
        .filter(|k| allow_repeat || *k != Kind::Repeat)
        .map(|k| {
            view! {
                <option value=k.as_str() selected=move || kind.get() == k>
                    {move || kind_label(i18n, k)}
                </option>
            }
        })
        .collect_view();
    view! {
        <select
            id=id
            name="kind"
            prop:value=move || kind.get().as_str()
            on:change=move |event| {
                if let Some(chosen) = Kind::parse(&event_target_value(&event)) {
                    kind.set(chosen)
                }
            }
        >
            {options}
        </select>
    }
}

pub fn kind_label(i18n: leptos_i18n::I18nContext<Locale>, kind: Kind) -> String {
    match kind {
        Kind::GoToPosition => t_string!(i18n, sequence.kind_go_to_position),
        Kind::GoTo => t_string!(i18n, sequence.kind_go_to),
        Kind::MoveBy => t_string!(i18n, sequence.kind_move_by),
        Kind::Wait => t_string!(i18n, sequence.kind_wait),
        Kind::Repeat => t_string!(i18n, sequence.kind_repeat),
    }
    .to_string()
}

/// Where a step sits: its list, its place in it, and its name in the API (`steps[1]`, `steps[1].steps[0]`).
#[derive(Clone, Copy)]
struct Place {
    list: RwSignal<Vec<Draft>>,
    index: Memo<usize>,
    prefix: Memo<String>,
}

impl Place {
    fn new(list: RwSignal<Vec<Draft>>, id: u64, parent: Option<Memo<String>>) -> Self {
        let index = Memo::new(move |_| list.with(|steps| steps.iter().position(|d| d.id == id).unwrap_or(0)));
        let prefix = Memo::new(move |_| match parent {
            Some(parent) => format!("{}.steps[{}]", parent.get(), index.get()),
            None => format!("steps[{}]", index.get()),
        });
        Self { list, index, prefix }
    }
}

/// A top-level step: its kind, its fields, up / down / remove; a repeat block holds a list of plain steps.
#[component]
fn StepRow(editor: Editor, draft: Draft) -> impl IntoView {
    let place = Place::new(editor.steps, draft.id, None);
    let error = editor.error;
    let own_error = move || error.with(|e| e.as_ref().filter(|e| e.is_in_step(&place.prefix.get())).cloned());
    let add_kind = RwSignal::new(Kind::MoveBy);
    view! {
        <li
            class="step"
            class:invalid=move || own_error().is_some()
            data-kind=move || draft.kind.get().as_str()
            data-field=move || place.prefix.get()
        >
            <RowHead draft place allow_repeat=true />
            <StepFields draft prefix=place.prefix error />
            <div class="repeat-body" hidden=move || draft.kind.get() != Kind::Repeat>
                <ol class="steps inner">
                    <For each=move || draft.inner.get() key=|inner| inner.id let:inner>
                        <InnerRow editor draft=inner list=draft.inner parent=place.prefix />
                    </For>
                </ol>
                <AddStep editor list=draft.inner kind=add_kind allow_repeat=false id=format!("step-{}-add", draft.id) />
            </div>
            <StepError error prefix=place.prefix />
        </li>
    }
}

/// A step inside a repeat block: the same row without a block of its own (a repeat holds no repeat).
#[component]
fn InnerRow(editor: Editor, draft: Draft, list: RwSignal<Vec<Draft>>, parent: Memo<String>) -> impl IntoView {
    let place = Place::new(list, draft.id, Some(parent));
    let error = editor.error;
    view! {
        <li
            class="step"
            class:invalid=move || error.with(|e| e.as_ref().is_some_and(|e| e.is_in_step(&place.prefix.get())))
            data-kind=move || draft.kind.get().as_str()
            data-field=move || place.prefix.get()
        >
            <RowHead draft place allow_repeat=false />
            <StepFields draft prefix=place.prefix error />
            <StepError error prefix=place.prefix />
        </li>
    }
}

/// The error of this step (not of a step inside it), under its fields.
#[component]
fn StepError(error: RwSignal<Option<FieldError>>, prefix: Memo<String>) -> impl IntoView {
    let i18n = use_i18n();
    move || {
        error
            .with(|e| e.as_ref().filter(|e| e.is_in_step(&prefix.get())).cloned())
            .map(|e| view! { <p class="field-error step-error">{error_text(i18n, &e)}</p> })
    }
}

/// The step's number, its kind, and up / down / remove.
#[component]
fn RowHead(draft: Draft, place: Place, allow_repeat: bool) -> impl IntoView {
    let i18n = use_i18n();
    let id = draft.id;
    let Place { list, index, .. } = place;
    let count = move || list.with(Vec::len);
    let select_id = format!("step-{id}-kind");
    view! {
        <div class="step-head">
            <span class="step-number">{move || index.get() + 1}</span>
            <label class="visually-hidden" for=select_id.clone()>
                {text(i18n, |l| td_string!(l, sequence.kind))}
            </label>
            <KindSelect id=select_id kind=draft.kind allow_repeat />
            <button
                type="button"
                class="icon up"
                aria-label=move || t_string!(i18n, sequence.up)
                disabled=move || index.get() == 0
                on:click=move |_| shift(list, id, -1)
            >
                "↑"
            </button>
            <button
                type="button"
                class="icon down"
                aria-label=move || t_string!(i18n, sequence.down)
                disabled=move || { index.get() + 1 >= count() }
                on:click=move |_| shift(list, id, 1)
            >
                "↓"
            </button>
            <button
                type="button"
                class="icon remove"
                aria-label=move || t_string!(i18n, sequence.remove)
                on:click=move |_| remove(list, id)
            >
                "×"
            </button>
        </div>
    }
}

/// The fields of one step; those of the other kinds stay in the page, hidden, keeping what was typed.
#[component]
fn StepFields(draft: Draft, prefix: Memo<String>, error: RwSignal<Option<FieldError>>) -> impl IntoView {
    let i18n = use_i18n();
    let live = use_live();
    let kind = draft.kind;
    let invalid = move |what: String| move || error.with(|e| e.as_ref().is_some_and(|e| e.names(&what))).to_string();
    let field = move |what: &str| format!("{}.{what}", prefix.get());
    let positions = move || {
        let chosen = draft.name.get();
        let mut names: Vec<String> = live.positions.with(|p| p.iter().map(|p| p.name.clone()).collect());
        if !chosen.is_empty() && !names.contains(&chosen) {
            names.push(chosen.clone());
        }
        names
            .into_iter()
            .map(|name| {
                let selected = name == chosen;
                view! {
                    <option value=name.clone() selected=selected>
                        {name.clone()}
                    </option>
                }
            })
            .collect_view()
    };
    // A new "go to a saved position" step takes the first saved position, so it is never empty by surprise.
    Effect::new(move |_| {
        if kind.get() == Kind::GoToPosition && draft.name.get_untracked().is_empty() {
            if let Some(first) = live.positions.with(|p| p.first().map(|p| p.name.clone())) {
                draft.name.set(first);
            }
        }
    });
    let xyz = ["x", "y", "z"]
        .into_iter()
        .enumerate()
        .map(|(k, axis)| {
            let label = move || match kind.get() {
                Kind::MoveBy => format!("d{axis} (m)"),
                _ => format!("{axis} (m)"),
            };
            view! {
                <label>
                    <span>{label}</span>
                    <DecimalInput value={draft.xyz[k]} {..} name=axis aria-invalid=move || invalid(field(&format!("{}[{k}]", kind.get().point_field())))() />
                </label>
            }
        })
        .collect_view();
    view! {
        <div class="step-fields">
            <label class="wide-field" hidden=move || kind.get() != Kind::GoToPosition>
                <span>{text(i18n, |l| td_string!(l, sequence.position))}</span>
                <select
                    name="position"
                    aria-invalid=move || invalid(field("name"))()
                    prop:value=move || draft.name.get()
                    on:change=move |event| draft.name.set(event_target_value(&event))
                >
                    {positions}
                </select>
            </label>
            <Show when=move || kind.get() == Kind::GoToPosition && live.positions.with(Vec::is_empty)>
                <p class="hint">{text(i18n, |l| td_string!(l, sequence.no_positions))}</p>
            </Show>
            <div class="step-xyz" hidden=move || !matches!(kind.get(), Kind::GoTo | Kind::MoveBy)>
                {xyz}
            </div>
            <label hidden=move || kind.get() != Kind::Wait>
                <span>{text(i18n, |l| td_string!(l, sequence.seconds))}</span>
                <DecimalInput value={draft.seconds} {..} name="seconds" aria-invalid=move || invalid(field("seconds"))() />
            </label>
            <label hidden=move || kind.get() != Kind::Repeat>
                <span>{text(i18n, |l| td_string!(l, sequence.times))}</span>
                <input
                    type="text"
                    inputmode="numeric"
                    autocomplete="off"
                    name="times"
                    aria-invalid=move || invalid(field("times"))()
                    prop:value=move || draft.times.get()
                    on:input=move |event| draft.times.set(event_target_value(&event))
                />
            </label>
        </div>
    }
}
