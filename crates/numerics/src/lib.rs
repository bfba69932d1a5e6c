//! The generic numerics of deltac, at the bottom of the crate graph: quadrature (tanh-sinh
//! generic over the integrand's value, fixed and adaptive Gauss–Legendre), Brent's bracketed
//! root finder, the real roots of a cubic, Steffen's monotone cubic spline and the
//! regularised incomplete gamma function, and [`Shortest`], the form numbers take in messages. Nothing here knows any physics.

pub mod brent;
pub mod cubic;
pub mod gamma;
pub mod gauss;
pub mod monotone_cubic;
pub mod shortest;
pub mod tanh_sinh;

pub use brent::{Brent, BrentError, brent};
pub use cubic::{real_roots, smallest_positive_root};
pub use gamma::regularized_lower_gamma;
pub use gauss::{GaussLegendre, adaptive, rule20};
pub use monotone_cubic::MonotoneCubic;
pub use shortest::{Shortest, shorten_numbers};
pub use tanh_sinh::{Estimate, Integrand, TanhSinh};
