//! The two keyword sets, English and French, of the one grammar.
//!
//! Every keyword is one [`Keyword`]; the parser accepts any spelling of it in either language, so a program
//! may mix them (a French class copying an English example still compiles). Words are matched without regard
//! to case, because phones capitalise the first word of a line; French words are also accepted without their
//! accents (`repeter`, `emettre`), because not every keyboard types them easily.

use serde::{Deserialize, Serialize};

/// The language a program (or a message about it) is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Lang {
    /// English keywords.
    En,
    /// French keywords.
    Fr,
}

/// A reserved word of the language. Multi-word keywords (`move to`, `en parallèle`) are one keyword.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Keyword {
    /// `move to (x, y, z)`: a straight line to an absolute point.
    MoveTo,
    /// `move by (dx, dy, dz)`: a straight line shifted from where it starts.
    MoveBy,
    /// `go "name"`: to a saved position.
    Go,
    /// `coil A wind 0.5`.
    Coil,
    /// `wind` (shortens the cable).
    Wind,
    /// `unwind` (pays out cable).
    Unwind,
    /// `wait 2 s`.
    Wait,
    /// `await SIGNAL`.
    Await,
    /// `await S within 5 s`.
    Within,
    /// `… else { }`.
    Else,
    /// `repeat 3 { }`.
    Repeat,
    /// `loop { }`.
    Loop,
    /// `par { } and { }`.
    Par,
    /// `… and { }` between `par` branches.
    And,
    /// `abort { } when S`.
    Abort,
    /// `… when S` after `abort` and `suspend`.
    When,
    /// `… then { }` after `abort … when S`.
    Then,
    /// `suspend { } when S`.
    Suspend,
    /// `every S { }`.
    Every,
    /// `emit NAME`.
    Emit,
    /// `button NAME`.
    Button,
    /// `await immediate S`, `abort … when immediate S`: also looks at the instant the statement starts.
    Immediate,
    /// `present S { } else { }`: tests S in this instant.
    Present,
    /// `pause`: one instant.
    Pause,
    /// `halt`: for ever.
    Halt,
    /// `sustain NAME`: emits NAME in every instant.
    Sustain,
    /// `loop { } each S`. The French word is `chaque`, as `every`'s: after a loop's `}` on the same line it is
    /// this one.
    Each,
    /// `trap T { }`.
    Trap,
    /// `exit T`.
    Exit,
    /// `weak abort { } when S`.
    Weak,
    /// `signal S { }`: a local signal (the same word in French).
    Signal,
    /// `var n = 0`: a variable (`variable` in French; `var` is understood too).
    Var,
    /// `if n > 2 { } else { }`: a condition on values, or on `pre(S)`. The French word is `si`, as `present`'s:
    /// `si S { }` with a signal alone tests it in this instant, `si n > 2 { }` compares.
    If,
}

impl Keyword {
    /// Every keyword, for tables and tests.
    pub const ALL: [Keyword; 33] = [
        Keyword::MoveTo,
        Keyword::MoveBy,
        Keyword::Go,
        Keyword::Coil,
        Keyword::Wind,
        Keyword::Unwind,
        Keyword::Wait,
        Keyword::Await,
        Keyword::Within,
        Keyword::Else,
        Keyword::Repeat,
        Keyword::Loop,
        Keyword::Par,
        Keyword::And,
        Keyword::Abort,
        Keyword::When,
        Keyword::Then,
        Keyword::Suspend,
        Keyword::Every,
        Keyword::Emit,
        Keyword::Button,
        Keyword::Immediate,
        // After `Every`: `chaque` alone is `every`'s word (see `Each`).
        Keyword::Present,
        Keyword::Pause,
        Keyword::Halt,
        Keyword::Sustain,
        Keyword::Each,
        Keyword::Trap,
        Keyword::Exit,
        Keyword::Weak,
        Keyword::Signal,
        Keyword::Var,
        // After `Present`: `si` alone is `present`'s word (the parser reads a condition after either).
        Keyword::If,
    ];

    /// The keyword as written in `lang` (the form the pretty-printer and the messages use).
    pub fn word(self, lang: Lang) -> &'static str {
        let (en, fr) = self.words();
        match lang {
            Lang::En => en,
            Lang::Fr => fr,
        }
    }

    fn words(self) -> (&'static str, &'static str) {
        match self {
            Keyword::MoveTo => ("move to", "aller à"),
            Keyword::MoveBy => ("move by", "déplacer de"),
            Keyword::Go => ("go", "aller"),
            Keyword::Coil => ("coil", "bobine"),
            Keyword::Wind => ("wind", "enrouler"),
            Keyword::Unwind => ("unwind", "dérouler"),
            Keyword::Wait => ("wait", "attendre"),
            Keyword::Await => ("await", "attendre"),
            Keyword::Within => ("within", "dans"),
            Keyword::Else => ("else", "sinon"),
            Keyword::Repeat => ("repeat", "répéter"),
            Keyword::Loop => ("loop", "boucle"),
            Keyword::Par => ("par", "en parallèle"),
            Keyword::And => ("and", "et"),
            Keyword::Abort => ("abort", "interrompre"),
            Keyword::When => ("when", "quand"),
            Keyword::Then => ("then", "puis"),
            Keyword::Suspend => ("suspend", "suspendre"),
            Keyword::Every => ("every", "chaque"),
            Keyword::Emit => ("emit", "émettre"),
            Keyword::Button => ("button", "bouton"),
            Keyword::Immediate => ("immediate", "immédiat"),
            Keyword::Present => ("present", "si"),
            Keyword::Pause => ("pause", "pause"),
            Keyword::Halt => ("halt", "arrêt"),
            Keyword::Sustain => ("sustain", "maintenir"),
            Keyword::Each => ("each", "chaque"),
            Keyword::Trap => ("trap", "piège"),
            Keyword::Exit => ("exit", "sortir"),
            Keyword::Weak => ("weak", "faible"),
            Keyword::Signal => ("signal", "signal"),
            Keyword::Var => ("var", "variable"),
            Keyword::If => ("if", "si"),
        }
    }
}

/// What a single word means to the parser, before the grammar looks at its neighbours.
///
/// `move`, `aller`, `déplacer` and `en` start multi-word keywords; `attendre` is both `wait` and `await` (a
/// number follows the first, a signal the second).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Word {
    /// A whole keyword by itself.
    Keyword(Keyword),
    /// `move`: `to` or `by` follows.
    Move,
    /// `aller`: `à` (move to) or a string (go) follows.
    Aller,
    /// `déplacer`: `de` follows.
    Deplacer,
    /// `en`: `parallèle` follows.
    En,
    /// `attendre`: `wait` before a number, `await` before a signal.
    Attendre,
    /// A built-in input signal.
    Builtin(Builtin),
    /// Not a reserved word: a name.
    Name,
}

/// True when `text` is one of `words` (the second words of multi-word keywords, units): these are not
/// reserved, they only mean something in their place (`emit to` emits a signal named `to`).
pub(crate) fn is_word(text: &str, expected: &[&str]) -> bool {
    expected.iter().any(|w| same_word(text, w))
}

/// Classifies one word (already split on spaces and punctuation).
pub(crate) fn classify(text: &str) -> Word {
    let is = |words: &[&str]| words.iter().any(|w| same_word(text, w));
    if is(&["move"]) {
        return Word::Move;
    }
    if is(&["aller"]) {
        return Word::Aller;
    }
    if is(&["déplacer"]) {
        return Word::Deplacer;
    }
    if is(&["en"]) {
        return Word::En;
    }
    if is(&["attendre"]) {
        return Word::Attendre;
    }
    for keyword in Keyword::ALL {
        let (en, fr) = keyword.words();
        // Multi-word keywords are recognised from their first word above.
        if !en.contains(' ') && is(&[en]) || !fr.contains(' ') && is(&[fr]) {
            return Word::Keyword(keyword);
        }
    }
    for builtin in Builtin::ALL {
        if is(&[builtin.word(Lang::En), builtin.word(Lang::Fr)]) {
            return Word::Builtin(builtin);
        }
    }
    Word::Name
}

/// True when two words are the same in lower case and without French accents. Compares as it goes,
/// without building the folded strings: the parser calls it for every keyword on every word.
pub(crate) fn same_word(a: &str, b: &str) -> bool {
    fold(a).eq(fold(b))
}

fn fold(text: &str) -> impl Iterator<Item = char> + '_ {
    text.chars().flat_map(char::to_lowercase).map(|c| match c {
        'à' | 'â' | 'ä' => 'a',
        'é' | 'è' | 'ê' | 'ë' => 'e',
        'î' | 'ï' => 'i',
        'ô' | 'ö' => 'o',
        'ù' | 'û' | 'ü' => 'u',
        'ç' => 'c',
        other => other,
    })
}

/// The input signals the host provides (besides `button NAME`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Builtin {
    /// A motion of this program ended (reached its target).
    Arrived,
    /// The emergency stop was pressed.
    Stopped,
    /// A drive reported a fault.
    Fault,
    /// Present in every instant (one tick of the motion service).
    Tick,
    /// The platform was bumped.
    Bump,
    /// The platform was tilted.
    Tilt,
    /// The platform was shaken.
    Shake,
    /// The Pythagoras challenge's target was reached.
    ChallengeDone,
}

impl Builtin {
    /// Every built-in signal.
    pub const ALL: [Builtin; 8] = [
        Builtin::Arrived,
        Builtin::Stopped,
        Builtin::Fault,
        Builtin::Tick,
        Builtin::Bump,
        Builtin::Tilt,
        Builtin::Shake,
        Builtin::ChallengeDone,
    ];

    /// The signal's name in `lang`.
    pub fn word(self, lang: Lang) -> &'static str {
        let (en, fr) = match self {
            Builtin::Arrived => ("arrived", "arrivé"),
            Builtin::Stopped => ("stopped", "arrêté"),
            Builtin::Fault => ("fault", "panne"),
            Builtin::Tick => ("tick", "top"),
            Builtin::Bump => ("bump", "choc"),
            Builtin::Tilt => ("tilt", "incliné"),
            Builtin::Shake => ("shake", "secousse"),
            Builtin::ChallengeDone => ("challenge_done", "défi_réussi"),
        };
        match lang {
            Lang::En => en,
            Lang::Fr => fr,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_keyword_word_is_recognised_in_both_languages() {
        for keyword in Keyword::ALL {
            for lang in [Lang::En, Lang::Fr] {
                let first = keyword.word(lang).split(' ').next().unwrap_or_default();
                assert_ne!(classify(first), Word::Name, "{keyword:?} in {lang:?}: {first}");
            }
        }
    }

    #[test]
    fn words_match_without_case_or_accents() {
        assert_eq!(classify("Répéter"), Word::Keyword(Keyword::Repeat));
        assert_eq!(classify("repeter"), Word::Keyword(Keyword::Repeat));
        assert_eq!(classify("EMETTRE"), Word::Keyword(Keyword::Emit));
        assert_eq!(classify("choc"), Word::Builtin(Builtin::Bump));
        assert_eq!(classify("defi_reussi"), Word::Builtin(Builtin::ChallengeDone));
        assert_eq!(classify("red"), Word::Name);
        assert_eq!(classify("rouge"), Word::Name);
        assert_eq!(classify("Piege"), Word::Keyword(Keyword::Trap));
        assert_eq!(classify("arret"), Word::Keyword(Keyword::Halt));
        assert_eq!(classify("arrete"), Word::Builtin(Builtin::Stopped));
        assert_eq!(classify("SI"), Word::Keyword(Keyword::Present));
        assert_eq!(classify("chaque"), Word::Keyword(Keyword::Every));
        assert_eq!(classify("each"), Word::Keyword(Keyword::Each));
        assert_eq!(classify("Signal"), Word::Keyword(Keyword::Signal));
        assert_eq!(classify("var"), Word::Keyword(Keyword::Var));
        assert_eq!(classify("variable"), Word::Keyword(Keyword::Var));
        assert_eq!(classify("if"), Word::Keyword(Keyword::If));
        assert_eq!(classify("si"), Word::Keyword(Keyword::Present));
        assert_eq!(classify("pre"), Word::Name, "functions are not reserved");
    }
}
