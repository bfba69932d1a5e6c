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

#[cfg(test)]
mod tests {
    use super::*;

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
