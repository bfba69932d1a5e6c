//! What a Δ_c evaluation is asked to do: the method, the stage, the initial and final
//! profiles and the cosmology preset. One set of types and defaults for the CLI's run files,
//! the Python package and Rust callers.

use std::sync::Arc;

use cosmo::{Cosmology, CosmologyParams};
use numerics::Shortest;

use crate::error::{Error, Field};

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

    /// The preset's parameters with `overrides` in place, checked against the background's
    /// own ranges (`CosmologyParams::check`). Ω_b keeps the preset's baryon fraction Ω_b/Ω_m
    /// when only Ω_m is changed.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the first parameter out of range ([`Field::Cosmology`]).
    pub fn with(self, overrides: &CosmologyOverrides) -> Result<CosmologyParams, Error> {
        let p = self.params();
        let omega_m = overrides.omega_m.unwrap_or(p.omega_m);
        let params = CosmologyParams {
            omega_m,
            omega_lambda: overrides.omega_lambda.unwrap_or(p.omega_lambda),
            h: overrides.h.unwrap_or(p.h),
            omega_b: overrides.omega_b.unwrap_or(p.omega_b / p.omega_m * omega_m),
            sigma8: overrides.sigma8.unwrap_or(p.sigma8),
            n_s: overrides.n_s.unwrap_or(p.n_s),
        };
        match params.check() {
            Err(cosmo::CosmoError::InvalidParameter {
                name,
                value,
                allowed,
            }) => {
                let allowed = if name == "omega_b" {
                    format!("allowed {allowed} = {}", Shortest(omega_m))
                } else {
                    format!("allowed {allowed}")
                };
                Err(Error::invalid(
                    Field::Cosmology(name),
                    Shortest(value),
                    &allowed,
                ))
            }
            _ => Ok(params),
        }
    }
}

/// The parameters a cosmology changes from its [`Preset`] (`None`: the preset's).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CosmologyOverrides {
    /// Ω_m.
    pub omega_m: Option<f64>,
    /// Ω_Λ.
    pub omega_lambda: Option<f64>,
    /// h = H₀/(100 km/s/Mpc).
    pub h: Option<f64>,
    /// Ω_b.
    pub omega_b: Option<f64>,
    /// σ8.
    pub sigma8: Option<f64>,
    /// n_s.
    pub n_s: Option<f64>,
}

/// Which collapse solver a point uses (`collapse.method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Method {
    /// Δ_c from the energy identity for every profile (as [`Method::Energy`]); the split of
    /// the turn-around energy into 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ from the analytic mapping where no
    /// shell crosses before turn-around (central ratio at or below the no-crossing limit,
    /// eq:t_ta_max), and at stage `turnaround` from the shell code where shells cross.
    #[default]
    Auto,
    /// Δ_c, R_vir/R_ta and the total turn-around energy B from the energy identity alone
    /// (`collapse::energy_identity`): exact for every profile whose outer shell is not
    /// crossed before turn-around, no mapping and no shell code.
    Energy,
    /// The analytic mapping (refuses a profile whose shells cross); Δ_c from its energies.
    Analytic,
    /// The Lagrangian shell code (App. C); Δ_c from its energies, the check of the identity.
    Shells,
}

impl Method {
    /// The solver that computes 𝒰_ta, 𝒦_ta, 𝒰_ta^Λ for a request of `stage` whose shells
    /// do (`crosses`) or do not cross before turn-around; `None` where the energy identity
    /// alone answers (see [`Method`]).
    pub fn turnaround_solver(self, stage: Stage, crosses: bool) -> Option<Solver> {
        match self {
            Method::Energy => None,
            Method::Analytic => Some(Solver::Analytic),
            Method::Shells => Some(Solver::Shells),
            Method::Auto if !crosses => Some(Solver::Analytic),
            Method::Auto => (stage == Stage::Turnaround).then_some(Solver::Shells),
        }
    }

    /// Whether Δ_c and B come from the energy identity (`auto`, `energy`) rather than from a
    /// solver's energies (`analytic`, `shells`).
    pub fn binding_from_identity(self) -> bool {
        matches!(self, Method::Auto | Method::Energy)
    }

    /// Whether a request of `stage` may run the shell code (for some profile).
    pub fn may_run_shells(self, stage: Stage) -> bool {
        match self {
            Method::Shells => stage >= Stage::Turnaround,
            Method::Auto => stage == Stage::Turnaround,
            Method::Energy | Method::Analytic => false,
        }
    }
}

/// The solver a point actually used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Solver {
    /// The energy identity alone (no 𝒰_ta, 𝒦_ta split).
    Energy,
    /// The analytic x → y mapping (sec. mapping_gen).
    Analytic,
    /// The shell code.
    Shells,
}

impl Solver {
    /// `energy`, `analytic` or `shells`, as in the `method` output column.
    pub fn name(self) -> &'static str {
        match self {
            Solver::Energy => "energy",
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

/// A number, or one of the names `expected` lists: `number` maps a number, `name` a string
/// (`None` where it is not one of them).
#[cfg(feature = "serde")]
fn number_or_name<'de, D: serde::Deserializer<'de>, T>(
    d: D,
    expected: &'static str,
    number: fn(f64) -> T,
    name: fn(&str) -> Option<T>,
) -> Result<T, D::Error> {
    struct V<T> {
        expected: &'static str,
        number: fn(f64) -> T,
        name: fn(&str) -> Option<T>,
    }
    impl<T> serde::de::Visitor<'_> for V<T> {
        type Value = T;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str(self.expected)
        }
        fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<T, E> {
            Ok((self.number)(v))
        }
        fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<T, E> {
            Ok((self.number)(v as f64))
        }
        fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<T, E> {
            Ok((self.number)(v as f64))
        }
        fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<T, E> {
            (self.name)(v)
                .ok_or_else(|| E::custom(format!("expected {}, got \"{v}\"", self.expected)))
        }
    }
    d.deserialize_any(V {
        expected,
        number,
        name,
    })
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for CentralRatio {
    /// A number, or the string `"max"`.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        number_or_name(d, "a number or \"max\"", CentralRatio::Value, |v| {
            (v == "max").then_some(CentralRatio::Max)
        })
    }
}

/// Why `final.concentration = "diemer19"` (a relation) is refused without a peak.
pub const RELATION_NEEDS_PEAK: &str =
    "a concentration relation needs a peak (initial.profile = \"peak\"), whose mass is the halo's";

/// How a halo's NFW concentration is set (`final.concentration`): a number, or a
/// concentration–mass relation solved self-consistently at the halo's own Δ_c
/// (`crate::Evaluator::realistic_halo`, module `halo`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Concentration {
    /// A given c at the halo's own definition (Δ_c ρ_c inside R_vir).
    Fixed(f64),
    /// The c that makes the halo's c_200c the relation's (the self-consistent halo).
    Model(virial::ConcentrationModel),
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Concentration {
    /// A number, or a relation's name (`"diemer19"`, `"duffy08"`).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        number_or_name(
            d,
            "a number, \"diemer19\" or \"duffy08\"",
            Concentration::Fixed,
            |v| v.parse().ok().map(Concentration::Model),
        )
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Concentration {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Concentration::Fixed(v) => s.serialize_f64(*v),
            Concentration::Model(m) => s.serialize_str(m.name()),
        }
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

    /// Smallest M_f/M ([`PeakSpec::validate`]). The paper's peaks use 10⁻⁴–10⁻⁶; at 10⁻¹⁰
    /// the central ratio is 17 (10⁹ M_⊙/h) to 177 (10¹⁵ M_⊙/h) at z_c = 0, above the shell
    /// code's 100 for the heavy end, and the ν solve's cost grows about ×2.5 per decade below
    /// (1 s at 10⁻⁸, 5 s at 10⁻¹⁰, 25 s at 10⁻¹², 70 s at 10⁻¹³ for 10¹⁵ M_⊙/h).
    pub const MIN_SMOOTHING_RATIO: f64 = 1e-10;

    /// Checks each number against its range: M > 0, M_f > 0 or 0 < M_f/M < 1, k_max > 0,
    /// all finite, then the smoothing scale where it is known: 10⁻¹⁰ ≤ M_f/M (M_f < M is
    /// checked by the ν solve).
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the field ([`Field::Mass`], [`Field::SmoothingMass`] or
    /// [`Field::SmoothingRatio`] as given, [`Field::KMax`]) and its value.
    pub fn validate(&self) -> Result<(), Error> {
        let positive = |field, v: f64, ok: bool, allowed| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err(Error::invalid(field, Shortest(v), allowed))
            }
        };
        if let Some(m) = self.mass_msun_h {
            positive(Field::Mass, m, m > 0.0, "allowed M > 0 (M_⊙/h)")?;
        }
        match self.smoothing {
            Smoothing::Mass(m) => {
                positive(Field::SmoothingMass, m, m > 0.0, "allowed M_f > 0 (M_⊙/h)")?;
            }
            Smoothing::Ratio(r) => positive(
                Field::SmoothingRatio,
                r,
                r > 0.0 && r < 1.0,
                "allowed 0 < M_f/M < 1",
            )?,
        }
        if let Some(k) = self.k_max_h_mpc {
            positive(Field::KMax, k, k > 0.0, "allowed k_max > 0 (h/Mpc)")?;
        }
        let Some(ratio) = self.smoothing_ratio() else {
            return Ok(());
        };
        if ratio >= Self::MIN_SMOOTHING_RATIO || ratio.is_nan() {
            return Ok(());
        }
        let (field, value) = match self.smoothing {
            Smoothing::Mass(m) => (Field::SmoothingMass, m),
            Smoothing::Ratio(r) => (Field::SmoothingRatio, r),
        };
        Err(Error::invalid(
            field,
            Shortest(value),
            "allowed M_f/M ≥ 1e-10 (the paper's peaks: 1e-4 to 1e-6; below, the ν solve takes \
             minutes and the profile's central ratio exceeds the shell code's 100)",
        ))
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
    /// Any profile written in Rust (or handed over by a front end): shared, and remembered
    /// by the evaluator by its allocation.
    Custom(Arc<dyn profiles::InitialProfile>),
}

impl InitialSpec {
    /// The `initial.profile` name.
    pub fn kind_name(&self) -> &'static str {
        match self {
            InitialSpec::PowerLaw { .. } => "power-law",
            InitialSpec::TopHat => "top-hat",
            InitialSpec::Peak(_) => "peak",
            InitialSpec::Table(_) => "table",
            InitialSpec::Custom(_) => "custom",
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
    /// NFW whose concentration makes its c_200c the relation's c_200c(M_200c, z), solved at
    /// the halo's own Δ_c (module `halo`); needs a peak, whose mass is the halo's.
    NfwRelation {
        /// The concentration–mass relation.
        model: virial::ConcentrationModel,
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
    /// Any virialized profile written in Rust (or handed over by a front end).
    Custom(Arc<dyn profiles::FinalProfile>),
}

/// Largest concentration c of an NFW, Einasto or Hernquist halo (`final.concentration`).
/// Simulated halos have c ≈ 3–30 over 10⁶–10¹⁵ M_⊙ (and microhalos up to ~60); at c = 100
/// the scale radius is 1 % of R_vir. Higher c only makes the halo more bound than any
/// turn-around sphere can become: NFW and Hernquist at c ≥ 100 already have no virial radius
/// (eq:cubic_gen has no positive root) for the paper's power laws at the limit, and Einasto
/// (α = 1) at c = 1000 gave R_vir/R_ta = 245.
pub const MAX_CONCENTRATION: f64 = 100.0;

/// Allowed Einasto shape index α (`final.alpha`): simulated halos have α ≈ 0.12–0.3
/// (Navarro et al. 2004, Gao et al. 2008); α = 1 is already an exponential sphere, and a
/// larger α a nearly uniform core cut by a steep wall, no halo. The lower end is where the
/// incomplete gamma function of the mass stays accurate (a = 3/α ≤ 60).
pub const EINASTO_ALPHA_RANGE: (f64, f64) = (0.05, 1.0);

/// Largest central ratio δ̄_i(0)/δ̄_i(R_i) the shell code is run for
/// ([`shellsim::ShellConfig::MAX_CENTRAL_RATIO`], which gives the reasons).
pub const MAX_SHELL_CENTRAL_RATIO: f64 = shellsim::ShellConfig::MAX_CENTRAL_RATIO;

impl InitialSpec {
    /// Checks what can be checked before any physics runs: a power law's central ratio is
    /// at least 1 and, where the shell code may run (method `shells` or `auto`, stage
    /// `turnaround` or later), at most [`MAX_SHELL_CENTRAL_RATIO`]. A peak's central ratio
    /// is known only after the ν solve and is checked there; its smoothing scale is checked
    /// by [`PeakSpec::validate`].
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `initial.beta` or `initial.central_ratio` and the value.
    pub fn validate(&self, method: Method, stage: Stage) -> Result<(), Error> {
        let (beta, central_ratio) = match self {
            InitialSpec::PowerLaw {
                beta,
                central_ratio,
            } => (beta, central_ratio),
            InitialSpec::Peak(peak) => return peak.validate(),
            InitialSpec::TopHat | InitialSpec::Table(_) | InitialSpec::Custom(_) => return Ok(()),
        };
        if !(beta.is_finite() && *beta > 0.0) {
            return Err(Error::invalid(
                Field::Beta,
                Shortest(*beta),
                "allowed β > 0",
            ));
        }
        let CentralRatio::Value(v) = *central_ratio else {
            return Ok(());
        };
        if !(v.is_finite() && v >= 1.0) {
            return Err(Error::invalid(
                Field::CentralRatio,
                Shortest(v),
                "allowed δ̄_i(0)/δ̄_i(R_i) ≥ 1, or \"max\"",
            ));
        }
        if v > MAX_SHELL_CENTRAL_RATIO && method.may_run_shells(stage) {
            return Err(shell_central_ratio_error(
                Field::CentralRatio,
                Shortest(v).to_string(),
                v,
                false,
            ));
        }
        Ok(())
    }
}

/// The error for a profile of central ratio `ratio` above [`MAX_SHELL_CENTRAL_RATIO`],
/// blamed on the input `field` = `value` that made it (`derived`: the input is not the
/// central ratio itself, so the message gives the ratio it led to).
pub(crate) fn shell_central_ratio_error(
    field: Field,
    value: String,
    ratio: f64,
    derived: bool,
) -> Error {
    let gives = if derived {
        format!(
            "gives the central ratio δ̄_i(0)/δ̄_i(R_i) = {}, but ",
            Shortest(ratio)
        )
    } else {
        String::new()
    };
    Error::Invalid {
        field,
        value,
        allowed: format!(
            "{gives}the shell code runs central ratios ≤ 100 (above, the core collapses \
             thousands of its dynamical times before the outer turn-around: the steps grow as \
             (ratio − 1)^1.5 and the inner sphere sets the result)"
        ),
    }
}

impl FinalSpec {
    /// Checks the parameters against their ranges: 0 < c ≤ [`MAX_CONCENTRATION`], Einasto α
    /// in [`EINASTO_ALPHA_RANGE`] (tables are checked when read).
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `final.concentration` or `final.alpha` and the value.
    pub fn validate(&self) -> Result<(), Error> {
        let (alpha, concentration) = match *self {
            FinalSpec::Nfw { concentration } | FinalSpec::Hernquist { concentration } => {
                (None, concentration)
            }
            FinalSpec::Einasto {
                alpha,
                concentration,
            } => (Some(alpha), concentration),
            FinalSpec::TopHat
            | FinalSpec::Table(_)
            | FinalSpec::Custom(_)
            | FinalSpec::NfwRelation { .. } => {
                return Ok(());
            }
        };
        if let Some(alpha) = alpha
            && !(EINASTO_ALPHA_RANGE.0..=EINASTO_ALPHA_RANGE.1).contains(&alpha)
        {
            return Err(Error::invalid(
                Field::Alpha,
                Shortest(alpha),
                "allowed 0.05 ≤ α ≤ 1 (simulated halos: 0.12–0.3)",
            ));
        }
        if !(concentration > 0.0 && concentration <= MAX_CONCENTRATION) {
            return Err(Error::invalid(
                Field::Concentration,
                Shortest(concentration),
                "allowed 0 < c ≤ 100 (simulated halos: 3–30)",
            ));
        }
        Ok(())
    }

    /// The `final.profile` name.
    pub fn kind_name(&self) -> &'static str {
        match self {
            FinalSpec::Nfw { .. } | FinalSpec::NfwRelation { .. } => "nfw",
            FinalSpec::TopHat => "top-hat",
            FinalSpec::Einasto { .. } => "einasto",
            FinalSpec::Hernquist { .. } => "hernquist",
            FinalSpec::Table(_) => "table",
            FinalSpec::Custom(_) => "custom",
        }
    }
}
