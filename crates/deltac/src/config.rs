//! What a Δ_c evaluation is asked to do: the method, the stage, the initial and final
//! profiles and the cosmology preset. One set of types and defaults for the CLI's run files,
//! the Python package and Rust callers.

use std::sync::Arc;

use cosmo::{Cosmology, CosmologyParams};

/// A named starting cosmology (`cosmology.preset`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Preset {
    /// Einstein–de Sitter, Ω_m = 1.
    Eds,
    /// WMAP7+BAO+H₀ (Ω_m, Ω_Λ) = (0.27, 0.73), the paper's cosmology.
    #[default]
    Wmap7,
    /// Planck 2018.
    Planck18,
}

impl Preset {
    /// The preset's background, as `cosmo` defines it.
    pub fn cosmology(self) -> Cosmology {
        match self {
            Preset::Eds => Cosmology::eds(),
            Preset::Wmap7 => Cosmology::wmap7(),
            Preset::Planck18 => Cosmology::planck18(),
        }
    }

    /// The preset's six parameters.
    pub fn params(self) -> CosmologyParams {
        self.cosmology().params()
    }
}

/// Which collapse solver a point uses (`collapse.method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Method {
    /// The analytic mapping where no shell crosses before turn-around (central ratio at or
    /// below the no-crossing limit, eq:t_ta_max), the shell code otherwise.
    #[default]
    Auto,
    /// The analytic mapping (refuses a profile whose shells cross).
    Analytic,
    /// The Lagrangian shell code (App. C).
    Shells,
}

/// The solver a point actually used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Solver {
    /// The analytic x → y mapping (sec. mapping_gen).
    Analytic,
    /// The shell code.
    Shells,
}

impl Solver {
    /// `analytic` or `shells`, as in the `method` output column.
    pub fn name(self) -> &'static str {
        match self {
            Solver::Analytic => "analytic",
            Solver::Shells => "shells",
        }
    }
}

/// How far an evaluation goes (`collapse.stage`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Stage {
    /// Peak profiles only: the spectral moments σ_0, γ, r_* of the smoothing scale and the
    /// peak-number averages above ν_th.
    Spectrum,
    /// The initial profile (and for peaks ν, θ), the seed and the no-crossing limit.
    Profile,
    /// Also the energies at turn-around.
    Turnaround,
    /// Also R_vir/R_ta and Δ_c.
    #[default]
    Virial,
}

/// δ̄_i(0)/δ̄_i(R_i) of a power law: a number ≥ 1, or the no-crossing limit at z_c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CentralRatio {
    /// δ̄_i(0)/δ̄_i(R_i) as given.
    Value(f64),
    /// (δ̄_i(0)/δ̄_i(R_i))_max at the context's z_c (eq:t_ta_max).
    Max,
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for CentralRatio {
    /// A number, or the string `"max"`.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = CentralRatio;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or \"max\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<CentralRatio, E> {
                Ok(CentralRatio::Value(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<CentralRatio, E> {
                Ok(CentralRatio::Value(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<CentralRatio, E> {
                Ok(CentralRatio::Value(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<CentralRatio, E> {
                if v == "max" {
                    Ok(CentralRatio::Max)
                } else {
                    Err(E::custom(format!(
                        "expected a number or \"max\", got \"{v}\""
                    )))
                }
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for CentralRatio {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            CentralRatio::Value(v) => s.serialize_f64(*v),
            CentralRatio::Max => s.serialize_str("max"),
        }
    }
}

impl Default for CentralRatio {
    /// `"max"`, the run files' default.
    fn default() -> Self {
        CentralRatio::Max
    }
}

/// How a peak's smoothing scale M_f is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Smoothing {
    /// M_f in M_⊙/h.
    Mass(f64),
    /// M_f / M.
    Ratio(f64),
}

/// The linear power spectrum of a peak.
#[derive(Debug, Clone)]
pub enum SpectrumChoice {
    /// Eisenstein & Hu (1998) with baryon wiggles, normalised to the cosmology's σ8.
    EisensteinHu,
    /// Eisenstein & Hu's no-wiggle form.
    EisensteinHuNoWiggle,
    /// BBKS (1986) with Sugiyama's shape parameter.
    Bbks,
    /// A table (k [h/Mpc], P [(Mpc/h)³]), renormalised to the cosmology's σ8.
    Table(Arc<peaks::TabulatedSpectrum>),
}

impl SpectrumChoice {
    /// The run-file name of an embedded spectrum (`None` for a table).
    pub fn embedded_name(&self) -> Option<&'static str> {
        match self {
            SpectrumChoice::EisensteinHu => Some("eisenstein-hu"),
            SpectrumChoice::EisensteinHuNoWiggle => Some("eisenstein-hu-no-wiggle"),
            SpectrumChoice::Bbks => Some("bbks"),
            SpectrumChoice::Table(_) => None,
        }
    }

    /// The embedded spectrum called `name`, if there is one.
    pub fn embedded(name: &str) -> Option<SpectrumChoice> {
        match name {
            "eisenstein-hu" => Some(SpectrumChoice::EisensteinHu),
            "eisenstein-hu-no-wiggle" => Some(SpectrumChoice::EisensteinHuNoWiggle),
            "bbks" => Some(SpectrumChoice::Bbks),
            _ => None,
        }
    }
}

/// The embedded spectra's names (`initial.power_spectrum`; anything else is a file).
pub const EMBEDDED_SPECTRA: &[&str] = &["eisenstein-hu", "eisenstein-hu-no-wiggle", "bbks"];

/// The names of the ν solve's growth choices (`initial.growth`).
pub const GROWTH_CHOICES: &[&str] = &["carroll-press-turner", "exact"];

/// The growth choice called `name` (one of [`GROWTH_CHOICES`]).
pub fn growth_choice(name: &str) -> Option<peaks::GrowthChoice> {
    match name {
        "carroll-press-turner" => Some(peaks::GrowthChoice::CarrollPressTurner),
        "exact" => Some(peaks::GrowthChoice::Exact),
        _ => None,
    }
}

/// A BBKS peak of the Gaussian random field (App. B): the halo mass, its smoothing scale and
/// the spectrum that sets the peak's shape and height ν.
#[derive(Debug, Clone)]
pub struct PeakSpec {
    /// Halo mass M in M_⊙/h (not needed at [`Stage::Spectrum`]).
    pub mass_msun_h: Option<f64>,
    /// The smoothing scale M_f.
    pub smoothing: Smoothing,
    /// The linear power spectrum.
    pub spectrum: SpectrumChoice,
    /// Upper end of every k integral, h/Mpc (`None`: the spectrum's own range).
    pub k_max_h_mpc: Option<f64>,
    /// The growth factor of the ν solve.
    pub growth: peaks::GrowthChoice,
}

impl PeakSpec {
    /// M_f in M_⊙/h, when it can be known.
    pub fn smoothing_mass(&self) -> Option<f64> {
        match self.smoothing {
            Smoothing::Mass(m) => Some(m),
            Smoothing::Ratio(r) => self.mass_msun_h.map(|m| m * r),
        }
    }

    /// M_f / M, when it can be known.
    pub fn smoothing_ratio(&self) -> Option<f64> {
        match self.smoothing {
            Smoothing::Mass(m) => self.mass_msun_h.map(|big| m / big),
            Smoothing::Ratio(r) => Some(r),
        }
    }
}

/// The initial profile δ̄_i(x)/δ̄_i(R_i).
#[derive(Debug, Clone)]
pub enum InitialSpec {
    /// eq:initial_density_profile with slope β and central ratio.
    PowerLaw {
        /// β > 0.
        beta: f64,
        /// δ̄_i(0)/δ̄_i(R_i).
        central_ratio: CentralRatio,
    },
    /// A uniform sphere.
    TopHat,
    /// A BBKS peak (App. B).
    Peak(PeakSpec),
    /// A table (x, shape).
    Table(Arc<profiles::TabulatedInitial>),
}

impl InitialSpec {
    /// The `initial.profile` name.
    pub fn kind_name(&self) -> &'static str {
        match self {
            InitialSpec::PowerLaw { .. } => "power-law",
            InitialSpec::TopHat => "top-hat",
            InitialSpec::Peak(_) => "peak",
            InitialSpec::Table(_) => "table",
        }
    }
}

/// The virialized profile ϱ(w).
#[derive(Debug, Clone)]
pub enum FinalSpec {
    /// NFW with concentration c (eq:u_vir_nfw).
    Nfw {
        /// c > 0.
        concentration: f64,
    },
    /// A uniform sphere (𝒰_vir = 𝒰_vir^Λ = 1).
    TopHat,
    /// Einasto with shape α and concentration c.
    Einasto {
        /// α > 0.
        alpha: f64,
        /// c > 0.
        concentration: f64,
    },
    /// Hernquist with concentration c.
    Hernquist {
        /// c > 0.
        concentration: f64,
    },
    /// A table (w, density).
    Table(Arc<profiles::TabulatedFinal>),
}

impl FinalSpec {
    /// The `final.profile` name.
    pub fn kind_name(&self) -> &'static str {
        match self {
            FinalSpec::Nfw { .. } => "nfw",
            FinalSpec::TopHat => "top-hat",
            FinalSpec::Einasto { .. } => "einasto",
            FinalSpec::Hernquist { .. } => "hernquist",
            FinalSpec::Table(_) => "table",
        }
    }
}
