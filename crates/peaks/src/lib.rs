//! Peaks of Gaussian random fields (App. B of the paper, after BBKS 1986): linear power
//! spectra normalised to σ8, Gaussian-window spectral moments, peak-curvature statistics,
//! and the peak profile whose height ν makes a halo of mass M collapse at z_c — returned as a
//! [`profiles::InitialProfile`] for the collapse and shell codes.
//!
//! Units: masses M_⊙/h, comoving lengths Mpc/h, k in h/Mpc, P(k) in (Mpc/h)³, z = 0.
//!
//! ```
//! use peaks::{EhForm, EisensteinHu, PeakRequest, PeakSolver, SolveOptions};
//! use profiles::InitialProfile;
//! let cosmo = cosmo::Cosmology::wmap7();
//! let spectrum = EisensteinHu::new(&cosmo, EhForm::Wiggles)?;
//! let solver = PeakSolver::new(cosmo, std::sync::Arc::new(spectrum), SolveOptions::paper());
//! let peak = solver.solve(&PeakRequest::with_ratio(0.0, 1e12, 1e-5))?;
//! assert!((peak.implied_seed() / peak.seed - 1.0).abs() < 1e-10);
//! assert!((peak.profile.shape(1.0) - 1.0).abs() < 1e-14 && peak.profile.central_ratio() > 1.0);
//! # Ok::<(), peaks::PeaksError>(())
//! ```

mod curvature;
mod eisenstein_hu;
mod error;
mod mass;
mod moments;
mod profile;
mod quad;
mod solve;
mod special;
mod spectrum;
mod statistics;
mod tabulated;

pub use curvature::{
    GAMMA_NU_RANGE, curvature_weight, g_function, log_g_function, theta, theta_bbks_fit,
};
pub use eisenstein_hu::{EhForm, EisensteinHu, T_CMB_KELVIN};
pub use error::{PeaksError, Result};
pub use mass::{
    RHO_CRIT_MSUN_H_MPC_H3, gaussian_mass, gaussian_radius, mean_matter_density, top_hat_mass,
    top_hat_radius,
};
pub use moments::{SmoothedMoments, SpectralMoments, sigma_top_hat_mass};
pub use profile::PeakProfile;
pub use solve::{
    GrowthChoice, LagrangianRadius, PeakRequest, PeakSolution, PeakSolver, SeedChoice, SolveOptions,
};
pub use special::{RADIUS_HIGH_K_FACTOR, RADIUS_LOW_K_FACTOR};
pub use spectrum::{
    ANALYTIC_K_RANGE, Bbks, MAX_SIGMA8_CUT, PowerLawSpectrum, PowerSpectrum, SIGMA8_RADIUS,
    sigma_top_hat,
};
pub use statistics::{
    PeakAverages, linear_overdensity_today, peak_averages, peak_number_density, threshold_height,
    total_peak_density,
};
pub use tabulated::TabulatedSpectrum;
