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
    /// 0.25 (they skip more than 75 % of the kicks) and back to the global step above 0.5.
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
    /// c_v, safety factor of the velocity step (paper: 10⁻⁴).
    pub safety_v: f64,
    /// c_a, safety factor of the acceleration step (paper: 10⁻⁴).
    pub safety_a: f64,
    /// ε, the floor added to |ṽ| and |ã| in Δt̃_v and Δt̃_a (paper units; not given in the
    /// paper, 10⁻¹⁰ here: far below every |ṽ|, |ã| of a collapsing sphere).
    pub epsilon: f64,
    /// f = R_in/𝔛_c, the reflecting inner sphere (paper: 0.01) as a fraction of 𝔛_c, the
    /// outer shell's radius when the centre collapses (the orbit with seed central_ratio·seed;
    /// at t_ta where that comes later). In (0, 1).
    ///
    /// App. C puts the sphere at 0.01 R₀, R₀ the outer radius at its start t₀, which depends
    /// on the start and on N; 𝔛_c is what R₀ tends to as the innermost shell nears the centre
    /// (𝔛(t₀) = 𝔛_c within 2 % on the central-ratio-3 power law at N = 10⁴), so the default
    /// reproduces the paper's runs, and the same sphere is used from an early start and for
    /// every N. The sphere reflects shells that fall onto it; a shell inside it (at an early
    /// start all shells may be) moves out freely and is turned back where it would move in.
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

    /// Checks every field.
    ///
    /// # Errors
    /// [`ShellError::InvalidConfig`] for a shell count below 2 or above 2³¹ − 1, a safety
    /// factor, ε, tolerance, n_cross or interval that is not finite and positive, `inner_radius`
    /// outside (0, 1), a softening outside [0, `inner_radius`] or softening with block steps;
    /// [`ShellError::RecordedShellOutOfRange`] for a recorded
    /// index ≥ N.
    pub fn validate(&self) -> Result<(), ShellError> {
        if self.count < 2 || self.count > i32::MAX as usize {
            return Err(ShellError::InvalidConfig {
                name: "count",
                value: self.count as f64,
                allowed: "an integer in [2, 2^31 - 1]",
            });
        }
        let positive = [
            ("safety_dyn", self.safety_dyn),
            ("safety_v", self.safety_v),
            ("safety_a", self.safety_a),
            ("epsilon", self.epsilon),
            ("energy_tolerance", self.energy_tolerance),
            ("crossing_steps", self.crossing_steps),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ShellError::InvalidConfig {
                    name,
                    value,
                    allowed: "finite and > 0",
                });
            }
        }
        if !(self.inner_radius > 0.0 && self.inner_radius < 1.0) {
            return Err(ShellError::InvalidConfig {
                name: "inner_radius",
                value: self.inner_radius,
                allowed: "0 < r_in < 1 (units of the outer radius at the centre's collapse)",
            });
        }
        if !(self.softening >= 0.0 && self.softening <= self.inner_radius) {
            return Err(ShellError::InvalidConfig {
                name: "softening",
                value: self.softening,
                allowed: "0 <= w <= inner_radius",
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
