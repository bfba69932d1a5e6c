//! Background cosmology for spherical collapse: the validated [`Cosmology`] (E(z), Ω(z), age,
//! linear growth), a shell's bound orbit in it ([`ShellOrbit`], the collapse-time integral
//! 𝓘 of eq:def_I, the turn-around cubic eq:cubic_ta) and the seed δ̄_i(R_i)/a_i that makes a
//! perturbation collapse at a given redshift. Everything is dimensionless as in the paper
//! (times are H0·t, radii 𝔵 = r a_i/r_i).

pub mod age;
pub mod cosmology;
pub mod error;
pub mod growth;
pub mod orbit;
pub mod seed;

pub use cosmology::{Cosmology, CosmologyParams, FLAT_TOLERANCE, critical_seed, turnaround_radius};
pub use error::CosmoError;
pub use orbit::{ShellOrbit, collapse_time_integral};
pub use seed::{linear_collapse_threshold, seed_exact, seed_fit};
