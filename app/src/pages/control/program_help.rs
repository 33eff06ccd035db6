//! The editor's help: every statement of the language with an example in the page's keyword set
//! (`reactive::help::HELP`), and what it does in the page's language.

use crate::i18n::*;
use crate::program_said::lang;
use crate::text::text;
use cablebot_shared::reactive::help::HELP;
use leptos::prelude::*;

/// What the statement `id` does, in `l`.
fn meaning(l: Locale, id: &str) -> String {
    match id {
        "move_to" => td_string!(l, program.help_move_to),
        "move_by" => td_string!(l, program.help_move_by),
        "go" => td_string!(l, program.help_go),
        "coil" => td_string!(l, program.help_coil),
        "wait" => td_string!(l, program.help_wait),
        "pause" => td_string!(l, program.help_pause),
        "halt" => td_string!(l, program.help_halt),
        "emit" => td_string!(l, program.help_emit),
        "sustain" => td_string!(l, program.help_sustain),
        "await" => td_string!(l, program.help_await),
        "await_immediate" => td_string!(l, program.help_await_immediate),
        "await_count" => td_string!(l, program.help_await_count),
        "await_within" => td_string!(l, program.help_await_within),
        "present" => td_string!(l, program.help_present),
        "block" => td_string!(l, program.help_block),
        "repeat" => td_string!(l, program.help_repeat),
        "loop" => td_string!(l, program.help_loop),
        "loop_each" => td_string!(l, program.help_loop_each),
        "par" => td_string!(l, program.help_par),
        "abort" => td_string!(l, program.help_abort),
        "weak_abort" => td_string!(l, program.help_weak_abort),
        "abort_time" => td_string!(l, program.help_abort_time),
        "suspend" => td_string!(l, program.help_suspend),
        "every" => td_string!(l, program.help_every),
        "every_time" => td_string!(l, program.help_every_time),
        "trap" => td_string!(l, program.help_trap),
        "signal" => td_string!(l, program.help_signal),
        "var" => td_string!(l, program.help_var),
        "if" => td_string!(l, program.help_if),
        "pre" => td_string!(l, program.help_pre),
        "emit_value" => td_string!(l, program.help_emit_value),
        "arithmetic" => td_string!(l, program.help_arithmetic),
        "computed_move" => td_string!(l, program.help_computed_move),
        _ => "",
    }
    .to_string()
}

#[component]
pub fn ProgramHelp() -> impl IntoView {
    let i18n = use_i18n();
    let rows = move || {
        let locale = i18n.get_locale();
        HELP.iter()
            .map(|entry| {
                view! {
                    <dt data-help=entry.id><pre><code>{entry.example(lang(locale))}</code></pre></dt>
                    <dd>{meaning(locale, entry.id)}</dd>
                }
            })
            .collect_view()
    };
    view! {
        <details class="program-help" id="program-help">
            <summary>{text(i18n, |l| td_string!(l, program.help_title))}</summary>
            <dl>{rows}</dl>
            <p class="hint">{text(i18n, |l| td_string!(l, program.help_values))}</p>
        </details>
    }
}
