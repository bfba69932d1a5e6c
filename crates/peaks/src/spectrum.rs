//! The [`PowerSpectrum`] trait, σ8 normalisation with the top-hat window, and the analytic
//! spectra: a pure power law (for closed-form tests) and BBKS with Sugiyama's shape parameter.
//!
//! ```
//! let p = peaks::Bbks::new(&cosmo::Cosmology::wmap7())?;
//! let s8 = peaks::sigma_top_hat(&p, 8.0)?;
//! assert!((s8 - 0.81).abs() < 1e-6);
//! # Ok::<(), peaks::PeaksError>(())
//! ```

use crate::error::{PeaksError, Result, check};
use crate::quad::push_panel;
use crate::special::{RADIUS_HIGH_K_FACTOR, RADIUS_LOW_K_FACTOR, top_hat_window};
use cosmo::Cosmology;
use std::f64::consts::PI;

/// The radius of the σ8 normalisation, 8 Mpc/h.
pub const SIGMA8_RADIUS: f64 = 8.0;

/// The k range [1e-6, 1e6] h/Mpc over which the analytic spectra are integrated.
///
/// Wide enough that every integral of the crate converges (the Gaussian moments for
/// R_f ≥ 8e-6 Mpc/h, the top-hat σ(R) for R ≤ 1e4 Mpc/h).
pub const ANALYTIC_K_RANGE: (f64, f64) = (1e-6, 1e6);

/// Largest panel width in ln k for non-oscillating integrands.
pub(crate) const LN_K_PANEL: f64 = 0.025;
/// Largest window phase k·R spanned by one panel of an oscillating integrand (radians).
pub(crate) const PHASE_PANEL: f64 = 1.0;
/// Top-hat integrals stop at k R = this: the neglected tail of ∫ P k² W² dk for a CDM
/// spectrum (W² ~ 4.5/(kR)⁴ on average there) is below 1e-9 of σ².
pub(crate) const TOP_HAT_CUT: f64 = 2000.0;

/// A linear z = 0 matter power spectrum P(k).
///
/// k in h/Mpc, P in (Mpc/h)³. An implementation is normalised (usually to the cosmology's σ8
/// with the top-hat window at R = 8 Mpc/h) and tells over which k it is valid. `k_max`, when
/// set, is where every integral of the crate stops. Beyond the integration limits
/// [`PowerSpectrum::integration_limits`] the spectrum is taken as zero: no extrapolation.
pub trait PowerSpectrum: Send + Sync + std::fmt::Debug {
    /// P(k) in (Mpc/h)³ for k in h/Mpc; 0 outside [`PowerSpectrum::integration_limits`].
    fn power(&self, k: f64) -> f64;
    /// The k range (h/Mpc) where the spectrum is defined (a table's ends; see
    /// [`ANALYTIC_K_RANGE`] for the fits).
    fn valid_k_range(&self) -> (f64, f64);
    /// Optional cut-off (h/Mpc) at which all integrals stop; `None` = the valid range's end.
    fn k_max(&self) -> Option<f64>;
    /// The k interval actually integrated: the valid range, cut at `k_max` when set.
    fn integration_limits(&self) -> (f64, f64) {
        let (lo, hi) = self.valid_k_range();
        (lo, self.k_max().map_or(hi, |m| m.min(hi)))
    }
    /// Sorted ln k (k in h/Mpc) where P(k) is not smooth (a table's spline knots); every
    /// quadrature panel of the crate ends at these, so each panel sees a smooth integrand.
    fn ln_k_breakpoints(&self) -> &[f64] {
        &[]
    }
    /// Smallest and largest smoothing / top-hat radius (Mpc/h) whose integrals the valid
    /// range covers: [`RADIUS_HIGH_K_FACTOR`]/k_hi to [`RADIUS_LOW_K_FACTOR`]/k_lo.
    fn radius_range(&self) -> (f64, f64) {
        let (lo, hi) = self.valid_k_range();
        (RADIUS_HIGH_K_FACTOR / hi, RADIUS_LOW_K_FACTOR / lo)
    }
}

/// Checks that `radius` (Mpc/h) lies in the spectrum's [`PowerSpectrum::radius_range`].
pub(crate) fn check_radius(
    spectrum: &dyn PowerSpectrum,
    what: &'static str,
    radius: f64,
) -> Result<f64> {
    let (min, max) = spectrum.radius_range();
    if radius.is_finite() && radius >= min && radius <= max {
        Ok(radius)
    } else {
        Err(PeaksError::RadiusOutOfRange {
            what,
            radius,
            min,
            max,
        })
    }
}

/// σ(R) with the top-hat window, σ² = (1/2π²)∫ P(k) W²(kR) k² dk, for R in Mpc/h.
///
/// W(y) = 3(sin y − y cos y)/y³. Integrated in ln k over the spectrum's integration limits,
/// up to k R = 2000, with panels that resolve both ln k (width ≤ 0.025) and the window's
/// oscillation (≤ 1 radian of k R). Errors: R outside [`PowerSpectrum::radius_range`].
#[doc(alias = "sigma_R")]
pub fn sigma_top_hat(spectrum: &dyn PowerSpectrum, radius: f64) -> Result<f64> {
    check_radius(spectrum, "top-hat radius", radius)?;
    let (lo, hi) = spectrum.integration_limits();
    Ok(top_hat_variance(
        &|k| spectrum.power(k),
        (lo, hi),
        radius,
        spectrum.ln_k_breakpoints(),
    )
    .sqrt())
}

/// (1/2π²)∫_lo^hi P(k) W²(kR) k² dk for any P (used for normalisation and σ(R)).
pub(crate) fn top_hat_variance(
    power: &dyn Fn(f64) -> f64,
    range: (f64, f64),
    radius: f64,
    breakpoints: &[f64],
) -> f64 {
    top_hat_variance_with(
        power,
        range,
        radius,
        (LN_K_PANEL, PHASE_PANEL, TOP_HAT_CUT),
        breakpoints,
    )
}

/// As [`top_hat_variance`] with explicit (ln-k width, phase, kR cut) (for convergence checks).
fn top_hat_variance_with(
    power: &dyn Fn(f64) -> f64,
    (lo, hi): (f64, f64),
    radius: f64,
    (ln_width, phase, cut): (f64, f64, f64),
    breakpoints: &[f64],
) -> f64 {
    let top = hi.min(cut / radius);
    let mut nodes = Vec::new();
    let mut weights = Vec::new();
    ln_k_panels(
        (lo, top),
        (ln_width, phase),
        radius,
        breakpoints,
        &mut nodes,
        &mut weights,
    );
    let sum: f64 = nodes
        .iter()
        .zip(&weights)
        .map(|(&x, &w)| {
            let k = x.exp();
            let win = top_hat_window(k * radius);
            w * power(k) * k * k * k * win * win
        })
        .sum();
    sum / (2.0 * PI * PI)
}

/// The amplitude A such that A·shape(k) has top-hat σ(8 Mpc/h) = σ8.
pub(crate) fn sigma8_amplitude(
    shape: &dyn Fn(f64) -> f64,
    range: (f64, f64),
    breakpoints: &[f64],
    sigma8: f64,
) -> Result<f64> {
    let variance = top_hat_variance(shape, range, SIGMA8_RADIUS, breakpoints);
    if variance.is_finite() && variance > 0.0 {
        Ok(sigma8 * sigma8 / variance)
    } else {
        Err(PeaksError::Normalisation { variance })
    }
}

/// Largest share of the top-hat σ(8 Mpc/h)² a cut k ≤ k_max may remove: a cut is meant to
/// drop small-scale power only (the paper's table stops at 1000 h/Mpc, which removes ~1e-12
/// of σ8²). Beyond this share the σ8 normalisation would rescale the whole spectrum to make
/// up for power removed at the scales σ8 measures, which has no meaning.
pub const MAX_SIGMA8_CUT: f64 = 0.01;

/// Refuses a cut `k_max` that removes more than [`MAX_SIGMA8_CUT`] of the top-hat σ8² of
/// `shape` over `range`.
pub(crate) fn check_cut_keeps_sigma8(
    shape: &dyn Fn(f64) -> f64,
    range: (f64, f64),
    k_max: f64,
    breakpoints: &[f64],
) -> Result<()> {
    let full = top_hat_variance(shape, range, SIGMA8_RADIUS, breakpoints);
    let cut = top_hat_variance(
        shape,
        (range.0, k_max.min(range.1)),
        SIGMA8_RADIUS,
        breakpoints,
    );
    let retained = cut / full;
    if retained >= 1.0 - MAX_SIGMA8_CUT {
        Ok(())
    } else {
        Err(PeaksError::CutRemovesSigma8 { k_max, retained })
    }
}

/// How an analytic spectrum is normalised: P(k) = `amplitude`·shape(k) with top-hat
/// σ(8 Mpc/h) = `sigma8`, every integral stopping at `k_max` when set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Normalisation {
    /// σ8 it is normalised to.
    pub(crate) sigma8: f64,
    /// A.
    pub(crate) amplitude: f64,
    /// The cut, h/Mpc.
    pub(crate) k_max: Option<f64>,
}

impl Normalisation {
    /// Not yet normalised (A = 1), to `sigma8`, uncut.
    pub(crate) fn to(sigma8: f64) -> Normalisation {
        Normalisation {
            sigma8,
            amplitude: 1.0,
            k_max: None,
        }
    }
}

/// A fitting formula's spectrum (BBKS, Eisenstein & Hu): its shape k^{n_s} T(k)² on
/// [`ANALYTIC_K_RANGE`] and its [`Normalisation`]; normalising, cutting and the
/// [`PowerSpectrum`] impl are shared.
pub(crate) trait AnalyticShape {
    /// The unnormalised shape at k (h/Mpc).
    fn shape(&self, k: f64) -> f64;
    /// The normalisation.
    fn normalisation(&self) -> &Normalisation;
    /// The normalisation, to set.
    fn normalisation_mut(&mut self) -> &mut Normalisation;

    /// The k interval integrated: [`ANALYTIC_K_RANGE`], cut at `k_max` when set.
    fn analytic_limits(&self) -> (f64, f64) {
        let (lo, hi) = ANALYTIC_K_RANGE;
        (lo, self.normalisation().k_max.map_or(hi, |m| m.min(hi)))
    }

    /// Sets A so that the top-hat σ(8 Mpc/h) is σ8.
    fn normalise(&mut self) -> Result<()> {
        let limits = self.analytic_limits();
        let sigma8 = self.normalisation().sigma8;
        let amplitude = sigma8_amplitude(&|k| self.shape(k), limits, &[], sigma8)?;
        self.normalisation_mut().amplitude = amplitude;
        Ok(())
    }

    /// The same spectrum with all integrals stopping at `k_max` (h/Mpc), re-normalised.
    fn cut_at(mut self, k_max: f64) -> Result<Self>
    where
        Self: Sized,
    {
        let k_max = check_k_max(k_max, ANALYTIC_K_RANGE)?;
        check_cut_keeps_sigma8(&|k| self.shape(k), self.analytic_limits(), k_max, &[])?;
        self.normalisation_mut().k_max = Some(k_max);
        self.normalise()?;
        Ok(self)
    }
}

impl<T: AnalyticShape + Send + Sync + std::fmt::Debug> PowerSpectrum for T {
    /// A·shape(k) inside the integration limits, 0 outside.
    fn power(&self, k: f64) -> f64 {
        let (lo, hi) = self.analytic_limits();
        if k >= lo && k <= hi {
            self.normalisation().amplitude * self.shape(k)
        } else {
            0.0
        }
    }
    fn valid_k_range(&self) -> (f64, f64) {
        ANALYTIC_K_RANGE
    }
    fn k_max(&self) -> Option<f64> {
        self.normalisation().k_max
    }
}

/// Validates an optional k_max against a k range.
pub(crate) fn check_k_max(k_max: f64, range: (f64, f64)) -> Result<f64> {
    if k_max.is_finite() && k_max > range.0 && k_max <= range.1 {
        Ok(k_max)
    } else {
        Err(PeaksError::KMaxOutOfRange {
            k_max,
            k_min: range.0,
            k_hi: range.1,
        })
    }
}

/// A pure power law P(k) = A kⁿ on a k range: the scale-free spectrum whose moments and
/// σ(R) have closed forms (used to test the quadratures).
#[derive(Debug, Clone, PartialEq)]
pub struct PowerLawSpectrum {
    amplitude: f64,
    index: f64,
    range: (f64, f64),
}

impl PowerLawSpectrum {
    /// P(k) = `amplitude`·k^`index` on `range` (h/Mpc).
    ///
    /// Errors: non-finite or non-positive amplitude, non-finite index, invalid range.
    pub fn new(amplitude: f64, index: f64, range: (f64, f64)) -> Result<Self> {
        check("amplitude", amplitude, "finite and > 0", |a| a > 0.0)?;
        check("index", index, "finite", |_| true)?;
        check("k_min", range.0, "finite and > 0", |k| k > 0.0)?;
        check("k_hi", range.1, "finite and > k_min", |k| k > range.0)?;
        Ok(Self {
            amplitude,
            index,
            range,
        })
    }
    /// The amplitude A.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }
    /// The index n.
    pub fn index(&self) -> f64 {
        self.index
    }
}

impl PowerSpectrum for PowerLawSpectrum {
    fn power(&self, k: f64) -> f64 {
        if k >= self.range.0 && k <= self.range.1 {
            self.amplitude * k.powf(self.index)
        } else {
            0.0
        }
    }
    fn valid_k_range(&self) -> (f64, f64) {
        self.range
    }
    fn k_max(&self) -> Option<f64> {
        None
    }
}

/// BBKS (Bardeen et al. 1986, eq. G3) CDM spectrum with Sugiyama's (1995) shape parameter,
/// P = A kⁿˢ T²(k/Γ), normalised to the cosmology's σ8.
///
/// T(q) = ln(1 + 2.34q)/(2.34q) [1 + 3.89q + (16.1q)² + (5.46q)³ + (6.71q)⁴]^{−1/4},
/// q = k/Γ (k in h/Mpc), Γ = Ω_m h exp(−Ω_b − √(2h) Ω_b/Ω_m). No baryon oscillations.
#[doc(alias = "BBKS")]
#[derive(Debug, Clone, PartialEq)]
pub struct Bbks {
    shape_gamma: f64,
    n_s: f64,
    normalisation: Normalisation,
}

impl Bbks {
    /// BBKS spectrum for `cosmo`, normalised to `cosmo.sigma8()`, over [`ANALYTIC_K_RANGE`].
    pub fn new(cosmo: &Cosmology) -> Result<Self> {
        let (om, ob, h) = (cosmo.omega_m(), cosmo.omega_b(), cosmo.h());
        let shape_gamma = om * h * (-ob - (2.0 * h).sqrt() * ob / om).exp();
        let mut s = Self {
            shape_gamma,
            n_s: cosmo.n_s(),
            normalisation: Normalisation::to(cosmo.sigma8()),
        };
        s.normalise()?;
        Ok(s)
    }
    /// The same spectrum with all integrals stopping at `k_max` (h/Mpc), re-normalised to σ8.
    pub fn with_k_max(self, k_max: f64) -> Result<Self> {
        self.cut_at(k_max)
    }
    /// Sugiyama's shape parameter Γ (h/Mpc).
    #[doc(alias = "Gamma")]
    pub fn shape_parameter(&self) -> f64 {
        self.shape_gamma
    }
}

impl AnalyticShape for Bbks {
    fn shape(&self, k: f64) -> f64 {
        let q = k / self.shape_gamma;
        let t = (1.0 + 2.34 * q).ln() / (2.34 * q)
            * (1.0 + 3.89 * q + (16.1 * q).powi(2) + (5.46 * q).powi(3) + (6.71 * q).powi(4))
                .powf(-0.25);
        k.powf(self.n_s) * t * t
    }
    fn normalisation(&self) -> &Normalisation {
        &self.normalisation
    }
    fn normalisation_mut(&mut self) -> &mut Normalisation {
        &mut self.normalisation
    }
}

/// Appends 8-point panels covering [ln lo, ln hi] in ln k with width ≤ `max_ln` and window
/// phase k·`radius` ≤ `phase` per panel (`radius` = 0: no phase limit), ending at every
/// breakpoint (sorted ln k); nodes are ln k.
pub(crate) fn ln_k_panels(
    (lo, hi): (f64, f64),
    (max_ln, phase): (f64, f64),
    radius: f64,
    breakpoints: &[f64],
    nodes: &mut Vec<f64>,
    weights: &mut Vec<f64>,
) {
    let mut a = lo.ln();
    let end = hi.ln();
    let mut next = breakpoints.partition_point(|&b| b <= a);
    while a < end {
        let k = a.exp();
        let step = if radius > 0.0 {
            max_ln.min(phase / (k * radius))
        } else {
            max_ln
        };
        let mut b = (a + step).min(end);
        if next < breakpoints.len() && breakpoints[next] < b {
            b = breakpoints[next];
            next += 1;
        }
        push_panel(a, b, nodes, weights);
        a = b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Halving both panel limits and doubling the kR cut changes σ8² by less than this: the
    /// normalisation quadrature has converged well below the 1e-6 the issue asks for.
    const SIGMA8_QUADRATURE_TOL: f64 = 1e-9;

    #[test]
    fn sigma8_quadrature_converged() {
        let c = Cosmology::wmap7();
        let b = Bbks::new(&c).unwrap();
        let (lo, hi) = b.integration_limits();
        let coarse = top_hat_variance(&|k| b.power(k), (lo, hi), SIGMA8_RADIUS, &[]);
        let fine = top_hat_variance_with(
            &|k| b.power(k),
            (lo, hi),
            SIGMA8_RADIUS,
            (LN_K_PANEL / 2.0, PHASE_PANEL / 2.0, 2.0 * TOP_HAT_CUT),
            &[],
        );
        assert!(
            (coarse / fine - 1.0).abs() < SIGMA8_QUADRATURE_TOL,
            "{coarse} vs {fine}"
        );
        assert!((fine.sqrt() - c.sigma8()).abs() < 1e-6);
    }
}
