//! Label markup and the fonts that set it: `_{vir}` and `^{Λ}` (or `_c`, `^9` for a run of
//! letters and digits) are set as sub- and superscripts, smaller and off the baseline, a
//! subscript right under a superscript it follows (`𝒰^{Λ}_{vir}`); `\_` and `\^` are literal.
//! Used by every title, axis label and legend of a figure (PNG and SVG) and, as `<sub>` and
//! `<sup>`, by `reproduce`'s index.html.
//!
//! Text is set in DejaVu Sans (assets/fonts, Bitstream Vera licence). A glyph it lacks (the
//! script capitals 𝒰 𝒦 and the script 𝓋 of the paper's energies) is taken from STIX General
//! (assets/fonts, SIL Open Font License 1.1, from matplotlib's mpl-data), glyph by glyph.

use std::sync::LazyLock;

use ab_glyph::{Font, FontRef, ScaleFont};

/// The text font, DejaVu Sans.
pub static MAIN_FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
/// The fallback for glyphs DejaVu Sans lacks, STIX General.
pub static FALLBACK_FONT: &[u8] = include_bytes!("../../../assets/fonts/STIXGeneral.ttf");
/// The family name the main font is registered under with plotters.
pub const MAIN_FAMILY: &str = "sans-serif";
/// The fallback's family name: also the SVG's CSS font list for those glyphs.
pub const FALLBACK_FAMILY: &str = "STIXGeneral, STIX Two Math, serif";

/// Sub- and superscripts are set at this fraction of the text size …
const SCRIPT_SIZE: f64 = 0.7;
/// … with their baseline this fraction of the text size below (subscript) …
const SUB_DROP: f64 = 0.22;
/// … or above (superscript) the text's.
const SUP_RISE: f64 = 0.38;

static FONTS: LazyLock<[FontRef<'static>; 2]> = LazyLock::new(|| {
    // both are embedded TrueType files, checked by the tests below
    [
        FontRef::try_from_slice(MAIN_FONT).expect("DejaVu Sans parses"),
        FontRef::try_from_slice(FALLBACK_FONT).expect("STIX General parses"),
    ]
});

/// Where a piece of text sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// On the baseline.
    Base,
    /// Subscript.
    Sub,
    /// Superscript.
    Sup,
}

/// A stretch of text at one level.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Piece {
    /// The characters, markup removed.
    pub text: String,
    /// Its level.
    pub level: Level,
}

/// The pieces of a marked-up label.
pub fn parse(s: &str) -> Vec<Piece> {
    let mut out: Vec<Piece> = Vec::new();
    let push = |text: String, level: Level, out: &mut Vec<Piece>| {
        if text.is_empty() {
            return;
        }
        match out.last_mut() {
            Some(p) if p.level == level && level == Level::Base => p.text.push_str(&text),
            _ => out.push(Piece { text, level }),
        }
    };
    let chars: Vec<char> = s.chars().collect();
    let mut i = 0;
    let mut base = String::new();
    while i < chars.len() {
        let c = chars[i];
        if c == '\\' && matches!(chars.get(i + 1), Some('_' | '^')) {
            base.push(chars[i + 1]);
            i += 2;
            continue;
        }
        let level = match c {
            '_' => Level::Sub,
            '^' => Level::Sup,
            _ => {
                base.push(c);
                i += 1;
                continue;
            }
        };
        let (text, next) = if chars.get(i + 1) == Some(&'{') {
            match chars[i + 2..].iter().position(|&c| c == '}') {
                Some(n) => (chars[i + 2..i + 2 + n].iter().collect(), i + 3 + n),
                // an unclosed brace is text
                None => (String::new(), i),
            }
        } else {
            let n = chars[i + 1..]
                .iter()
                .take_while(|c| c.is_alphanumeric())
                .count();
            (chars[i + 1..i + 1 + n].iter().collect(), i + 1 + n)
        };
        if next == i || text.is_empty() {
            // a lone `_` or `^` is text
            base.push(c);
            i += 1;
            continue;
        }
        push(std::mem::take(&mut base), Level::Base, &mut out);
        push(text, level, &mut out);
        i = next;
    }
    push(base, Level::Base, &mut out);
    out
}

/// `s` with its `_` and `^` made literal (a value or name inside a label).
pub fn escape(s: &str) -> String {
    s.replace('_', "\\_").replace('^', "\\^")
}

/// The label's characters without markup (what a reader reads, in one line).
pub fn plain(s: &str) -> String {
    parse(s).into_iter().map(|p| p.text).collect()
}

/// The label as HTML: escaped, sub- and superscripts as `<sub>`, `<sup>`.
pub fn html(s: &str) -> String {
    parse(s)
        .into_iter()
        .map(|p| {
            let t = p
                .text
                .replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('>', "&gt;");
            match p.level {
                Level::Base => t,
                Level::Sub => format!("<sub>{t}</sub>"),
                Level::Sup => format!("<sup>{t}</sup>"),
            }
        })
        .collect()
}

/// Which embedded font draws `c`: 0 (DejaVu Sans) or 1 (STIX General); `None` if neither.
pub fn font_of(c: char) -> Option<usize> {
    FONTS.iter().position(|f| f.glyph_id(c).0 != 0)
}

/// The characters of `s` (markup removed) that neither font has, whitespace aside.
pub fn missing(s: &str) -> Vec<char> {
    let mut v: Vec<char> = plain(s)
        .chars()
        .filter(|c| !c.is_whitespace() && font_of(*c).is_none())
        .collect();
    v.dedup();
    v
}

/// One run of text in one font at one size, placed in the label's own frame (x along the
/// text, y down, 0 at the label's baseline).
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The characters.
    pub text: String,
    /// 0: [`MAIN_FAMILY`], 1: [`FALLBACK_FAMILY`].
    pub font: usize,
    /// Size in pixels (plotters' text size).
    pub size: f64,
    /// Left edge.
    pub x: f64,
    /// Baseline (positive: below the label's).
    pub baseline: f64,
    /// Not text but a bar of this length at height `baseline` (a macron or overline, drawn
    /// as a line: fonts place those marks for x-height letters, and the backends disagree on
    /// where a lone combining mark goes).
    pub bar: Option<f64>,
}

/// Thickness of a [`Run::bar`], as a fraction of its size.
pub const BAR_THICKNESS: f64 = 0.06;

/// The family a run is drawn in.
pub fn family(font: usize) -> &'static str {
    if font == 0 {
        MAIN_FAMILY
    } else {
        FALLBACK_FAMILY
    }
}

/// Advance width of `text` in font `font` at `size` (as plotters measures it).
fn advance(text: &str, font: usize, size: f64) -> f64 {
    let f = FONTS[font].as_scaled(size as f32);
    let mut w = 0.0_f32;
    let mut prev = None;
    for c in text.chars() {
        let g = f.glyph_id(c);
        if let Some(p) = prev {
            w += f.kern(p, g);
        }
        w += f.h_advance(g);
        prev = Some(g);
    }
    f64::from(w)
}

/// A combining macron or overline (δ̄), drawn as a bar over the character before it.
fn is_bar(c: char) -> bool {
    matches!(c, '\u{304}' | '\u{305}')
}

/// Height of the top of `c` (font `font`, at `size`) above the baseline.
fn glyph_top(c: char, font: usize, size: f64) -> f64 {
    let f = &FONTS[font];
    let g = f.glyph_id(c).with_scale(size as f32);
    f.outline_glyph(g)
        .map_or(0.0, |o| -f64::from(o.px_bounds().min.y))
}

/// The label `s` set at `size`: its runs and total width.
pub fn layout(s: &str, size: f64) -> (Vec<Run>, f64) {
    let mut runs = Vec::new();
    let mut x = 0.0;
    // a script right after a script of the other kind stacks on it: (its level, start, width)
    let mut last_script: Option<(Level, f64, f64)> = None;
    for p in parse(s) {
        let (sz, baseline) = match p.level {
            Level::Base => (size, 0.0),
            Level::Sub => (SCRIPT_SIZE * size, SUB_DROP * size),
            Level::Sup => (SCRIPT_SIZE * size, -SUP_RISE * size),
        };
        let stack = match last_script {
            Some((l, start, w)) if p.level != Level::Base && l != p.level => Some((start, w)),
            _ => None,
        };
        let start = stack.map_or(x, |(s, _)| s);
        let mut at = start;
        // split into runs by font (a glyph neither has is drawn, visibly wrong, in the main
        // one); a macron or overline is a bar over the character before it
        let mut chars = p.text.chars().peekable();
        // the last character set, its font and its left edge
        let mut prev: Option<(char, usize, f64)> = None;
        while let Some(c) = chars.next() {
            if is_bar(c) {
                if let Some((b, font, left)) = prev {
                    let adv = advance(&b.to_string(), font, sz);
                    runs.push(Run {
                        text: String::new(),
                        font,
                        size: sz,
                        x: left + 0.1 * adv,
                        baseline: baseline - glyph_top(b, font, sz) - 2.0 * BAR_THICKNESS * sz,
                        bar: Some(0.8 * adv),
                    });
                }
                continue;
            }
            let font = font_of(c).unwrap_or(0);
            let mut text = c.to_string();
            while let Some(&d) = chars.peek() {
                if is_bar(d) || font_of(d).unwrap_or(0) != font {
                    break;
                }
                text.push(d);
                chars.next();
            }
            let w = advance(&text, font, sz);
            let last = text.chars().last().unwrap_or(c);
            prev = Some((last, font, at + w - advance(&last.to_string(), font, sz)));
            runs.push(Run {
                text,
                font,
                size: sz,
                x: at,
                baseline,
                bar: None,
            });
            at += w;
        }
        let width = at - start;
        x = match stack {
            Some((s, w)) => s + w.max(width),
            None => at,
        };
        last_script = match (p.level, stack) {
            (Level::Base, _) | (_, Some(_)) => None,
            (l, None) => Some((l, start, width)),
        };
    }
    (runs, x)
}

/// Width of the label `s` set at `size`.
pub fn width(s: &str, size: f64) -> f64 {
    layout(s, size).1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(text: &str, level: Level) -> Piece {
        Piece {
            text: text.into(),
            level,
        }
    }

    #[test]
    fn sub_and_superscripts_in_both_forms() {
        assert_eq!(
            parse("R_vir/R_{ta}"),
            vec![
                p("R", Level::Base),
                p("vir", Level::Sub),
                p("/R", Level::Base),
                p("ta", Level::Sub)
            ]
        );
        assert_eq!(
            parse("10^9 M⊙"),
            vec![
                p("10", Level::Base),
                p("9", Level::Sup),
                p(" M⊙", Level::Base)
            ]
        );
        assert_eq!(parse("f_Δ"), vec![p("f", Level::Base), p("Δ", Level::Sub)]);
        // literal and lone marks stay text; an unclosed brace too
        assert_eq!(plain(r"mass\_msun a _ b ^{x"), "mass_msun a _ b ^{x");
        assert_eq!(html("Δ_c < 10^{-3}"), "Δ<sub>c</sub> &lt; 10<sup>-3</sup>");
    }

    #[test]
    fn a_subscript_after_a_superscript_stacks_under_it() {
        let (runs, w) = layout("U^{Λ}_{vir}", 20.0);
        assert_eq!(runs.len(), 3);
        let (sup, sub) = (&runs[1], &runs[2]);
        assert_eq!(sup.x, sub.x, "same left edge");
        assert!(sup.baseline < 0.0 && sub.baseline > 0.0);
        assert!((sup.size - 14.0).abs() < 1e-12 && (sub.size - 14.0).abs() < 1e-12);
        // the width is U plus the wider script ("vir"), not their sum
        let u = advance("U", 0, 20.0);
        let vir = advance("vir", 0, 14.0);
        assert!((w - (u + vir)).abs() < 1e-9);
    }

    #[test]
    fn a_macron_is_a_bar_just_over_its_letter() {
        // δ̄x̄: a bar over the middle 80% of each letter, two thicknesses above its top (δ is
        // taller than x: its bar is higher); the bars take no width
        let (runs, w) = layout("δ\u{304}x\u{304}", 20.0);
        let bars: Vec<&Run> = runs.iter().filter(|r| r.bar.is_some()).collect();
        assert_eq!((runs.len(), bars.len()), (4, 2));
        let (d, x) = (advance("δ", 0, 20.0), advance("x", 0, 20.0));
        assert!((bars[0].x - 0.1 * d).abs() < 1e-9 && bars[0].bar == Some(0.8 * d));
        assert!((bars[1].x - (d + 0.1 * x)).abs() < 1e-9);
        let gap = 2.0 * BAR_THICKNESS * 20.0;
        assert!((bars[0].baseline + glyph_top('δ', 0, 20.0) + gap).abs() < 1e-9);
        assert!(
            bars[0].baseline < bars[1].baseline - 2.0,
            "δ's bar is higher"
        );
        assert!((w - d - x).abs() < 1e-9);
    }

    #[test]
    fn the_script_letters_come_from_the_fallback_and_nothing_else_does() {
        // DejaVu Sans has no U+1D4B0, U+1D4A6, U+1D4CB (nor the Fraktur 𝔛 of 𝔛_ta); STIX
        // General has them
        for c in ['𝒰', '𝒦', '𝓋', '𝔛'] {
            assert_eq!(font_of(c), Some(1), "{c}");
        }
        for c in ['a', 'Δ', 'β', '⊙', '₀', '²', 'ϱ'] {
            assert_eq!(font_of(c), Some(0), "{c}");
        }
        let (runs, _) = layout("𝒰_{ta} x", 10.0);
        let fonts: Vec<(&str, usize)> = runs.iter().map(|r| (r.text.as_str(), r.font)).collect();
        assert_eq!(fonts, vec![("𝒰", 1), ("ta", 0), (" x", 0)]);
        // a character no font has is reported
        assert_eq!(missing("a\u{10FFFD}b"), vec!['\u{10FFFD}']);
    }
}
