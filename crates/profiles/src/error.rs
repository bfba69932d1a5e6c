//! The crate's error type.

/// Why a profile could not be built.
///
/// Every variant carries the numbers (or the file position) that caused it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ProfileError {
    /// A profile parameter lies outside its allowed range (or is not finite).
    #[error(
        "profile parameter `{name}` = {} is out of range: allowed {allowed}",
        numerics::Shortest(*.value)
    )]
    InvalidParameter {
        /// Parameter name as in the constructor (`beta`, `central_ratio`, `concentration`, …).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A line of a profile table (CSV file) is malformed or violates the table's rules.
    #[error("profile table {path}, line {line}: {reason}")]
    Table {
        /// The file that was read.
        path: String,
        /// 1-based line number in that file.
        line: usize,
        /// What is wrong with the line.
        reason: String,
    },
    /// A point passed to a `from_points` constructor violates the table's rules.
    #[error("profile point {index} (0-based): {reason}")]
    InvalidPoint {
        /// 0-based index of the offending point.
        index: usize,
        /// What is wrong with the point.
        reason: String,
    },
    /// A profile table has fewer points than its interpolation needs.
    #[error("profile table {source_name} has {found} points; at least {required} are needed")]
    TooFewPoints {
        /// The file path, or `<points>` for `from_points`.
        source_name: String,
        /// Number of points found.
        found: usize,
        /// Minimum number of points.
        required: usize,
    },
    /// The `x` and shape (or `w` and density) columns passed to `from_points` differ in length.
    #[error("profile columns differ in length: {abscissae} abscissae, {values} values")]
    LengthMismatch {
        /// Length of the abscissa column.
        abscissae: usize,
        /// Length of the value column.
        values: usize,
    },
    /// A profile file could not be read.
    #[error("cannot read profile table {path}: {reason}")]
    Io {
        /// The file path.
        path: String,
        /// The operating system's message.
        reason: String,
    },
}

/// Largest concentration of the cusped closed-form halos (NFW, Hernquist): their closed forms
/// divide by c⁴, safe far beyond this.
pub(crate) const MAX_CUSPED_CONCENTRATION: f64 = 1e6;

/// A cusped halo's concentration c, checked: 0 < c ≤ [`MAX_CUSPED_CONCENTRATION`].
pub(crate) fn check_cusped_concentration(c: f64) -> Result<f64, ProfileError> {
    check("concentration", c, "0 < concentration <= 1e6", |c| {
        c > 0.0 && c <= MAX_CUSPED_CONCENTRATION
    })
}

/// Returns `value` if it is finite and satisfies `ok`, else `InvalidParameter`.
pub(crate) fn check(
    name: &'static str,
    value: f64,
    allowed: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, ProfileError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(ProfileError::InvalidParameter {
            name,
            value,
            allowed,
        })
    }
}
