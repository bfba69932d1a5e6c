//! A fitting formula for Δ_c of self-consistent realistic halos (issue 19), in the spirit of
//! Bryan & Norman's for the top-hat, for codes that cannot call deltac.
//!
//! ln Δ_c = Σ a_ijkl (ln ν)^i Ω_m(z)^j s^k t^l over i + j + k + l ≤ [`FIT_DEGREE`], with the
//! peak height ν = δ_c/σ(M, z) (top-hat σ, δ_c = 1.68647 as Colossus), Ω_m(z), the slope
//! s = −dlnσ/dlnM at M and t = (n_s − 0.96)/0.04: the spectral index shapes the peak beyond
//! what s says (without t the held-out residuals are 4× larger). Fitted by least squares (`crates/deltac/examples/fit_realistic.rs`,
//! nalgebra's SVD) to `data/realistic_delta_c_grid.csv`: halos of [`crate::HaloRequest::new`]
//! (diemer19, M_f/M = 10⁻⁵, Eisenstein & Hu, exact growth) that virialize inside their
//! turn-around radius, in 16 flat ΛCDM cosmologies with Ω_m ∈ [0.2, 0.4], σ8 ∈ [0.7, 0.9],
//! n_s ∈ [0.92, 1.0], h ∈ [0.6, 0.8], M = 10⁹–10¹⁵ M_⊙/h, z = 0–6; 6 more cosmologies are
//! held out. The accuracy reached is in docs/library.md ("A fitting formula").

use cosmo::Cosmology;
use peaks::PowerSpectrum;

use crate::error::{Error, Step};

/// The largest total power i + j + k + l of the fit's terms.
pub const FIT_DEGREE: usize = 4;
/// The number of terms: the (i, j, k, l) with i + j + k + l ≤ [`FIT_DEGREE`].
pub const FIT_TERMS: usize = 70;

/// The coefficients a_ijk, in the order of [`fit_terms`] (made by
/// `cargo run --release -p deltac --example fit_realistic`).
pub const FIT_COEFFICIENTS: [f64; FIT_TERMS] = [
    2.695177723807046e-1,
    -1.6017406212063895e-1,
    8.071741888228226e-3,
    -1.2859177215387486e-3,
    1.5306682785478478e-3,
    1.0099370286497265e1,
    1.37219914117596e0,
    -2.5957597971857135e-2,
    1.532430857276294e-2,
    -8.110430249950666e1,
    -4.393602793026279e0,
    -5.263611672479207e-2,
    2.2868594104495207e2,
    3.9083317276830885e0,
    -2.2548761107530657e2,
    8.697372737298648e0,
    3.8608658703664966e-1,
    -1.124994056734789e-2,
    5.995362030288299e-4,
    -4.298349851065784e1,
    -2.5212115630366276e0,
    2.3428252110790845e-2,
    1.4595388793346024e2,
    4.171330246570794e0,
    -1.8001412822840186e2,
    -1.0222103993563646e1,
    -3.1114098885092073e-1,
    2.6682985559970205e-3,
    3.77492856465498e1,
    1.0540768591931544e0,
    -6.016641225956804e1,
    6.024401050727504e0,
    8.038290403404316e-2,
    -1.080153602681858e1,
    -1.4045926208055883e0,
    3.4680962094653256e-1,
    -1.0167908867793175e-1,
    -6.539072352101149e-4,
    -6.238760063764189e-4,
    2.539871260308812e1,
    8.817949101233988e-1,
    1.5406338524926042e-2,
    -6.1985587946140924e1,
    -1.300624492537672e0,
    8.169407673755987e1,
    1.7751487129315118e0,
    1.867837679502875e-1,
    -1.0019880128947414e-4,
    -2.127108505814635e1,
    -6.98324177313181e-1,
    3.880929586519397e1,
    -1.6092505252334217e0,
    -7.624330809529828e-2,
    7.81796924907159e0,
    4.8938797493347436e-1,
    -1.4956767831060258e0,
    -4.075427784417229e-2,
    -5.467190563691212e-4,
    2.4141112686842625e-1,
    9.679406276874292e-2,
    -8.125405776609384e0,
    9.592705802054111e-1,
    3.036493543529462e-2,
    -2.2242785871001387e0,
    -3.6002297657222465e-1,
    4.6097285920773556e-2,
    -2.1682628722571535e-3,
    9.49359929196919e-1,
    2.3436728245303975e-2,
    -4.1522513616961194e-2,
];

/// The ranges the fit was made over: the training cosmologies' parameters, and ν, Ω_m(z), s
/// of the training halos inside R_ta.
pub const FIT_RANGES: FitRanges = FitRanges {
    omega_m: (0.2, 0.4),
    sigma8: (0.7, 0.9),
    n_s: (0.92, 1.0),
    h: (0.6, 0.8),
    nu: (1.1463, 12.1425),
    omega_m_z: (0.2062, 0.9955),
    slope: (0.0852, 0.2847),
};

/// The ranges of a fit's inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitRanges {
    /// Ω_m (flat ΛCDM).
    pub omega_m: (f64, f64),
    /// σ8.
    pub sigma8: (f64, f64),
    /// n_s.
    pub n_s: (f64, f64),
    /// h.
    pub h: (f64, f64),
    /// The peak height ν.
    pub nu: (f64, f64),
    /// Ω_m(z).
    pub omega_m_z: (f64, f64),
    /// s = −dlnσ/dlnM.
    pub slope: (f64, f64),
}

/// A fitted Δ_c with the inputs that lie outside the fit's ranges (empty inside them).
#[derive(Debug, Clone, PartialEq)]
pub struct FittedDeltaC {
    /// Δ_c over ρ_c(z).
    pub delta_c: f64,
    /// One line per input outside [`FIT_RANGES`]: the value is an extrapolation.
    pub warnings: Vec<String>,
}

/// The fit's terms (ln ν)^i Ω_m(z)^j s^k t^l, t = (n_s − 0.96)/0.04, for
/// i + j + k + l ≤ [`FIT_DEGREE`], i slowest, l fastest.
pub fn fit_terms(nu: f64, omega_m_z: f64, slope: f64, n_s: f64) -> [f64; FIT_TERMS] {
    let v = [nu.ln(), omega_m_z, slope, (n_s - 0.96) / 0.04];
    let mut terms = [0.0; FIT_TERMS];
    let mut n = 0;
    for i in 0..=FIT_DEGREE {
        for j in 0..=FIT_DEGREE - i {
            for k in 0..=FIT_DEGREE - i - j {
                for l in 0..=FIT_DEGREE - i - j - k {
                    terms[n] = [i, j, k, l]
                        .iter()
                        .zip(&v)
                        .map(|(&p, x)| x.powi(p as i32))
                        .product();
                    n += 1;
                }
            }
        }
    }
    terms
}

/// Δ_c of the fit at (ν, Ω_m(z), s, n_s), warning where an input is outside the fitted
/// ranges.
pub fn fitted_delta_c(nu: f64, omega_m_z: f64, slope: f64, n_s: f64) -> FittedDeltaC {
    let terms = fit_terms(nu, omega_m_z, slope, n_s);
    let ln: f64 = terms
        .iter()
        .zip(&FIT_COEFFICIENTS)
        .map(|(t, a)| t * a)
        .sum();
    let r = FIT_RANGES;
    let warnings = [
        ("ν", nu, r.nu),
        ("Ω_m(z)", omega_m_z, r.omega_m_z),
        ("s", slope, r.slope),
        ("n_s", n_s, r.n_s),
    ]
    .into_iter()
    .filter_map(|(name, v, range)| outside(name, v, range))
    .collect();
    FittedDeltaC {
        delta_c: ln.exp(),
        warnings,
    }
}

/// The fit for a halo of mass M (M_⊙/h) at z in `cosmology` (ν and s from its Eisenstein &
/// Hu spectrum), with a warning for every input outside the fit's ranges, the cosmology's
/// included.
///
/// # Errors
/// When σ(M) cannot be computed (M outside the spectrum's range) or z is not valid.
pub fn realistic_delta_c_fit(
    cosmology: &Cosmology,
    mass_msun_h: f64,
    z: f64,
) -> Result<FittedDeltaC, Error> {
    let step = format!(
        "fitted Δ_c (mass_msun_h = {}, z = {})",
        numerics::Shortest(mass_msun_h),
        numerics::Shortest(z)
    );
    let spectrum = peaks::EisensteinHu::new(cosmology, peaks::EhForm::Wiggles)
        .map_err(Step::at(step.clone()))?;
    let nu = peak_height(&spectrum, cosmology, mass_msun_h, z).map_err(Step::at(step.clone()))?;
    let slope = sigma_slope(&spectrum, cosmology, mass_msun_h).map_err(Step::at(step))?;
    let p = cosmology.params();
    let mut fitted = fitted_delta_c(nu, cosmology.omega_m_at(z), slope, p.n_s);
    let r = FIT_RANGES;
    if (p.omega_m + p.omega_lambda - 1.0).abs() > cosmo::FLAT_TOLERANCE {
        fitted
            .warnings
            .push("the cosmology is not flat: the fit is for flat ΛCDM".to_string());
    }
    for (name, v, range) in [
        ("Ω_m", p.omega_m, r.omega_m),
        ("σ8", p.sigma8, r.sigma8),
        ("h", p.h, r.h),
    ] {
        fitted.warnings.extend(outside(name, v, range));
    }
    Ok(fitted)
}

/// The peak height ν = δ_c/σ(M, z): top-hat σ(M) of `spectrum` (normalised today) grown to z
/// with the exact growth, δ_c = [`virial::DELTA_COLLAPSE`].
///
/// # Errors
/// When σ(M) or the growth factor cannot be computed.
pub fn peak_height(
    spectrum: &dyn PowerSpectrum,
    cosmology: &Cosmology,
    mass_msun_h: f64,
    z: f64,
) -> Result<f64, crate::PhysicsError> {
    let growth = cosmology.growth(1.0 / (1.0 + z))? / cosmology.growth(1.0)?;
    let sigma = peaks::sigma_top_hat_mass(spectrum, cosmology, mass_msun_h)? * growth;
    Ok(virial::DELTA_COLLAPSE / sigma)
}

/// s = −dlnσ/dlnM at M, by a central difference over M·(1 ± 1 %) (its error, s''' · 10⁻⁴/6,
/// is ~10⁻⁶ of s for these spectra).
///
/// # Errors
/// When σ(M) cannot be computed there.
pub fn sigma_slope(
    spectrum: &dyn PowerSpectrum,
    cosmology: &Cosmology,
    mass_msun_h: f64,
) -> Result<f64, peaks::PeaksError> {
    let h = 1.01_f64;
    let up = peaks::sigma_top_hat_mass(spectrum, cosmology, mass_msun_h * h)?;
    let down = peaks::sigma_top_hat_mass(spectrum, cosmology, mass_msun_h / h)?;
    Ok(-(up / down).ln() / (2.0 * h.ln()))
}

/// "name = v outside [lo, hi] fitted: extrapolated" where v is outside, else nothing.
fn outside(name: &str, v: f64, (lo, hi): (f64, f64)) -> Option<String> {
    (!(lo..=hi).contains(&v)).then(|| {
        format!(
            "{name} = {} is outside the fitted {}–{}: the fit is extrapolated",
            numerics::Shortest(v),
            numerics::Shortest(lo),
            numerics::Shortest(hi)
        )
    })
}
