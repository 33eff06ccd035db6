//! Why a target is out of reach, in the page's language, with the numbers.

use crate::i18n::*;
use cablebot_shared::Refusal;

/// The refusal as a sentence in the current language (the geometry layer's English text if a new kind appears); `Locale::en` for the server's own words.
pub fn refusal_text(locale: Locale, refusal: &Refusal) -> String {
    let l = locale;
    let f2 = |v: f64| format!("{v:.2}");
    let f3 = |v: f64| format!("{v:.3}");
    match refusal {
        Refusal::InvalidTarget { reason } => td_string!(l, refusal.invalid, reason = reason.to_string()).to_string(),
        Refusal::BelowFloor { z_m, floor_m } => {
            td_string!(l, refusal.below_floor, z = f3(*z_m), floor = f3(*floor_m)).to_string()
        }
        Refusal::TooCloseToCoils { cable, below_m, min_m } => td_string!(
            l,
            refusal.too_close,
            cable = cable.to_string(),
            below = f3(*below_m),
            min = f3(*min_m)
        )
        .to_string(),
        Refusal::CableTooLong { cable, needed_m, max_m } => td_string!(
            l,
            refusal.too_long,
            cable = cable.to_string(),
            needed = f2(*needed_m),
            max = f2(*max_m)
        )
        .to_string(),
        Refusal::CableTooShort { cable, needed_m, min_m } => td_string!(
            l,
            refusal.too_short,
            cable = cable.to_string(),
            needed = f3(*needed_m),
            min = f3(*min_m)
        )
        .to_string(),
        Refusal::Slack { cable, best_n, min_n } => td_string!(
            l,
            refusal.slack,
            cable = cable.to_string(),
            best = f2(*best_n),
            min = f2(*min_n)
        )
        .to_string(),
        Refusal::TensionTooHigh { cable, needed_n, max_n } => td_string!(
            l,
            refusal.tension_too_high,
            cable = cable.to_string(),
            needed = f2(*needed_n),
            max = f2(*max_n)
        )
        .to_string(),
        other => other.to_string(),
    }
}
