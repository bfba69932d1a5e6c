//! The ν solve (App. B): given a collapse redshift z_c, a halo mass M and a smoothing mass
//! M_f, find the peak height ν whose volume-averaged profile (eq:dens_profile_real) at the
//! halo's Lagrangian radius R_i,co, divided by the growth D(0), equals the collapse seed
//! δ̄_i(R_i)/a_i(z_c).
//!
//! Each of the paper's choices is a named option whose default is the paper's: the seed from
//! eq:fitting_di_ai ([`SeedChoice::Fit`]), D(0) from the Carroll–Press–Turner fit
//! ([`GrowthChoice::CarrollPressTurner`]), and M = (4π/3) ρ̄_m R³ without the (1 + δ̄_i)
//! factor ([`LagrangianRadius::Unperturbed`]; it → 1 as a_i → 0).
//!
//! With I₀, I₂ the window integrals at R_i (ν-independent), the equation is
//! ν I₀ + θ(γν, γ) [r_*² I₂/(3γ) − γ I₀]/(1−γ²) = σ_0 D(0) δ̄_i(R_i)/a_i, solved by Brent's method.

use crate::curvature::{GAMMA_NU_RANGE, theta};
use crate::error::{PeaksError, Result, check};
use crate::mass::{top_hat_mass, top_hat_radius};
use crate::moments::{SmoothedMoments, SpectralMoments};
use crate::profile::{PeakProfile, ProfileKernel};
use crate::spectrum::PowerSpectrum;
use cosmo::Cosmology;
use std::sync::Arc;

/// Relative tolerance on the seed residual of the ν solve.
const NU_RESIDUAL_TOL: f64 = 1e-14;
/// Maximum Brent iterations.
const NU_MAX_ITER: usize = 200;

/// Which collapse seed δ̄_i(R_i)/a_i(z_c).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum SeedChoice {
    /// The exact seed, 2𝓘(0, X_ta, d) = H₀t(a_c) (eq:collapse_time, eq:friedmann): the
    /// default everywhere (library, run files, Python).
    #[default]
    Exact,
    /// eq:fitting_di_ai (flat cosmologies only) — the paper's stated choice in App. B
    /// ([`SolveOptions::paper`]).
    Fit,
}

impl SeedChoice {
    /// The seed for collapse at z_c. Errors: the cosmology's (e.g. the fit in a curved universe).
    pub fn seed(self, cosmo: &Cosmology, z_c: f64) -> Result<f64> {
        Ok(match self {
            SeedChoice::Fit => cosmo::seed_fit(cosmo, z_c)?,
            SeedChoice::Exact => cosmo::seed_exact(cosmo, z_c)?,
        })
    }
}

/// Which linear growth factor D(z) (normalised D → a at early times).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum GrowthChoice {
    /// Carroll, Press & Turner 1992 fit, as printed in App. B — the paper's choice.
    #[default]
    CarrollPressTurner,
    /// The exact growing mode (Heath integral).
    Exact,
}

impl GrowthChoice {
    /// D(z). Errors: the cosmology's (z not reached, …).
    pub fn growth(self, cosmo: &Cosmology, z: f64) -> Result<f64> {
        Ok(match self {
            GrowthChoice::CarrollPressTurner => cosmo.growth_cpt(z),
            GrowthChoice::Exact => cosmo.growth(1.0 / (1.0 + z))?,
        })
    }
}

/// How the halo mass sets its Lagrangian radius R_i,co.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum LagrangianRadius {
    /// M = (4π/3) ρ̄_m R³ — the paper's "≅ 1.16e12 Ω_m R³" (the (1 + δ̄_i) factor → 1 as a_i → 0).
    #[default]
    Unperturbed,
    /// M = (4π/3) ρ̄_m R³ (1 + δ̄_i(R_i)) with δ̄_i = seed · a_i at the given a_i.
    WithOverdensity {
        /// Initial scale factor a_i.
        initial_scale_factor: f64,
    },
}

/// The options of the ν solve. `Default` takes the exact seed; [`SolveOptions::paper`] is
/// the paper's prescription (App. B: the fitted seed).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolveOptions {
    /// Which seed.
    pub seed: SeedChoice,
    /// Which growth factor for D(0) (and for ν_th).
    pub growth: GrowthChoice,
    /// How M sets R_i,co.
    pub lagrangian: LagrangianRadius,
}

impl SolveOptions {
    /// The paper's prescription (App. B): the fitted seed eq:fitting_di_ai, the
    /// Carroll–Press–Turner growth factor and the unperturbed Lagrangian radius.
    pub fn paper() -> SolveOptions {
        SolveOptions {
            seed: SeedChoice::Fit,
            ..SolveOptions::default()
        }
    }
}

/// What to solve for: collapse redshift, halo mass and smoothing mass (M_⊙/h).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakRequest {
    /// Collapse redshift z_c.
    pub z_c: f64,
    /// Halo mass M (M_⊙/h).
    pub mass_msun_h: f64,
    /// Smoothing mass M_f (M_⊙/h).
    pub smoothing_mass_msun_h: f64,
}

impl PeakRequest {
    /// A request with M_f = `ratio` · M.
    pub fn with_ratio(z_c: f64, mass_msun_h: f64, ratio: f64) -> Self {
        Self {
            z_c,
            mass_msun_h,
            smoothing_mass_msun_h: ratio * mass_msun_h,
        }
    }
}

/// The solved peak: ν, θ, the inputs that fixed them, and the normalised profile.
#[derive(Debug, Clone)]
pub struct PeakSolution {
    /// The request.
    pub request: PeakRequest,
    /// Target seed δ̄_i(R_i)/a_i.
    pub seed: f64,
    /// D(0) used (normalised D → a).
    pub growth_today: f64,
    /// Lagrangian radius R_i,co (Mpc/h).
    pub lagrangian_radius: f64,
    /// Peak height ν.
    pub nu: f64,
    /// θ(γν, γ).
    pub theta: f64,
    /// The profile δ̄_i(x)/δ̄_i(R_i).
    pub profile: PeakProfile,
}

impl PeakSolution {
    /// δ̄_i(R_i)/a_i recomputed from the profile's own k-sum: S(R_i)/(σ_0 D(0)).
    pub fn implied_seed(&self) -> f64 {
        self.profile.edge_overdensity() / self.growth_today
    }
    /// The smoothed moments at M_f.
    pub fn moments(&self) -> &SmoothedMoments {
        self.profile.moments()
    }
}

/// Solves ν for many (z_c, M, M_f) with one spectrum (its moment grid is built once).
#[derive(Debug, Clone)]
pub struct PeakSolver {
    cosmo: Cosmology,
    spectrum: Arc<dyn PowerSpectrum>,
    moments: SpectralMoments,
    options: SolveOptions,
}

impl PeakSolver {
    /// A solver for `cosmo` and `spectrum` with `options`.
    pub fn new(cosmo: Cosmology, spectrum: Arc<dyn PowerSpectrum>, options: SolveOptions) -> Self {
        let moments = SpectralMoments::new(spectrum.as_ref());
        Self {
            cosmo,
            spectrum,
            moments,
            options,
        }
    }

    /// The options in use.
    pub fn options(&self) -> SolveOptions {
        self.options
    }
    /// The moment grid.
    pub fn moments(&self) -> &SpectralMoments {
        &self.moments
    }
    /// The spectrum.
    pub fn spectrum(&self) -> &dyn PowerSpectrum {
        self.spectrum.as_ref()
    }

    /// R_i,co (Mpc/h) for mass M (M_⊙/h) and seed, per [`LagrangianRadius`].
    pub fn lagrangian_radius(&self, mass_msun_h: f64, seed: f64) -> Result<f64> {
        let r = top_hat_radius(&self.cosmo, mass_msun_h)?;
        let r = match self.options.lagrangian {
            LagrangianRadius::Unperturbed => r,
            LagrangianRadius::WithOverdensity {
                initial_scale_factor,
            } => {
                let a_i = check(
                    "initial_scale_factor",
                    initial_scale_factor,
                    "0 < a_i and seed*a_i small (< 1)",
                    |a| a > 0.0 && seed * a < 1.0,
                )?;
                r / (1.0 + seed * a_i).cbrt()
            }
        };
        let (min, max) = self.spectrum.radius_range();
        if !(r >= min && r <= max) {
            return Err(PeaksError::MassOutOfRange {
                what: "halo mass M",
                mass: mass_msun_h,
                min: top_hat_mass(&self.cosmo, min),
                max: top_hat_mass(&self.cosmo, max),
            });
        }
        Ok(r)
    }

    /// Solves for ν and builds the profile. Errors: invalid or out-of-range masses, the
    /// seed's errors, or no ν in [−10/γ, 1e4/γ] reproducing the seed.
    pub fn solve(&self, request: &PeakRequest) -> Result<PeakSolution> {
        let seed = self.options.seed.seed(&self.cosmo, request.z_c)?;
        let growth_today = self.options.growth.growth(&self.cosmo, 0.0)?;
        let moments = self
            .moments
            .smoothed_mass(&self.cosmo, request.smoothing_mass_msun_h)?;
        let r_i = self.lagrangian_radius(request.mass_msun_h, seed)?;
        let kernel = ProfileKernel::new(self.spectrum.as_ref(), moments.smoothing_radius, r_i);
        let (i0, i2) = kernel.window_integrals(r_i);
        let g = moments.gamma;
        let c = (moments.r_star * moments.r_star * i2 / (3.0 * g) - g * i0) / (1.0 - g * g);
        let target = moments.sigma0 * growth_today * seed;
        let residual = |nu: f64| -> f64 {
            match theta(g * nu, g) {
                Ok(th) => (nu * i0 + th * c) / target - 1.0,
                Err(_) => f64::NAN,
            }
        };
        let (lo, hi) = bracket(&residual, g, seed)?;
        let nu = brent(&residual, lo, hi)?;
        let th = theta(g * nu, g)?;
        let profile = PeakProfile::from_kernel(&kernel, &moments, r_i, nu, th)?;
        Ok(PeakSolution {
            request: *request,
            seed,
            growth_today,
            lagrangian_radius: r_i,
            nu,
            theta: th,
            profile,
        })
    }
}

/// Finds [lo, hi] with residual(lo) < 0 < residual(hi), expanding from ν = 0 by doubling.
fn bracket(residual: &dyn Fn(f64) -> f64, gamma: f64, seed: f64) -> Result<(f64, f64)> {
    let nu_min = GAMMA_NU_RANGE.0 / gamma;
    let nu_max = GAMMA_NU_RANGE.1 / gamma;
    let fail = |lo: f64, hi: f64| PeaksError::NoPeakHeight {
        seed,
        nu_lo: lo,
        nu_hi: hi,
        residual_lo: residual(lo),
        residual_hi: residual(hi),
    };
    let f0 = residual(0.0);
    if !f0.is_finite() {
        return Err(fail(0.0, 0.0));
    }
    if f0 < 0.0 {
        let (mut lo, mut hi) = (0.0, 1.0);
        while residual(hi) < 0.0 {
            lo = hi;
            hi = (2.0 * hi).min(nu_max);
            if lo >= nu_max {
                return Err(fail(0.0, nu_max));
            }
        }
        Ok((lo, hi))
    } else {
        let (mut lo, mut hi) = (-1.0f64.max(nu_min), 0.0);
        while residual(lo) > 0.0 {
            hi = lo;
            lo = (2.0 * lo).max(nu_min);
            if hi <= nu_min {
                return Err(fail(nu_min, 0.0));
            }
        }
        Ok((lo, hi))
    }
}

/// Brent's method (inverse quadratic interpolation safeguarded by bisection) on a bracket.
///
/// Written here rather than `roots::find_root_brent` because that one re-evaluates f at both
/// bracket ends every iteration (each evaluation is a θ integral), doubling the cost.
fn brent(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64) -> Result<f64> {
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (f(a), f(b));
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..NU_MAX_ITER {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 1e-300;
        let m = 0.5 * (c - b);
        if fb.abs() <= NU_RESIDUAL_TOL || m.abs() <= tol {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            break;
        }
    }
    Err(PeaksError::NoConvergence {
        what: "nu solve (Brent)",
        detail: format!("bracket [{lo}, {hi}], last nu = {b}, residual = {fb}"),
    })
}
