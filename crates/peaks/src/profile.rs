//! The BBKS peak profile (eq:dens_profile_real, and the local form eq:gauss_field_density)
//! as a [`profiles::InitialProfile`], normalised to 1 at the halo's Lagrangian radius.
//!
//! With A = (ν − γ²ν − γθ)/(1−γ²) and B = θ r_*²/(3γ(1−γ²)),
//! δ̄(r) ∝ S(r) = (1/2π²)∫ k² P(k) e^{−k²R_f²} W(kr) (A + Bk²) dk, W(y) = 3j₁(y)/y, and the
//! local δ(r) ∝ the same with j₀(kr). At r = 0, W = 1 and δ(0) = νσ_0 exactly.
//!
//! The k-integral is a fixed Gauss–Legendre sum (panels ≤ 0.025 in ln k and ≤ 2 radians of
//! kR_i), precomputed once. `shape`, `depth` and `local_shape` are then cubic-Hermite
//! interpolants (with exact derivatives) on a grid uniform in u = ln(1 + x/x_s),
//! x_s = R_f/R_i, that resolves both the Gaussian core and the outer profile; the direct
//! sums stay available (`*_direct`, for any x ≥ 0).

use crate::curvature::theta;
use crate::error::{PeaksError, Result, check};
use crate::moments::SmoothedMoments;
use crate::special::{quartic_window_moment, top_hat_window, window_set};
use crate::spectrum::{LN_K_PANEL, PowerSpectrum, check_radius, ln_k_panels};
use profiles::InitialProfile;
use std::f64::consts::PI;

/// The kernel stops at k R_f = 9 (Gaussian factor e^{−81}).
const KERNEL_CUT: f64 = 9.0;
/// Largest phase k R_i per 8-point panel of the profile kernel (radians; W and j₀ oscillate
/// once per 2π, so ≥ 3 panels per period — converged to < 1e-12, see the tests).
const KERNEL_PHASE: f64 = 2.0;
/// Target spacing of the interpolation grid in u = ln(1 + x/x_s).
const GRID_DU: f64 = 0.01;
/// Minimum number of grid nodes.
const GRID_MIN_NODES: usize = 65;

/// k-quadrature of the profile integrals for one (R_f, R_i): nodes k_j and the weights
/// c_j = w_j k_j³ P(k_j) e^{−k_j²R_f²}/(2π²) (ln-k measure).
#[derive(Debug, Clone)]
pub(crate) struct ProfileKernel {
    k: Vec<f64>,
    c: Vec<f64>,
}

impl ProfileKernel {
    pub(crate) fn new(
        spectrum: &dyn PowerSpectrum,
        smoothing_radius: f64,
        lagrangian_radius: f64,
    ) -> Self {
        Self::with_resolution(
            spectrum,
            smoothing_radius,
            lagrangian_radius,
            (LN_K_PANEL, KERNEL_PHASE),
        )
    }

    /// As `new` with chosen (ln-k width, phase) panel limits (for convergence checks).
    pub(crate) fn with_resolution(
        spectrum: &dyn PowerSpectrum,
        smoothing_radius: f64,
        lagrangian_radius: f64,
        resolution: (f64, f64),
    ) -> Self {
        let (lo, hi) = spectrum.integration_limits();
        let top = hi.min(KERNEL_CUT / smoothing_radius);
        let mut nodes = Vec::new();
        let mut weights = Vec::new();
        ln_k_panels(
            (lo, top),
            resolution,
            lagrangian_radius,
            spectrum.ln_k_breakpoints(),
            &mut nodes,
            &mut weights,
        );
        let r2 = smoothing_radius * smoothing_radius;
        let mut k = Vec::with_capacity(nodes.len());
        let mut c = Vec::with_capacity(nodes.len());
        for (x, w) in nodes.iter().zip(&weights) {
            let kk = x.exp();
            k.push(kk);
            c.push(w * kk * kk * kk * spectrum.power(kk) * (-kk * kk * r2).exp() / (2.0 * PI * PI));
        }
        Self { k, c }
    }

    /// (I0, I2) = Σ c_j W(k_j r) (1, k_j²): the ν-independent parts of S(r).
    pub(crate) fn window_integrals(&self, r: f64) -> (f64, f64) {
        let mut i0 = 0.0;
        let mut i2 = 0.0;
        for (&k, &c) in self.k.iter().zip(&self.c) {
            let t = c * top_hat_window(k * r);
            i0 += t;
            i2 += t * k * k;
        }
        (i0, i2)
    }
}

/// Sums at radius r with profile weights g_j = (A + B k_j²) c_j.
struct Sums {
    bar: f64,
    depth: f64,
    dbar_dr: f64,
    local: f64,
    dlocal_dr: f64,
}

fn sums(k: &[f64], g: &[f64], r: f64) -> Sums {
    let mut s = Sums {
        bar: 0.0,
        depth: 0.0,
        dbar_dr: 0.0,
        local: 0.0,
        dlocal_dr: 0.0,
    };
    for (&k, &g) in k.iter().zip(g) {
        let (w, om, dw, l0, l1) = window_set(k * r);
        s.bar += g * w;
        s.depth += g * om;
        s.dbar_dr += g * k * dw;
        s.local += g * l0;
        s.dlocal_dr -= g * k * l1;
    }
    s
}

/// A tabulated function of u with exact derivatives, cubic-Hermite interpolated.
#[derive(Debug, Clone)]
struct HermiteTable {
    value: Vec<f64>,
    slope: Vec<f64>, // d/du
}

impl HermiteTable {
    fn eval(&self, i: usize, t: f64, du: f64) -> f64 {
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        h00 * self.value[i]
            + h10 * du * self.slope[i]
            + h01 * self.value[i + 1]
            + h11 * du * self.slope[i + 1]
    }
}

/// The BBKS peak profile δ̄_i(x)/δ̄_i(R_i), x = r/R_i (eq:dens_profile_real, App. B).
#[derive(Debug, Clone)]
pub struct PeakProfile {
    moments: SmoothedMoments,
    lagrangian_radius: f64,
    nu: f64,
    theta: f64,
    coeff_a: f64,
    coeff_b: f64,
    k: Vec<f64>,
    g: Vec<f64>,
    s_center: f64,
    s_edge: f64,
    x_s: f64,
    du: f64,
    shape_t: HermiteTable,
    /// depth/x² (its x → 0 limit at node 0)
    depth_t: HermiteTable,
    local_t: HermiteTable,
}

impl PeakProfile {
    /// The profile around a peak of height ν (θ = θ(γν, γ) exact) smoothed at
    /// `moments.smoothing_radius`, normalised at the Lagrangian radius R_i (Mpc/h).
    /// `moments` must come from the same spectrum ([`crate::SpectralMoments::smoothed`]).
    ///
    /// Errors: R_i outside the spectrum's radius range; ν not finite or γν outside
    /// [`crate::GAMMA_NU_RANGE`]; a profile that vanishes at R_i.
    pub fn new(
        spectrum: &dyn PowerSpectrum,
        moments: &SmoothedMoments,
        lagrangian_radius: f64,
        nu: f64,
    ) -> Result<Self> {
        check_radius(spectrum, "Lagrangian radius R_i", lagrangian_radius)?;
        check("nu", nu, "finite", |_| true)?;
        let th = theta(moments.gamma * nu, moments.gamma)?;
        let kernel = ProfileKernel::new(spectrum, moments.smoothing_radius, lagrangian_radius);
        Self::from_kernel(&kernel, moments, lagrangian_radius, nu, th)
    }

    pub(crate) fn from_kernel(
        kernel: &ProfileKernel,
        moments: &SmoothedMoments,
        lagrangian_radius: f64,
        nu: f64,
        theta: f64,
    ) -> Result<Self> {
        let (coeff_a, coeff_b) = profile_coefficients(moments, nu, theta);
        let g: Vec<f64> = kernel
            .k
            .iter()
            .zip(&kernel.c)
            .map(|(&k, &c)| (coeff_a + coeff_b * k * k) * c)
            .collect();
        let s_center: f64 = g.iter().sum();
        let edge = sums(&kernel.k, &g, lagrangian_radius);
        let s_edge = edge.bar;
        if !(s_edge.is_finite() && s_edge > 0.0) {
            return Err(PeaksError::DegenerateProfile {
                radius: lagrangian_radius,
                value: s_edge,
            });
        }
        let x_s = moments.smoothing_radius / lagrangian_radius;
        let u_max = (1.0 / x_s).ln_1p();
        let n = GRID_MIN_NODES.max((u_max / GRID_DU).ceil() as usize + 1);
        let du = u_max / (n - 1) as f64;
        let mut shape_t = HermiteTable {
            value: vec![0.0; n],
            slope: vec![0.0; n],
        };
        let mut depth_t = shape_t.clone();
        // lim depth/x² = R_i² Σ g k²/10 / S(R_i)   (1 − W(y) = y²/10 − …)
        let depth_curvature = lagrangian_radius
            * lagrangian_radius
            * kernel
                .k
                .iter()
                .zip(&g)
                .map(|(&k, &gj)| gj * k * k)
                .sum::<f64>()
            / (10.0 * s_edge);
        let mut local_t = shape_t.clone();
        for i in 0..n {
            let x = if i == n - 1 {
                1.0
            } else {
                x_s * (i as f64 * du).exp_m1()
            };
            let dx_du = x + x_s;
            let s = sums(&kernel.k, &g, x * lagrangian_radius);
            let d_shape_dx = lagrangian_radius * s.dbar_dr / s_edge;
            shape_t.value[i] = if i == n - 1 { 1.0 } else { s.bar / s_edge };
            shape_t.slope[i] = d_shape_dx * dx_du;
            // depth/x², smooth and even in x (depth ~ x² at the centre)
            if i == 0 {
                depth_t.value[i] = depth_curvature;
                depth_t.slope[i] = 0.0;
            } else {
                let depth = s.depth / s_edge;
                depth_t.value[i] = depth / (x * x);
                depth_t.slope[i] = (-d_shape_dx - 2.0 * depth / x) / (x * x) * dx_du;
            }
            local_t.value[i] = s.local / s_edge;
            local_t.slope[i] = lagrangian_radius * s.dlocal_dr / s_edge * dx_du;
        }
        Ok(Self {
            moments: *moments,
            lagrangian_radius,
            nu,
            theta,
            coeff_a,
            coeff_b,
            k: kernel.k.clone(),
            g,
            s_center,
            s_edge,
            x_s,
            du,
            shape_t,
            depth_t,
            local_t,
        })
    }

    /// Peak height ν.
    pub fn nu(&self) -> f64 {
        self.nu
    }
    /// θ(γν, γ) used.
    pub fn theta(&self) -> f64 {
        self.theta
    }
    /// The coefficients (A, B) of eq:dens_profile_real: A = (ν − γ²ν − γθ)/(1−γ²),
    /// B = θ r_*²/(3γ(1−γ²)) (Mpc/h)².
    pub fn coefficients(&self) -> (f64, f64) {
        (self.coeff_a, self.coeff_b)
    }
    /// The smoothed moments (R_f, σ_0, γ, r_*).
    pub fn moments(&self) -> &SmoothedMoments {
        &self.moments
    }
    /// Lagrangian (comoving) radius R_i (Mpc/h).
    pub fn lagrangian_radius(&self) -> f64 {
        self.lagrangian_radius
    }
    /// The profile's linear δ̄(R_i) today in units of the peak formula, S(R_i)/σ_0
    /// (eq:dens_profile_real with D(a_i)/D(0) = 1).
    pub fn edge_overdensity(&self) -> f64 {
        self.s_edge / self.moments.sigma0
    }
    /// The local central overdensity today, S(0)/σ_0 (= νσ_0 by construction of A, B).
    pub fn central_overdensity(&self) -> f64 {
        self.s_center / self.moments.sigma0
    }
    /// Number of k nodes in the profile's quadrature.
    pub fn kernel_len(&self) -> usize {
        self.k.len()
    }
    /// Number of nodes of the interpolation grid.
    pub fn grid_len(&self) -> usize {
        self.shape_t.value.len()
    }

    /// δ̄_i(x)/δ̄_i(R_i) by the direct k-sum (slow; the reference for `shape`).
    pub fn shape_direct(&self, x: f64) -> f64 {
        sums(&self.k, &self.g, x.abs() * self.lagrangian_radius).bar / self.s_edge
    }
    /// δ_i(x)/δ̄_i(R_i) by the direct k-sum (eq:gauss_field_density).
    pub fn local_shape_direct(&self, x: f64) -> f64 {
        sums(&self.k, &self.g, x.abs() * self.lagrangian_radius).local / self.s_edge
    }
    /// central_ratio − shape(x) by the direct k-sum of (1 − W) (no cancellation).
    pub fn depth_direct(&self, x: f64) -> f64 {
        sums(&self.k, &self.g, x.abs() * self.lagrangian_radius).depth / self.s_edge
    }

    fn locate(&self, x: f64) -> (usize, f64) {
        let u = (x / self.x_s).ln_1p();
        let n = self.shape_t.value.len();
        let f = u / self.du;
        let i = (f.floor() as usize).min(n - 2);
        (i, f - i as f64)
    }
}

/// A and B of eq:dens_profile_real for (ν, θ).
pub(crate) fn profile_coefficients(m: &SmoothedMoments, nu: f64, theta: f64) -> (f64, f64) {
    let g = m.gamma;
    let one = 1.0 - g * g;
    (
        (nu * one - g * theta) / one,
        theta * m.r_star * m.r_star / (3.0 * g * one),
    )
}

impl InitialProfile for PeakProfile {
    /// Interpolated δ̄_i(x)/δ̄_i(R_i), x clamped to [0, 1] (the trait's contract); shape(1) = 1.
    fn shape(&self, x: f64) -> f64 {
        let (i, t) = self.locate(x.clamp(0.0, 1.0));
        self.shape_t.eval(i, t, self.du)
    }
    /// Interpolated δ_i(x)/δ̄_i(R_i) (eq:gauss_field_density), x clamped to [0, 1].
    fn local_shape(&self, x: f64) -> f64 {
        let (i, t) = self.locate(x.clamp(0.0, 1.0));
        self.local_t.eval(i, t, self.du)
    }
    /// δ̄_i(0)/δ̄_i(R_i) = S(0)/S(R_i).
    fn central_ratio(&self) -> f64 {
        self.s_center / self.s_edge
    }
    /// m₄ = 5∫₀¹ x⁴ S(xR_i) dx / S(R_i) = Σ_j g_j M(k_j R_i)/S(R_i) with M(y) = 5∫₀¹ x⁴ W(yx) dx
    /// in closed form: the x- and k-integrals swapped, so m₄ is one k-sum of the exact profile
    /// (not of its interpolant).
    fn quartic_moment(&self) -> Option<f64> {
        let r = self.lagrangian_radius;
        let sum: f64 = self
            .k
            .iter()
            .zip(&self.g)
            .map(|(&k, &g)| g * quartic_window_moment(k * r))
            .sum();
        Some(sum / self.s_edge)
    }
    /// central_ratio − shape(x), x² times an interpolant of depth/x² built from the
    /// cancellation-free sum of (1 − W): full relative precision down to x = 0.
    fn depth(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        let (i, t) = self.locate(x);
        x * x * self.depth_t.eval(i, t, self.du)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::moments::SpectralMoments;
    use crate::tabulated::TabulatedSpectrum;

    /// Halving the kernel's panels (ln-k width and phase) changes S(R_i) and S(0) by less than
    /// this: the fixed k-rule has converged (panels end at the table's spline knots).
    const KERNEL_CONVERGENCE_TOL: f64 = 1e-11;

    #[test]
    fn kernel_quadrature_converged() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/pk_wmap7_camb.dat");
        let t = TabulatedSpectrum::from_file(&path)
            .unwrap()
            .with_k_max(1e3)
            .unwrap();
        let c = cosmo::Cosmology::wmap7();
        let m = SpectralMoments::new(&t);
        for &(mass, ratio) in &[(1e15, 1e-6), (1e9, 1e-4), (1e12, 1e-5)] {
            let mm = m.smoothed_mass(&c, mass * ratio).unwrap();
            let r_i = crate::mass::top_hat_radius(&c, mass).unwrap();
            let coarse = ProfileKernel::new(&t, mm.smoothing_radius, r_i);
            let fine = ProfileKernel::with_resolution(
                &t,
                mm.smoothing_radius,
                r_i,
                (LN_K_PANEL / 2.0, KERNEL_PHASE / 2.0),
            );
            for r in [0.0, 0.3 * r_i, r_i] {
                let (a0, a2) = coarse.window_integrals(r);
                let (b0, b2) = fine.window_integrals(r);
                assert!(
                    (a0 / b0 - 1.0).abs() < KERNEL_CONVERGENCE_TOL,
                    "I0 at r = {r}: {a0} vs {b0}"
                );
                assert!(
                    (a2 / b2 - 1.0).abs() < KERNEL_CONVERGENCE_TOL,
                    "I2 at r = {r}: {a2} vs {b2}"
                );
            }
            // r = 0: the kernel's I0, I2 are σ_0², σ_1² of the (independent) moment grid.
            let (i0, i2) = coarse.window_integrals(0.0);
            assert!((i0 / mm.sigma0.powi(2) - 1.0).abs() < KERNEL_CONVERGENCE_TOL);
            assert!((i2 / mm.sigma1.powi(2) - 1.0).abs() < KERNEL_CONVERGENCE_TOL);
        }
    }
}
