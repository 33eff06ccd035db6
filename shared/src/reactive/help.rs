//! The editor's help: every statement of the language with an example, in both keyword sets. The app writes
//! what each one does in the page's language (`program.help_<id>` in its locales); a test makes sure every
//! statement has an entry and every example compiles.

use super::lang::Lang;

/// One statement (or one form of it) and its example.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HelpEntry {
    /// A stable identifier, for the app's sentence (`help_<id>`).
    pub id: &'static str,
    /// The example with English keywords.
    pub en: &'static str,
    /// The same with French keywords.
    pub fr: &'static str,
}

impl HelpEntry {
    /// The example in `lang`.
    pub fn example(&self, lang: Lang) -> &'static str {
        match lang {
            Lang::En => self.en,
            Lang::Fr => self.fr,
        }
    }
}

const fn entry(id: &'static str, en: &'static str, fr: &'static str) -> HelpEntry {
    HelpEntry { id, en, fr }
}

/// Every statement, in the order the help lists them: motions, time, signals, control, preemption, values.
pub const HELP: [HelpEntry; 33] = [
    entry("move_to", "move to (1.5, 1.5, 0.8)", "aller à (1.5, 1.5, 0.8)"),
    entry("move_by", "move by (0.1, 0, -0.05)", "déplacer de (0.1, 0, -0.05)"),
    entry("go", "go \"home\"", "aller \"maison\""),
    entry("coil", "coil A wind 0.5", "bobine A enrouler 0.5"),
    entry("wait", "wait 500 ms", "attendre 500 ms"),
    entry("pause", "pause", "pause"),
    entry("halt", "halt", "arrêt"),
    entry("emit", "emit done", "émettre fini"),
    entry("sustain", "sustain busy", "maintenir occupé"),
    entry("await", "await bump", "attendre choc"),
    entry(
        "await_immediate",
        "await immediate button go",
        "attendre immédiat bouton go",
    ),
    entry("await_count", "await 3 bump", "attendre 3 choc"),
    entry(
        "await_within",
        "await button go within 5 s else { emit late }",
        "attendre bouton go dans 5 s sinon { émettre tard }",
    ),
    entry(
        "present",
        "present button red { emit yes } else { emit no }",
        "si bouton rouge { émettre oui } sinon { émettre non }",
    ),
    entry("block", "{ emit a; emit b }", "{ émettre a; émettre b }"),
    entry(
        "repeat",
        "repeat 3 { move by (0.1, 0, 0) }",
        "répéter 3 { déplacer de (0.1, 0, 0) }",
    ),
    entry(
        "loop",
        "loop { move to (1.2, 1.5, 1.0); move to (1.8, 1.5, 1.0) }",
        "boucle { aller à (1.2, 1.5, 1.0); aller à (1.8, 1.5, 1.0) }",
    ),
    entry(
        "loop_each",
        "loop { emit dance; wait 1 s } each bump",
        "boucle { émettre danse; attendre 1 s } chaque choc",
    ),
    entry(
        "par",
        "par { move to (1.5, 1.5, 0.8) } and { emit started; wait 1 s; emit one_second }",
        "en parallèle { aller à (1.5, 1.5, 0.8) } et { émettre parti; attendre 1 s; émettre une_seconde }",
    ),
    entry(
        "abort",
        "abort { loop { move by (0.1, 0, 0) } } when button red then { move to (1.5, 1.5, 1.0) }",
        "interrompre { boucle { déplacer de (0.1, 0, 0) } } quand bouton rouge puis { aller à (1.5, 1.5, 1.0) }",
    ),
    entry(
        "weak_abort",
        "weak abort { loop { emit seen; pause } } when button red",
        "faible interrompre { boucle { émettre vu; pause } } quand bouton rouge",
    ),
    entry(
        "abort_time",
        "abort { sustain beep } when 2 s",
        "interrompre { maintenir bip } quand 2 s",
    ),
    entry(
        "suspend",
        "suspend { move to (1.8, 1.8, 1.0) } when button hold",
        "suspendre { aller à (1.8, 1.8, 1.0) } quand bouton pause",
    ),
    entry("every", "every bump { emit ouch }", "chaque choc { émettre aïe }"),
    entry("every_time", "every 2 s { emit beep }", "chaque 2 s { émettre bip }"),
    entry(
        "trap",
        "trap done { loop { await bump; exit done } }",
        "piège fini { boucle { attendre choc; sortir fini } }",
    ),
    entry(
        "signal",
        "signal near { par { wait 1 s; emit near } and { await near; emit heard } }",
        "signal proche { en parallèle { attendre 1 s; émettre proche } et { attendre proche; émettre entendu } }",
    ),
    entry(
        "var",
        "var n = 0\nevery bump { n = n + 1 }",
        "variable n = 0\nchaque choc { n = n + 1 }",
    ),
    entry(
        "if",
        "var n = 3\nif n > 2 { emit many } else { emit few }",
        "variable n = 3\nsi n > 2 { émettre beaucoup } sinon { émettre peu }",
    ),
    entry(
        "pre",
        "loop { if pre(bump) { emit after_bump }; pause }",
        "boucle { si pre(choc) { émettre après_choc }; pause }",
    ),
    entry(
        "emit_value",
        "emit height(0.8)\nemit twice(?height × 2)\npause\nemit before(pre(?height))",
        "émettre hauteur(0.8)\némettre double(?hauteur × 2)\npause\némettre avant(pre(?hauteur))",
    ),
    entry(
        "arithmetic",
        "var x = 0.3\nvar d = √(x × x + 0.16) − min(x, 0.1) ÷ 2 + max(1, 2) * sqrt(4) / 4 - 1",
        "variable x = 0.3\nvariable d = √(x × x + 0.16) − min(x, 0.1) ÷ 2 + max(1, 2) * racine(4) / 4 - 1",
    ),
    entry(
        "computed_move",
        "var n = 2\nemit height(0.8)\nmove to (1.5, 1.5, ?height)\nmove by (0, 0, -n * 0.05)",
        "variable n = 2\némettre hauteur(0.8)\naller à (1.5, 1.5, ?hauteur)\ndéplacer de (0, 0, -n * 0.05)",
    ),
];

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use super::*;
    use crate::reactive::ast::walk;
    use crate::reactive::{compile, StmtKind};

    fn kind(kind: &StmtKind) -> &'static str {
        match kind {
            StmtKind::Motion { .. } => "motion",
            StmtKind::Wait { .. } => "wait",
            StmtKind::Emit { .. } => "emit",
            StmtKind::Block { .. } => "block",
            StmtKind::Repeat { .. } => "repeat",
            StmtKind::Loop { .. } => "loop",
            StmtKind::Par { .. } => "par",
            StmtKind::Await { .. } => "await",
            StmtKind::Abort { .. } => "abort",
            StmtKind::Suspend { .. } => "suspend",
            StmtKind::Every { .. } => "every",
            StmtKind::Present { .. } => "present",
            StmtKind::Pause => "pause",
            StmtKind::Halt => "halt",
            StmtKind::Sustain { .. } => "sustain",
            StmtKind::LoopEach { .. } => "loop_each",
            StmtKind::Trap { .. } => "trap",
            StmtKind::Exit { .. } => "exit",
            StmtKind::Signal { .. } => "signal",
            StmtKind::EmitValue { .. } => "emit_value",
            StmtKind::Var { .. } => "var",
            StmtKind::Assign { .. } => "assign",
            StmtKind::If { .. } => "if",
            StmtKind::ComputedMove { .. } => "computed_move",
        }
    }

    #[test]
    fn every_statement_has_an_example_that_compiles_in_both_languages() {
        let mut seen = BTreeSet::new();
        for entry in HELP {
            for lang in [Lang::En, Lang::Fr] {
                let program = compile(entry.example(lang)).unwrap_or_else(|e| panic!("{}: {e:?}", entry.id));
                walk(&program.program().body, &mut |stmt| {
                    seen.insert(kind(&stmt.kind));
                });
            }
        }
        // The match above lists every kind: a new statement without an example fails here.
        let all = [
            "motion",
            "wait",
            "emit",
            "block",
            "repeat",
            "loop",
            "par",
            "await",
            "abort",
            "suspend",
            "every",
            "present",
            "pause",
            "halt",
            "sustain",
            "loop_each",
            "trap",
            "exit",
            "signal",
            "emit_value",
            "var",
            "assign",
            "if",
            "computed_move",
        ];
        for k in all {
            assert!(seen.contains(k), "no help example has a {k}");
        }
        let ids: BTreeSet<_> = HELP.iter().map(|e| e.id).collect();
        assert_eq!(ids.len(), HELP.len(), "ids are unique");
    }
}
