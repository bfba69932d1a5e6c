//! Reading two-column profile tables and reporting errors at their source.
//!
//! Format: UTF-8 text, one `a, b` pair per line, comma-separated. Blank lines and lines whose
//! first non-blank character is `#` are skipped. The first remaining line may be a header:
//! two comma-separated fields of which *neither* parses as a number (`x, shape`); a line with
//! one number and one word (`x, 1.0`) is an error, not a header, and so is `nan, inf` (both
//! parse as non-finite numbers); only the first data line may be a header. Every other line must hold
//! exactly two finite numbers. A byte-order mark at the start of the file is skipped; any
//! other invisible character in a field is shown escaped (`\u{feff}`) in the error.

use std::path::Path;

use crate::ProfileError;

/// Where a table's points came from, so errors can name the file line or the point index.
#[derive(Debug, Clone)]
pub(crate) enum Source {
    /// A CSV file with the 1-based line number of each point.
    File { path: String, lines: Vec<usize> },
    /// Points handed to a `from_points` constructor.
    Points,
}

impl Source {
    /// Human-readable name for [`ProfileError::TooFewPoints`].
    pub(crate) fn name(&self) -> String {
        match self {
            Source::File { path, .. } => path.clone(),
            Source::Points => "<points>".to_owned(),
        }
    }

    /// An error about point `index` (0-based), located at its file line where there is one.
    pub(crate) fn error(&self, index: usize, reason: String) -> ProfileError {
        match self {
            Source::File { path, lines } => ProfileError::Table {
                path: path.clone(),
                line: lines[index],
                reason,
            },
            Source::Points => ProfileError::InvalidPoint { index, reason },
        }
    }
}

/// Two parsed columns and their source.
pub(crate) type Columns = (Vec<f64>, Vec<f64>, Source);

/// Reads a two-column CSV profile table.
///
/// # Errors
/// [`ProfileError::Io`] if the file cannot be read; [`ProfileError::Table`] naming the line
/// for a wrong field count or a field that is not a finite number.
pub(crate) fn read_csv(path: &Path) -> Result<Columns, ProfileError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ProfileError::Io {
        path: name.clone(),
        reason: e.to_string(),
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let (mut a, mut b, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    let mut header_allowed = true;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let table_error = |reason: String| ProfileError::Table {
            path: name.clone(),
            line,
            reason,
        };
        let fields: Vec<&str> = trimmed.split(',').map(str::trim).collect();
        if fields.len() != 2 {
            return Err(table_error(format!(
                "expected 2 comma-separated fields, found {}",
                fields.len()
            )));
        }
        let parsed: Vec<Option<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        if header_allowed && parsed.iter().all(Option::is_none) {
            header_allowed = false;
            continue;
        }
        header_allowed = false;
        let mut values = [0.0; 2];
        for (slot, (field, value)) in values.iter_mut().zip(fields.iter().zip(parsed)) {
            match value {
                Some(v) if v.is_finite() => *slot = v,
                _ => {
                    return Err(table_error(format!(
                        "`{}` is not a finite number",
                        field.escape_debug()
                    )));
                }
            }
        }
        a.push(values[0]);
        b.push(values[1]);
        lines.push(line);
    }
    Ok((a, b, Source::File { path: name, lines }))
}

/// Checks the column lengths, the point count and finiteness shared by all tables.
pub(crate) fn check_columns(
    a: &[f64],
    b: &[f64],
    source: &Source,
    required: usize,
) -> Result<(), ProfileError> {
    if a.len() != b.len() {
        return Err(ProfileError::LengthMismatch {
            abscissae: a.len(),
            values: b.len(),
        });
    }
    if a.len() < required {
        return Err(ProfileError::TooFewPoints {
            source_name: source.name(),
            found: a.len(),
            required,
        });
    }
    for (k, (&ak, &bk)) in a.iter().zip(b).enumerate() {
        if !(ak.is_finite() && bk.is_finite()) {
            return Err(source.error(k, format!("non-finite value ({ak}, {bk})")));
        }
    }
    Ok(())
}

/// Checks strict increase of the abscissae.
pub(crate) fn check_increasing(a: &[f64], source: &Source, what: &str) -> Result<(), ProfileError> {
    for k in 1..a.len() {
        if a[k] <= a[k - 1] {
            return Err(source.error(
                k,
                format!(
                    "{what} = {} does not exceed the previous {what} = {}",
                    a[k],
                    a[k - 1]
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reads `text` as a table file; the error's line and reason, or the columns.
    fn read(name: &str, text: &str) -> Result<(Vec<f64>, Vec<f64>), (usize, String)> {
        let dir = std::env::temp_dir().join(format!("profiles-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        match read_csv(&path) {
            Ok((a, b, _)) => Ok((a, b)),
            Err(ProfileError::Table { line, reason, .. }) => Err((line, reason)),
            Err(other) => panic!("{other:?}"),
        }
    }

    #[test]
    fn the_header_rule_is_the_documented_one() {
        // Two words on the first line after comments and blanks: a header, skipped.
        let ok = read("header.csv", "# note\n\nx, shape\n0, 2\n1, 1\n").unwrap();
        assert_eq!(ok, (vec![0.0, 1.0], vec![2.0, 1.0]));
        // One number and one word is an error, not a header, naming the word.
        assert_eq!(
            read("mixed.csv", "x, 1.0\n0, 2\n1, 1\n"),
            Err((1, "`x` is not a finite number".to_string()))
        );
        // Only the first data line may be a header.
        assert_eq!(
            read("late.csv", "0, 2\nx, shape\n1, 1\n"),
            Err((2, "`x` is not a finite number".to_string()))
        );
        // `nan` and `inf` parse as (non-finite) numbers: no header, an error.
        assert_eq!(
            read("nan.csv", "nan, inf\n0, 2\n1, 1\n"),
            Err((1, "`nan` is not a finite number".to_string()))
        );
        // A third field is an error, header or not.
        assert_eq!(
            read("three.csv", "x, shape, extra\n0, 2\n"),
            Err((1, "expected 2 comma-separated fields, found 3".to_string()))
        );
    }
}
