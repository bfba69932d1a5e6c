//! Eisenstein & Hu (1998, ApJ 496, 605) transfer-function fits: the full form with baryon
//! acoustic oscillations (their eqs. 2–24) and the no-wiggle form (eqs. 26–31). The embedded
//! default spectrum of the crate: it needs no file.
//!
//! P(k) = A kⁿˢ T²(k), normalised to the cosmology's σ8; k in h/Mpc outside, Mpc⁻¹ inside
//! the fit formulas (as in the paper).

use crate::error::Result;
use crate::spectrum::{AnalyticShape, Normalisation};
use cosmo::Cosmology;
use std::f64::consts::E;

/// CMB temperature (K) used by the fits: the value of the shipped CAMB table (TCMB = 2.726).
pub const T_CMB_KELVIN: f64 = 2.726;

/// Which Eisenstein & Hu fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EhForm {
    /// Full fit with baryon acoustic oscillations (EH98 eq. 16).
    #[default]
    Wiggles,
    /// Zero-oscillation ("no-wiggle") shape fit (EH98 eqs. 29–31).
    NoWiggle,
}

/// The Eisenstein & Hu 1998 linear matter power spectrum, normalised to σ8.
#[doc(alias = "EH98")]
#[derive(Debug, Clone, PartialEq)]
pub struct EisensteinHu {
    form: EhForm,
    h: f64,
    n_s: f64,
    normalisation: Normalisation,
    // full-fit constants (Mpc⁻¹, Mpc)
    f_b: f64,
    f_c: f64,
    k_eq: f64,
    s: f64,
    k_silk: f64,
    alpha_c: f64,
    beta_c: f64,
    alpha_b: f64,
    beta_b: f64,
    beta_node: f64,
    // no-wiggle constants
    omega_m_h: f64,
    alpha_gamma: f64,
    s_nw: f64,
    theta27: f64,
}

impl EisensteinHu {
    /// The fit `form` for `cosmo` (Ω_m, Ω_b, h, n_s, σ8; T_CMB = [`T_CMB_KELVIN`]),
    /// normalised to `cosmo.sigma8()` over [`ANALYTIC_K_RANGE`].
    pub fn new(cosmo: &Cosmology, form: EhForm) -> Result<Self> {
        let h = cosmo.h();
        let om = cosmo.omega_m();
        let ob = cosmo.omega_b();
        let theta = T_CMB_KELVIN / 2.7;
        let w_m = om * h * h;
        let w_b = ob * h * h;
        let f_b = ob / om;
        let f_c = (om - ob) / om;
        let t4 = theta.powi(4);
        // eq. 2, 3
        let z_eq = 2.50e4 * w_m / t4;
        let k_eq = 7.46e-2 * w_m / (theta * theta);
        // eq. 4
        let b1 = 0.313 * w_m.powf(-0.419) * (1.0 + 0.607 * w_m.powf(0.674));
        let b2 = 0.238 * w_m.powf(0.223);
        let z_d =
            1291.0 * w_m.powf(0.251) / (1.0 + 0.659 * w_m.powf(0.828)) * (1.0 + b1 * w_b.powf(b2));
        // eq. 5
        let r_of = |z: f64| 31.5 * w_b / t4 / (z / 1e3);
        let r_d = r_of(z_d);
        let r_eq = r_of(z_eq);
        // eq. 6: sound horizon (Mpc), s = 2/(3k_eq)·√(6/R_eq)·ln[(√(1+R_d) + √(R_d+R_eq))/(1+√R_eq)],
        // written as a ln1p of small differences so that it has its limit
        // 2√6/(3k_eq)·(√(1 + z_eq/z_d) − 1) as Ω_b → 0 (R ∝ ω_b) instead of 0·∞.
        let s = if r_eq > 0.0 {
            let (u, v, w) = (r_eq.sqrt(), (r_d + r_eq).sqrt(), (1.0 + r_d).sqrt());
            let log = ((r_d / (w + 1.0) + r_d / (v + u)) / (1.0 + u)).ln_1p();
            2.0 / (3.0 * k_eq) * 6f64.sqrt() * log / u
        } else {
            2.0 / (3.0 * k_eq) * 6f64.sqrt() * ((1.0 + z_eq / z_d).sqrt() - 1.0)
        };
        // eq. 7
        let k_silk = 1.6 * w_b.powf(0.52) * w_m.powf(0.73) * (1.0 + (10.4 * w_m).powf(-0.95));
        // eq. 11
        let a1 = (46.9 * w_m).powf(0.670) * (1.0 + (32.1 * w_m).powf(-0.532));
        let a2 = (12.0 * w_m).powf(0.424) * (1.0 + (45.0 * w_m).powf(-0.582));
        let alpha_c = a1.powf(-f_b) * a2.powf(-f_b.powi(3));
        // eq. 12
        let bb1 = 0.944 / (1.0 + (458.0 * w_m).powf(-0.708));
        let bb2 = (0.395 * w_m).powf(-0.0266);
        let beta_c = 1.0 / (1.0 + bb1 * (f_c.powf(bb2) - 1.0));
        // eq. 14, 15
        let y = (1.0 + z_eq) / (1.0 + z_d);
        let sq = (1.0 + y).sqrt();
        let g = y * (-6.0 * sq + (2.0 + 3.0 * y) * ((sq + 1.0) / (sq - 1.0)).ln());
        let alpha_b = 2.07 * k_eq * s * (1.0 + r_d).powf(-0.75) * g;
        // eq. 23, 24
        let beta_node = 8.41 * w_m.powf(0.435);
        let beta_b = 0.5 + f_b + (3.0 - 2.0 * f_b) * ((17.2 * w_m).powi(2) + 1.0).sqrt();
        // eq. 26, 31
        let s_nw = 44.5 * (9.83 / w_m).ln() / (1.0 + 10.0 * w_b.powf(0.75)).sqrt();
        let alpha_gamma =
            1.0 - 0.328 * (431.0 * w_m).ln() * f_b + 0.38 * (22.3 * w_m).ln() * f_b * f_b;
        let mut eh = Self {
            form,
            h,
            n_s: cosmo.n_s(),
            normalisation: Normalisation::to(cosmo.sigma8()),
            f_b,
            f_c,
            k_eq,
            s,
            k_silk,
            alpha_c,
            beta_c,
            alpha_b,
            beta_b,
            beta_node,
            omega_m_h: om * h,
            alpha_gamma,
            s_nw,
            theta27: theta,
        };
        eh.normalise()?;
        Ok(eh)
    }

    /// The same spectrum with all integrals stopping at `k_max` (h/Mpc), re-normalised to σ8.
    pub fn with_k_max(self, k_max: f64) -> Result<Self> {
        self.cut_at(k_max)
    }

    /// Which fit this is.
    pub fn form(&self) -> EhForm {
        self.form
    }

    /// The sound horizon s (Mpc) of EH98 eq. 6.
    pub fn sound_horizon_mpc(&self) -> f64 {
        self.s
    }

    /// The transfer function T(k), k in h/Mpc (T → 1 as k → 0).
    pub fn transfer(&self, k_h: f64) -> f64 {
        match self.form {
            EhForm::Wiggles => self.transfer_full(k_h * self.h),
            EhForm::NoWiggle => self.transfer_no_wiggle(k_h),
        }
    }

    /// EH98 eq. 19–20: T̃₀(k, α_c, β_c).
    fn t0_tilde(&self, q: f64, alpha: f64, beta: f64) -> f64 {
        let l = (E + 1.8 * beta * q).ln();
        let c = 14.2 / alpha + 386.0 / (1.0 + 69.9 * q.powf(1.08));
        l / (l + c * q * q)
    }

    /// Full fit, k in Mpc⁻¹ (EH98 eq. 16–22).
    fn transfer_full(&self, k: f64) -> f64 {
        let q = k / (13.41 * self.k_eq); // eq. 10
        let ks = k * self.s;
        let f = 1.0 / (1.0 + (ks / 5.4).powi(4)); // eq. 18
        let t_c = f * self.t0_tilde(q, 1.0, self.beta_c)
            + (1.0 - f) * self.t0_tilde(q, self.alpha_c, self.beta_c); // eq. 17
        let s_tilde = self.s / (1.0 + (self.beta_node / ks).powi(3)).cbrt(); // eq. 22
        let x = k * s_tilde;
        let j0 = if x.abs() < 1e-4 {
            1.0 - x * x / 6.0
        } else {
            x.sin() / x
        };
        let t_b = (self.t0_tilde(q, 1.0, 1.0) / (1.0 + (ks / 5.2).powi(2))
            + self.alpha_b / (1.0 + (self.beta_b / ks).powi(3))
                * (-(k / self.k_silk).powf(1.4)).exp())
            * j0; // eq. 21
        self.f_b * t_b + self.f_c * t_c // eq. 16
    }

    /// No-wiggle fit, k in h/Mpc (EH98 eq. 28–31; Γ_eff in h/Mpc).
    fn transfer_no_wiggle(&self, k_h: f64) -> f64 {
        let k = k_h * self.h; // Mpc⁻¹ for the k s term
        let gamma_eff = self.omega_m_h
            * (self.alpha_gamma
                + (1.0 - self.alpha_gamma) / (1.0 + (0.43 * k * self.s_nw).powi(4)));
        let q = k_h * self.theta27 * self.theta27 / gamma_eff;
        let l0 = (2.0 * E + 1.8 * q).ln();
        let c0 = 14.2 + 731.0 / (1.0 + 62.5 * q);
        l0 / (l0 + c0 * q * q)
    }
}

impl AnalyticShape for EisensteinHu {
    fn shape(&self, k_h: f64) -> f64 {
        let t = self.transfer(k_h);
        k_h.powf(self.n_s) * t * t
    }

    fn normalisation(&self) -> &Normalisation {
        &self.normalisation
    }
    fn normalisation_mut(&mut self) -> &mut Normalisation {
        &mut self.normalisation
    }
}
