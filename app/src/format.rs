//! Numbers as the pages show them: metres with millimetre precision, newtons, percentages.

/// `1.234 m`
pub fn metres(value: f64) -> String {
    format!("{value:.3} m")
}

/// `[0.500, 0.500, 0.800]` without the brackets: `0.500, 0.500, 0.800`
pub fn point(p: [f64; 3]) -> String {
    format!("{:.3}, {:.3}, {:.3}", p[0], p[1], p[2])
}

/// `value` with `decimals` decimals, never `-0.00`: a rounding artefact should not read as a direction.
pub fn fixed(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

/// A coordinate with millimetre precision, never `-0.000`.
pub fn fixed3(value: f64) -> String {
    fixed(value, 3)
}

/// `1.2 mm`
pub fn millimetres(value: f64) -> String {
    format!("{value:.1} mm")
}

/// `2.45 N`
pub fn newtons(value: f64) -> String {
    format!("{value:.2} N")
}

/// A typed number: accepts a decimal comma (French keyboards) as well as a point.
pub fn parse_number(text: &str) -> Option<f64> {
    let value: f64 = text.trim().replace(',', ".").parse().ok()?;
    value.is_finite().then_some(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_decimal_comma_is_a_decimal_point() {
        assert_eq!(parse_number(" 0,25 "), Some(0.25));
        assert_eq!(parse_number("-1.5"), Some(-1.5));
    }

    #[test]
    fn a_tiny_negative_coordinate_shows_as_zero() {
        assert_eq!(fixed3(-0.0001), "0.000");
        assert_eq!(fixed3(-0.0), "0.000");
        assert_eq!(fixed3(-0.25), "-0.250");
        assert_eq!(fixed(-0.004, 2), "0.00");
        assert_eq!(fixed(-0.006, 2), "-0.01");
    }

    #[test]
    fn words_nan_and_infinity_are_not_numbers() {
        assert_eq!(parse_number("abc"), None);
        assert_eq!(parse_number("NaN"), None);
        assert_eq!(parse_number("inf"), None);
        assert_eq!(parse_number(""), None);
    }
}
