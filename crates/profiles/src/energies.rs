//! The non-dimensional energies the virial balance needs: the sphere's at the outer shell's
//! turn-around ([`TurnaroundEnergies`], produced by the analytic mapping in `collapse` and by
//! the shell simulation in `shellsim`) and the virialized halo's ([`VirialEnergies`], from a
//! [`FinalProfile`]). They live here, below both producers, so neither depends on the other.

use crate::FinalProfile;

/// Non-dimensional energies at turn-around: 𝒰_ta, 𝒦_ta and 𝒰_ta^Λ.
///
/// `potential` is 𝒰_ta (eq:u_int: the gravitational energy in units of the uniform
/// sphere's 3GM²/(5R_ta)), `kinetic` is 𝒦_ta (eq:kappa_def, eq:k_int_gen: the kinetic energy
/// in the same units) and `lambda_potential` is 𝒰_ta^Λ (eq:u_lam: the Λ energy in units of the
/// uniform sphere's 3Ω_Λ H₀² M R_ta²/10). A top-hat has (1, 0, 1). Both the analytic mapping
/// and the shell simulation produce this type, so `virial` treats them alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnaroundEnergies {
    /// 𝒰_ta, eq:u_int.
    pub potential: f64,
    /// 𝒦_ta, eq:k_int / eq:k_int_gen.
    pub kinetic: f64,
    /// 𝒰_ta^Λ, eq:u_lam.
    pub lambda_potential: f64,
}

impl TurnaroundEnergies {
    /// The uniform sphere (top-hat) at turn-around: 𝒰_ta = 𝒰_ta^Λ = 1, 𝒦_ta = 0.
    pub const TOP_HAT: Self = Self {
        potential: 1.0,
        kinetic: 0.0,
        lambda_potential: 1.0,
    };

    /// The total energy B = 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ in units of GM²/R_ta (eq:cubic_gen).
    #[doc(alias = "B")]
    pub fn binding(&self, zeta: f64) -> f64 {
        self.potential - self.kinetic + zeta * self.lambda_potential
    }
}

/// 𝒰_vir (eq:zeta) and 𝒰_vir^Λ (eq:U_lam_non_dim) of the virialized profile ϱ(w).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VirialEnergies {
    /// 𝒰_vir = 5∫₀¹ 𝓜 ϱ w dw, the gravitational energy in units of the uniform sphere's.
    pub potential: f64,
    /// 𝒰_vir^Λ = 5∫₀¹ ϱ w⁴ dw, the Λ energy in units of the uniform sphere's.
    pub lambda_potential: f64,
}

impl VirialEnergies {
    /// The uniform (top-hat) virialized sphere: (1, 1).
    pub const TOP_HAT: Self = Self {
        potential: 1.0,
        lambda_potential: 1.0,
    };

    /// The energies of `profile`, by its closed forms where it has them.
    pub fn of(profile: &dyn FinalProfile) -> Self {
        Self {
            potential: profile.potential_energy(),
            lambda_potential: profile.lambda_potential_energy(),
        }
    }
}
