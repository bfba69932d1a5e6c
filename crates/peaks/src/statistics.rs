//! Peak-number statistics (App. B, after BBKS): the differential peak density N_pk(ν)
//! (eq:n_pk), the BBKS total peak density, the collapse threshold ν_th, and the peak-number
//! weighted ν̄, θ̄, σ_ν, σ_θ (eq:nu_theta_var).

use crate::curvature::{GAMMA_NU_RANGE, g_function, log_g_and_theta};
use crate::error::{PeaksError, Result, check};
use crate::moments::SmoothedMoments;
use crate::quad::gauss_legendre;
use crate::solve::GrowthChoice;
use cosmo::Cosmology;
use std::f64::consts::PI;

/// ν-integrals run from ν_th to max(ν_th, 0) + this (the weight e^{−ν²/2} is < e^{−98} there).
const NU_SPAN: f64 = 14.0;
/// Panel width in ν for the averages (checked by halving in the tests).
const NU_PANEL: f64 = 0.25;

/// N_pk(ν) = e^{−ν²/2} G(γ, γν) / ((2π)² r_*³) (eq:n_pk): comoving peaks per (Mpc/h)³ per
/// unit ν. Errors: γν outside [`GAMMA_NU_RANGE`].
#[doc(alias = "N_pk")]
pub fn peak_number_density(moments: &SmoothedMoments, nu: f64) -> Result<f64> {
    let g = g_function(moments.gamma, moments.gamma * nu)?;
    Ok((-nu * nu / 2.0).exp() * g / ((2.0 * PI).powi(2) * moments.r_star.powi(3)))
}

/// BBKS eq. 4.11b: total peak density n_pk = (29 − 6√6)/(5^{3/2}·2·(2π)²) r_*⁻³ ≈ 0.016 r_*⁻³.
pub fn total_peak_density(r_star: f64) -> f64 {
    (29.0 - 6.0 * 6f64.sqrt()) / (5f64.powf(1.5) * 2.0 * (2.0 * PI).powi(2) * r_star.powi(3))
}

/// δ̄_lin(z = 0 | z_c) = D(0)/D(z_c) · δ_c(z_c) (App. B), with D from `growth` and the exact
/// linear collapse threshold δ_c(z_c) of the cosmology ([`cosmo::linear_collapse_threshold`],
/// 1.68647 in E-dS). The paper's 1.686 Ω_m(z_c)^{0.0055} is a fit for flat cosmologies only
/// (1.4% off for Ω_m = 0.3, Ω_Λ = 0); the exact value holds for every cosmology.
///
/// Errors: `z_c` not finite or ≤ −1; the cosmology's (no collapse at z_c, …).
pub fn linear_overdensity_today(cosmo: &Cosmology, z_c: f64, growth: GrowthChoice) -> Result<f64> {
    check("z_c", z_c, "finite and > -1", |z| z > -1.0)?;
    let ratio = growth.growth(cosmo, 0.0)? / growth.growth(cosmo, z_c)?;
    Ok(ratio * cosmo::linear_collapse_threshold(cosmo, z_c)?)
}

/// ν_th(z_c) ≈ δ̄_lin(z=0|z_c)/σ_0(R_f) (App. B, BBKS's collapse threshold).
#[doc(alias = "nu_th")]
pub fn threshold_height(
    cosmo: &Cosmology,
    z_c: f64,
    moments: &SmoothedMoments,
    growth: GrowthChoice,
) -> Result<f64> {
    Ok(linear_overdensity_today(cosmo, z_c, growth)? / moments.sigma0)
}

/// Peak-number weighted averages above a threshold (eq:nu_theta_var and the line before).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakAverages {
    /// Threshold ν_th used.
    pub nu_threshold: f64,
    /// ν̄.
    pub nu_mean: f64,
    /// θ̄.
    pub theta_mean: f64,
    /// σ_ν.
    pub nu_sigma: f64,
    /// σ_θ.
    pub theta_sigma: f64,
}

/// ν̄, θ̄, σ_ν, σ_θ over peaks with ν ≥ ν_th, weighted by N_pk(ν) (eq:nu_theta_var).
///
/// Errors: γ ∉ (0,1); ν_th not finite, or γν_th below the lower end of [`GAMMA_NU_RANGE`],
/// or ν_th so large that γ(ν_th + 14) leaves it.
pub fn peak_averages(moments: &SmoothedMoments, nu_threshold: f64) -> Result<PeakAverages> {
    let gamma = check("gamma", moments.gamma, "0 < gamma < 1", |g| {
        g > 0.0 && g < 1.0
    })?;
    let top = nu_threshold.max(0.0) + NU_SPAN;
    check(
        "nu_th",
        nu_threshold,
        "gamma*nu_th and gamma*(nu_th+14) inside [-10, 1e4]",
        |n| gamma * n >= GAMMA_NU_RANGE.0 && gamma * top <= GAMMA_NU_RANGE.1,
    )?;
    let (x, w) = gauss_legendre();
    let panels = ((top - nu_threshold) / NU_PANEL).ceil() as usize;
    let h = (top - nu_threshold) / panels as f64;
    let mut nodes = Vec::with_capacity(panels * x.len());
    for p in 0..panels {
        let mid = nu_threshold + h * (p as f64 + 0.5);
        for (xi, wi) in x.iter().zip(w) {
            let nu = mid + 0.5 * h * xi;
            let (log_g, th) = log_g_and_theta(gamma, gamma * nu);
            nodes.push((nu, 0.5 * h * wi, -nu * nu / 2.0 + log_g, th));
        }
    }
    let log_max = nodes.iter().map(|n| n.2).fold(f64::NEG_INFINITY, f64::max);
    if !log_max.is_finite() {
        return Err(PeaksError::NoConvergence {
            what: "peak averages",
            detail: format!("peak weight underflows for nu_th = {nu_threshold}, gamma = {gamma}"),
        });
    }
    let (mut s0, mut s_nu, mut s_th) = (0.0, 0.0, 0.0);
    for &(nu, wt, lw, th) in &nodes {
        let q = wt * (lw - log_max).exp();
        s0 += q;
        s_nu += q * nu;
        s_th += q * th;
    }
    let nu_mean = s_nu / s0;
    let theta_mean = s_th / s0;
    let (mut v_nu, mut v_th) = (0.0, 0.0);
    for &(nu, wt, lw, th) in &nodes {
        let q = wt * (lw - log_max).exp();
        v_nu += q * (nu - nu_mean).powi(2);
        v_th += q * (th - theta_mean).powi(2);
    }
    Ok(PeakAverages {
        nu_threshold,
        nu_mean,
        theta_mean,
        nu_sigma: (v_nu / s0).sqrt(),
        theta_sigma: (v_th / s0).sqrt(),
    })
}
