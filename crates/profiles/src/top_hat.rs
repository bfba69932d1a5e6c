//! The uniform (top-hat) sphere, as an initial and as a final profile.

use crate::{FinalProfile, InitialProfile};

/// Uniform initial overdensity: δ̄_i(x)/δ̄_i(R_i) ≡ 1, central ratio 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TopHat;

impl InitialProfile for TopHat {
    fn shape(&self, _x: f64) -> f64 {
        1.0
    }
    fn local_shape(&self, _x: f64) -> f64 {
        1.0
    }
    fn central_ratio(&self) -> f64 {
        1.0
    }
    fn depth(&self, _x: f64) -> f64 {
        0.0
    }
    /// 5∫₀¹ x⁴ dx = 1.
    fn quartic_moment(&self) -> Option<f64> {
        Some(1.0)
    }
}

/// Uniform virialized sphere: ϱ ≡ 1, 𝓜 = w³, 𝒰_vir = 𝒰_vir^Λ = 1 (eq:zeta, eq:U_lam_non_dim).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TopHatFinal;

impl FinalProfile for TopHatFinal {
    fn density(&self, _w: f64) -> f64 {
        1.0
    }
    fn enclosed_mass(&self, w: f64) -> f64 {
        w.clamp(0.0, 1.0).powi(3)
    }
    /// 5∫₀¹ w³ · 1 · w dw = 1.
    fn potential_energy(&self) -> f64 {
        1.0
    }
    /// 5∫₀¹ w⁴ dw = 1.
    fn lambda_potential_energy(&self) -> f64 {
        1.0
    }
}
