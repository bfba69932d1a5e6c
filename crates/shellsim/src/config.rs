//! The settings of a shell-code run, [`ShellConfig`], with the paper's values as defaults.

use crate::ShellError;

/// How the time step is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum StepScheme {
    /// One global step min{Δt̃_dyn, Δt̃_v, Δt̃_a, Δt̃_end} for all shells (App. C).
    #[default]
    Global,
    /// Individual power-of-two steps: each shell takes the largest Δt̃_max/2^k below its own
    /// criteria (a hierarchical KDK leapfrog), see the `block` module. The integrator
    /// switches to block steps once the kicks they would take, Σ τ_min/τ_i over N, fall below
    /// 0.15 (they skip more than 85 % of the kicks) and back to the global step above 0.3.
    Block,
}

/// When the run starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartRule {
    /// The paper's t₀ (eq:t0_in with eq:t0_out) when the innermost shell reaches the inner
    /// sphere before the outer turn-around; otherwise (no crossing before turn-around) the
    /// time when the background scale factor is `early_scale_factor`.
    Auto {
        /// Background scale factor a of the fallback start.
        early_scale_factor: f64,
    },
    /// The paper's t₀ only; [`ShellError::NoCrossingStart`] where it does not exist.
    Paper,
    /// The time when the background scale factor is `a` (must precede both the outer
    /// turn-around and the innermost shell's arrival at the inner sphere).
    ScaleFactor(f64),
    /// The time H₀t itself (same validity as [`StartRule::ScaleFactor`]).
    Time(f64),
}

impl Default for StartRule {
    /// [`StartRule::Auto`] with a = 10⁻³, the early start of issue 5's no-crossing benchmark.
    fn default() -> Self {
        StartRule::Auto {
            early_scale_factor: 1e-3,
        }
    }
}

/// Settings of one shell-code run (App. C). `Default` gives the paper's values.
#[derive(Debug, Clone, PartialEq)]
pub struct ShellConfig {
    /// N_shells, the number of equal-mass shells (paper: 10⁴). At least 2.
    pub count: usize,
    /// c_dyn, safety factor of the dynamical-time step (paper: 10⁻⁴).
    pub safety_dyn: f64,
    /// c_v, safety factor of the velocity step Δt = c_v ℓ_max/|v| (paper: 10⁻⁴). App. C
    /// takes ℓ_max = R₀, the outer radius at its start t₀; here ℓ_max = 𝔛_c R_i/a_i, the
    /// length the inner sphere is fixed in ([`Self::inner_radius`]), so that the step does
    /// not depend on the start (at a = 10⁻³, R₀ is 200× smaller than 𝔛_c).
    pub safety_v: f64,
    /// c_a, safety factor of the acceleration step Δt = c_a √(ℓ_max/|a|) (paper: 10⁻⁴; ℓ_max
    /// as for [`Self::safety_v`]).
    pub safety_a: f64,
    /// ε, the floor added to |ṽ| and |ã| in Δt̃_v and Δt̃_a (paper units; not given in the
    /// paper, 10⁻¹⁰ here: far below every |ṽ|, |ã| of a collapsing sphere).
    pub epsilon: f64,
    /// f = R_in/𝔛_c, the reflecting inner sphere (paper: 0.01) as a fraction of 𝔛_c, the
    /// outer shell's radius when the centre collapses (the orbit with seed central_ratio·seed;
    /// at t_ta where that comes later). In [10⁻⁴, 0.1] ([`Self::INNER_RADIUS_RANGE`]).
    ///
    /// App. C puts the sphere at 0.01 R₀, R₀ the outer radius at its start t₀, which depends
    /// on the start and on N; 𝔛_c is what R₀ tends to as the innermost shell nears the centre
    /// (𝔛(t₀) = 𝔛_c within 2 % on the central-ratio-3 power law at N = 10⁴), so the default
    /// reproduces the paper's runs, and the same sphere is used from an early start and for
    /// every N. The sphere reflects shells that fall onto it (the `reflections` count); a
    /// shell inside it (at an early start all shells may be) moves out freely, and one that
    /// turns around inside it stays at its turn-around radius (`Dynamics::reflect`).
    ///
    /// Measured (issue 13): Δ_c (NFW, c = 4) moves by < 10⁻⁵ for f from 0.001 to 0.03 on the
    /// central-ratio-3 power law (N = 10⁴, c = 10⁻⁴) and by < 4·10⁻⁴ from 0.003 to 0.03 on a
    /// 10¹⁵ M_⊙/h peak (N = 2000, c = 3·10⁻⁴), while 𝒰_ta and 𝒦_ta alone move by up to 10 %;
    /// the steps grow as 1/f.
    pub inner_radius: f64,
    /// Global (paper) or block time steps.
    pub steps: StepScheme,
    /// Largest tolerated relative energy drift max|E − E₀|/|E₀|; a run beyond it says so in
    /// [`crate::ShellRun::energy_within_tolerance`] (default 10⁻³).
    pub energy_tolerance: f64,
    /// Steps between energy samples (the energy is not computed every step): global steps, or
    /// global steps plus base steps (all shells synchronised) with [`StepScheme::Block`].
    pub energy_interval: u64,
    /// When the run starts.
    pub start: StartRule,
    /// End the run at this H₀t instead of the outer turn-around (to follow part of a run for
    /// diagnostics or timing); the returned energies are then those of the state at that time
    /// in the units of the turn-around sphere. `None` (default): t_ta.
    pub stop_time: Option<f64>,
    /// Initial shell indices (0 = innermost, N − 1 = outermost) whose radius, velocity and
    /// enclosed mass are recorded at every energy sample (fig:example).
    pub record_shells: Vec<usize>,
    /// w, the thickness of every shell in units of 𝔛_c (as `inner_radius`) for the
    /// thick-shell softening of App. C
    /// ("soften", after Lu et al. 2006): each shell's mass is spread uniformly over a width w,
    /// so crossing shells overlap gradually and the force changes smoothly. A fixed width
    /// (not a fraction of r̃) keeps the pair energy symmetric in the two shells, see the
    /// `soften` module. 0 (default, the paper's results): thin shells. In [0, inner_radius],
    /// so that w ≪ r̃ everywhere; global steps only.
    pub softening: f64,
    /// n_cross, the steps per overlap of a crossing pair with softening: the step is also
    /// at most Δt̃_cross = 2w/(n_cross max|Δu|) over overlapping and adjacent pairs (the
    /// paper's "shell crossing time scale"; its value is not given there). Default 16.
    pub crossing_steps: f64,
}

impl Default for ShellConfig {
    fn default() -> Self {
        ShellConfig {
            count: 10_000,
            safety_dyn: 1e-4,
            safety_v: 1e-4,
            safety_a: 1e-4,
            epsilon: 1e-10,
            inner_radius: 0.01,
            steps: StepScheme::Global,
            energy_tolerance: 1e-3,
            energy_interval: 1000,
            start: StartRule::default(),
            stop_time: None,
            record_shells: Vec::new(),
            softening: 0.0,
            crossing_steps: 16.0,
        }
    }
}

impl ShellConfig {
    /// The paper's settings with all three safety factors set to `safety` and `count` shells.
    pub fn with_resolution(count: usize, safety: f64) -> ShellConfig {
        ShellConfig {
            count,
            safety_dyn: safety,
            safety_v: safety,
            safety_a: safety,
            ..ShellConfig::default()
        }
    }

    /// Allowed c_dyn, c_v, c_a: the steps grow as 1/c, so 10⁻⁷ (10³ times the paper's
    /// 10⁻⁴ steps) is the finest that ends in hours; above 0.1 a step is more than a tenth
    /// of the shortest dynamical time and the leapfrog no longer follows the orbits.
    pub const SAFETY_RANGE: (f64, f64) = (1e-7, 0.1);
    /// Allowed ε: the floor regularises Δt̃_v, Δt̃_a where |ṽ| or |ã| passes through zero
    /// and must stay far below the |ṽ|, |ã| of the shells (≳ 10⁻² in these units away from
    /// a turning point); a large ε shrinks every step (ε = 10³⁰⁰ never ends).
    pub const EPSILON_RANGE: (f64, f64) = (f64::MIN_POSITIVE, 1e-3);
    /// Allowed f = R_in/𝔛_c: Δ_c is stable to 4·10⁻⁴ for f in 0.003–0.03 (see
    /// [`ShellConfig::inner_radius`]); the steps grow as 1/f, so 10⁻⁴ costs 100× the default,
    /// and a sphere beyond a tenth of 𝔛_c reflects shells that have not collapsed.
    pub const INNER_RADIUS_RANGE: (f64, f64) = (1e-4, 0.1);
    /// Allowed n_cross: the steps of a softened run grow as n_cross, and 1024 (64× the
    /// default) resolves any overlap far below the leapfrog's own error. Any positive value
    /// below is allowed: a small n_cross only loosens the crossing criterion (the other
    /// criteria still bound the step; the thin-shell limit test uses 10⁻³⁰ to switch it off).
    pub const CROSSING_STEPS_RANGE: (f64, f64) = (f64::MIN_POSITIVE, 1024.0);
    /// Allowed energy tolerance: a relative drift, at most 1 (100 %).
    pub const ENERGY_TOLERANCE_RANGE: (f64, f64) = (f64::MIN_POSITIVE, 1.0);
    /// Largest central ratio δ̄_i(0)/δ̄_i(R_i) the shell code is run for. The centre collapses
    /// at ≈ (ratio)^{−3/2} of the outer turn-around time, so above 100 the core has bounced
    /// on the inner sphere for thousands of its own dynamical times before the outer shell
    /// turns around: the steps grow as (ratio − 1)^{1.5} (10⁸ at the paper's c = 10⁻⁴, about
    /// 20 min for 10⁴ shells on one core at 100; 10 h at 1000) and the result is set by the
    /// artificial inner sphere (the energy drift of a ratio-200 run with 300 shells is 8 %).
    pub const MAX_CENTRAL_RATIO: f64 = 100.0;

    /// Checks every field against the ranges above.
    ///
    /// # Errors
    /// [`ShellError::InvalidConfig`] naming the field and the value for a shell count below 2
    /// or above 2³¹ − 1, a safety factor outside [`Self::SAFETY_RANGE`], ε outside
    /// [`Self::EPSILON_RANGE`], `inner_radius` outside [`Self::INNER_RADIUS_RANGE`], n_cross
    /// outside [`Self::CROSSING_STEPS_RANGE`], an energy tolerance outside
    /// [`Self::ENERGY_TOLERANCE_RANGE`], a softening outside [0, `inner_radius`] or softening
    /// with block steps, an energy interval of 0, a start or stop that is not finite and
    /// positive; [`ShellError::RecordedShellOutOfRange`] for a recorded index ≥ N.
    pub fn validate(&self) -> Result<(), ShellError> {
        if self.count < 2 || self.count > i32::MAX as usize {
            return Err(ShellError::InvalidConfig {
                name: "count",
                value: self.count as f64,
                allowed: "an integer in [2, 2^31 - 1]",
            });
        }
        let ranged = [
            (
                "safety_dyn",
                self.safety_dyn,
                Self::SAFETY_RANGE,
                "1e-7 ≤ c ≤ 0.1",
            ),
            (
                "safety_v",
                self.safety_v,
                Self::SAFETY_RANGE,
                "1e-7 ≤ c ≤ 0.1",
            ),
            (
                "safety_a",
                self.safety_a,
                Self::SAFETY_RANGE,
                "1e-7 ≤ c ≤ 0.1",
            ),
            (
                "inner_radius",
                self.inner_radius,
                Self::INNER_RADIUS_RANGE,
                "1e-4 ≤ r_in ≤ 0.1 (a fraction of the outer radius at the centre's collapse)",
            ),
            ("epsilon", self.epsilon, Self::EPSILON_RANGE, "0 < ε ≤ 1e-3"),
            (
                "crossing_steps",
                self.crossing_steps,
                Self::CROSSING_STEPS_RANGE,
                "0 < n_cross ≤ 1024",
            ),
            (
                "energy_tolerance",
                self.energy_tolerance,
                Self::ENERGY_TOLERANCE_RANGE,
                "0 < tolerance ≤ 1",
            ),
        ];
        for (name, value, (low, high), allowed) in ranged {
            if !(low..=high).contains(&value) {
                return Err(ShellError::InvalidConfig {
                    name,
                    value,
                    allowed,
                });
            }
        }
        if !(self.softening >= 0.0 && self.softening <= self.inner_radius) {
            return Err(ShellError::InvalidConfig {
                name: "softening",
                value: self.softening,
                allowed: "0 ≤ w ≤ inner_radius",
            });
        }
        if self.softening > 0.0 && self.steps == StepScheme::Block {
            return Err(ShellError::InvalidConfig {
                name: "softening",
                value: self.softening,
                allowed: "0 with block steps (thick shells use the global step)",
            });
        }
        if self.energy_interval == 0 {
            return Err(ShellError::InvalidConfig {
                name: "energy_interval",
                value: 0.0,
                allowed: ">= 1 step",
            });
        }
        let start_value = match self.start {
            StartRule::Auto { early_scale_factor } => {
                Some(("start.early_scale_factor", early_scale_factor))
            }
            StartRule::ScaleFactor(a) => Some(("start.scale_factor", a)),
            StartRule::Time(t) => Some(("start.time", t)),
            StartRule::Paper => None,
        };
        if let Some((name, value)) = start_value
            && !(value.is_finite() && value > 0.0)
        {
            return Err(ShellError::InvalidConfig {
                name,
                value,
                allowed: "finite and > 0",
            });
        }
        if let Some(t) = self.stop_time
            && !(t.is_finite() && t > 0.0)
        {
            return Err(ShellError::InvalidConfig {
                name: "stop_time",
                value: t,
                allowed: "finite and > 0 (after the start time)",
            });
        }
        if let Some(&index) = self.record_shells.iter().find(|&&i| i >= self.count) {
            return Err(ShellError::RecordedShellOutOfRange {
                index,
                count: self.count,
            });
        }
        Ok(())
    }
}
