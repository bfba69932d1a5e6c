//! The crate's error type: one variant per physical or input situation, carrying the numbers.

use numerics::Shortest;
use thiserror::Error;

/// "outside the spectrum's valid range [min, max] unit", or, where the spectrum's k range is
/// too narrow for any radius (min > max), says so instead of printing a reversed interval.
fn outside(min: f64, max: f64, unit: &str) -> String {
    if min <= max {
        format!(
            "outside the spectrum's valid range [{}, {}] {unit}",
            Shortest(min),
            Shortest(max)
        )
    } else {
        format!(
            "cannot be integrated: the spectrum's k range is too narrow for any scale (the \
             integrals need at least {} and at most {} {unit}; k_max/k_min must exceed {})",
            Shortest(min),
            Shortest(max),
            crate::special::RADIUS_HIGH_K_FACTOR / crate::special::RADIUS_LOW_K_FACTOR
        )
    }
}

/// Everything that can go wrong in `peaks`.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PeaksError {
    /// A scalar input outside its allowed range (or not finite).
    #[error("invalid parameter {name} = {}: allowed {allowed}", Shortest(*.value))]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The power-spectrum file could not be opened or read.
    #[error("cannot read power-spectrum file {path}: {source}")]
    SpectrumIo {
        /// File path.
        path: String,
        /// Underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A data line of a power-spectrum file does not hold two numbers `k P(k)`.
    #[error("{path}:{line}: cannot read two numbers k, P(k) from {text:?}")]
    SpectrumParse {
        /// File path (or `<memory>` for in-memory tables).
        path: String,
        /// 1-based line number.
        line: usize,
        /// The offending line.
        text: String,
    },
    /// k does not increase strictly from one data line to the next.
    #[error(
        "{path}:{line}: k = {} h/Mpc is not larger than the previous k = {} h/Mpc",
        Shortest(*.k),
        Shortest(*.previous)
    )]
    SpectrumNotIncreasing {
        /// File path.
        path: String,
        /// 1-based line number.
        line: usize,
        /// k on this line.
        k: f64,
        /// k on the previous data line.
        previous: f64,
    },
    /// A k or P(k) value that is not finite and positive (a log-log table needs both > 0).
    #[error(
        "{path}:{line}: k = {} h/Mpc, P = {} (Mpc/h)^3: both must be finite and > 0",
        Shortest(*.k),
        Shortest(*.power)
    )]
    SpectrumNonPositive {
        /// File path.
        path: String,
        /// 1-based line number.
        line: usize,
        /// k on this line.
        k: f64,
        /// P(k) on this line.
        power: f64,
    },
    /// Too few data rows for a cubic spline.
    #[error("{path}: {rows} data rows, at least {min} needed")]
    SpectrumTooShort {
        /// File path.
        path: String,
        /// Number of data rows found.
        rows: usize,
        /// Minimum required.
        min: usize,
    },
    /// The requested integration cut `k_max` lies outside the spectrum's k range.
    #[error("k_max = {k_max} h/Mpc outside the spectrum's k range ({k_min}, {k_hi}] h/Mpc")]
    KMaxOutOfRange {
        /// Requested cut.
        k_max: f64,
        /// Lowest k of the spectrum.
        k_min: f64,
        /// Highest k of the spectrum.
        k_hi: f64,
    },
    /// The cut k ≤ k_max removes so much of σ(8 Mpc/h)² that normalising to σ8 would be
    /// meaningless ([`crate::MAX_SIGMA8_CUT`]).
    #[error(
        "k_max = {k_max} h/Mpc keeps only {:.4}% of sigma(8 Mpc/h)^2: a cut must remove at most \
         1% of it (only small-scale power), or the sigma8 normalisation rescales the whole \
         spectrum; use k_max >= ~10 h/Mpc",
        100.0 * retained
    )]
    CutRemovesSigma8 {
        /// Requested cut (h/Mpc).
        k_max: f64,
        /// σ8² with the cut over σ8² without it.
        retained: f64,
    },
    /// The smoothing mass is not below the halo mass.
    #[error(
        "smoothing_mass_msun_h = {smoothing_mass_msun_h:e} must be below the halo mass \
         mass_msun_h = {mass_msun_h:e} M_sun/h (the ratio M_f/M must be < 1)"
    )]
    SmoothingNotBelowHalo {
        /// M_f (M_⊙/h).
        smoothing_mass_msun_h: f64,
        /// M (M_⊙/h).
        mass_msun_h: f64,
    },
    /// A smoothing / top-hat radius for which the spectrum's k range does not cover the integrals.
    #[error("{what} = {} Mpc/h {}", Shortest(*.radius), outside(*.min, *.max, "Mpc/h"))]
    RadiusOutOfRange {
        /// Which radius (smoothing radius R_f, top-hat radius, Lagrangian radius).
        what: &'static str,
        /// The radius asked for.
        radius: f64,
        /// Smallest radius the spectrum supports.
        min: f64,
        /// Largest radius the spectrum supports.
        max: f64,
    },
    /// A mass whose radius lies outside the spectrum's valid range (no silent extrapolation).
    #[error("{what} = {} M_sun/h {}", Shortest(*.mass), outside(*.min, *.max, "M_sun/h"))]
    MassOutOfRange {
        /// Which mass (smoothing mass M_f, halo mass M, top-hat mass).
        what: &'static str,
        /// The mass asked for.
        mass: f64,
        /// Smallest mass the spectrum supports.
        min: f64,
        /// Largest mass the spectrum supports.
        max: f64,
    },
    /// The unnormalised spectrum has a σ8 integral that is zero or not finite.
    #[error("cannot normalise: the unnormalised top-hat sigma(8 Mpc/h)^2 is {variance}")]
    Normalisation {
        /// The offending variance.
        variance: f64,
    },
    /// No peak height ν in the searched bracket reproduces the seed (eq:dens_profile_real).
    #[error(
        "no peak height nu in [{nu_lo}, {nu_hi}] gives the seed {seed}: residuals {residual_lo}, {residual_hi}"
    )]
    NoPeakHeight {
        /// The target seed δ̄_i(R_i)/a_i.
        seed: f64,
        /// Lowest ν tried.
        nu_lo: f64,
        /// Highest ν tried.
        nu_hi: f64,
        /// Relative residual at `nu_lo`.
        residual_lo: f64,
        /// Relative residual at `nu_hi`.
        residual_hi: f64,
    },
    /// The peak profile vanishes at the halo radius, so it cannot be normalised there.
    #[error("the peak profile at the halo radius R = {radius} Mpc/h is {value}: cannot normalise")]
    DegenerateProfile {
        /// Lagrangian radius.
        radius: f64,
        /// Unnormalised δ̄ there.
        value: f64,
    },
    /// A root solve failed.
    #[error("no convergence in {what}: {detail}")]
    NoConvergence {
        /// What was being solved.
        what: &'static str,
        /// Numbers describing the failure.
        detail: String,
    },
    /// An error from the background cosmology (seed, growth factor).
    #[error(transparent)]
    Cosmo(#[from] cosmo::CosmoError),
}

/// Result alias for this crate.
pub type Result<T> = std::result::Result<T, PeaksError>;

/// `Ok(value)` when `value` is finite and satisfies `ok`, else [`PeaksError::InvalidParameter`].
pub(crate) fn check(
    name: &'static str,
    value: f64,
    allowed: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(PeaksError::InvalidParameter {
            name,
            value,
            allowed,
        })
    }
}
