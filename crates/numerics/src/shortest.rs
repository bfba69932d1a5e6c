//! Numbers in messages: the shortest text that reads back to the same f64, with an exponent
//! where plain decimals would be long (`1e308`, not 309 digits; `1e-300`, not 300 zeros; `1e12`, not 13 digits).

use std::fmt;

/// Plain decimals are used for 10⁻⁴ ≤ |v| < 10⁶ (and 0); outside, the exponent form, which
/// reads better for masses in M_⊙/h (`1e12`, not `1000000000000`).
const PLAIN_BELOW: f64 = 1e6;
/// See [`PLAIN_BELOW`].
const PLAIN_FROM: f64 = 1e-4;

/// Displays an f64 in its shortest round-trip form: `1.5`, `-1`, `0.001`, `1e308`,
/// `2.5e-7`, `inf`, `NaN`. Both forms are Rust's shortest representation that parses back
/// to the same bits, so a value echoed in a message can be pasted back into a run file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shortest(pub f64);

impl fmt::Display for Shortest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let magnitude = v.abs();
        if !v.is_finite() || magnitude == 0.0 || (PLAIN_FROM..PLAIN_BELOW).contains(&magnitude) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// `text` with every decimal number longer than [`LONG_NUMBER`] characters rewritten in its
/// [`Shortest`] form: the physics crates' messages print f64 with Rust's `{}`, which writes
/// 10³⁰⁰ as 301 digits; a front end passes each message through this once.
pub fn shorten_numbers(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i].is_ascii_digit()
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'.'));
        if !starts {
            let c = text[i..].chars().next().unwrap_or(' ');
            out.push(c);
            i += c.len_utf8();
            continue;
        }
        let mut j = i;
        while j < bytes.len() && (bytes[j].is_ascii_digit() || bytes[j] == b'.') {
            j += 1;
        }
        let token = text[i..j].trim_end_matches('.');
        let end = i + token.len();
        match token.parse::<f64>() {
            Ok(v) if token.len() > LONG_NUMBER => out.push_str(&Shortest(v).to_string()),
            _ => out.push_str(token),
        }
        i = end;
    }
    out
}

/// Characters above which [`shorten_numbers`] rewrites a number: 17 significant digits, a
/// point and a sign are the most a shortest round-trip decimal needs.
const LONG_NUMBER: usize = 20;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_numbers_in_a_message_are_shortened_and_the_rest_kept() {
        let huge = format!("z_c = {}, t_c = 0, step 12, x = 0.25.", 1e300);
        assert_eq!(
            shorten_numbers(&huge),
            "z_c = 1e300, t_c = 0, step 12, x = 0.25."
        );
        let tiny = format!("a = {} and M_⊙/h = {}", 1e-30, 1e12);
        assert_eq!(
            shorten_numbers(&tiny),
            "a = 1e-30 and M_⊙/h = 1000000000000"
        );
        assert_eq!(shorten_numbers("v2 ≥ 10 (x1)"), "v2 ≥ 10 (x1)");
    }

    #[test]
    fn large_and_small_values_take_the_exponent_form() {
        let cases = [
            (1e308, "1e308"),
            (-1e308, "-1e308"),
            (f64::MAX, "1.7976931348623157e308"),
            (1e-300, "1e-300"),
            (2.5e-7, "2.5e-7"),
            (1e12, "1e12"),
            (1e6, "1e6"),
            (999999.5, "999999.5"),
            (1234567.0, "1.234567e6"),
            (1.5, "1.5"),
            (-1.0, "-1"),
            (0.0, "0"),
            (1e-4, "0.0001"),
            (f64::INFINITY, "inf"),
            (f64::NAN, "NaN"),
        ];
        for (v, text) in cases {
            assert_eq!(Shortest(v).to_string(), text);
        }
    }

    proptest::proptest! {
        /// Whatever the value, the text parses back to the same bits and is short.
        #[test]
        fn text_round_trips(bits in proptest::prelude::any::<u64>()) {
            let v = f64::from_bits(bits);
            proptest::prop_assume!(v.is_finite());
            let text = Shortest(v).to_string();
            proptest::prop_assert_eq!(text.parse::<f64>().unwrap().to_bits(), v.to_bits());
            proptest::prop_assert!(text.len() <= 24, "{}", text);
        }
    }
}
