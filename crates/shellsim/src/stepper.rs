//! [`ShellIntegrator`]: the global-step shell system, stepped by hand (benchmarks, figures).

use cosmo::Cosmology;
use profiles::InitialProfile;

use crate::dynamics::Dynamics;
use crate::initial::{StartState, initial_state};
use crate::integrator::StepRule;
use crate::system::{CodeEnergies, ShellSystem};
use crate::vector_units::{Kernel, on_vector_units};
use crate::{ShellConfig, ShellError};

/// The shells of a run with the paper's global adaptive step, advanced step by step.
///
/// [`crate::simulate`] drives one of these to the outer turn-around; this type exposes the
/// same integrator for benchmarks and for following a run in detail.
#[derive(Debug, Clone)]
pub struct ShellIntegrator {
    system: ShellSystem,
    start: StartState,
    omega_m: f64,
}

impl ShellIntegrator {
    /// The initial state of [`crate::simulate`] for these inputs.
    ///
    /// # Errors
    /// As [`crate::simulate`].
    pub fn new(
        cosmo: &Cosmology,
        profile: &dyn InitialProfile,
        seed: f64,
        config: &ShellConfig,
    ) -> Result<ShellIntegrator, ShellError> {
        config.validate()?;
        let init = initial_state(cosmo, profile, seed, config)?;
        let mut start = init.start;
        if let Some(stop) = config.stop_time {
            if stop <= start.time {
                return Err(ShellError::InvalidConfig {
                    name: "stop_time",
                    value: stop,
                    allowed: "after the start time",
                });
            }
            start.turnaround_time = start.turnaround_time.min(stop);
        }
        let mut integrator = Self::assemble(cosmo, start, init.radius, init.velocity, config);
        integrator.start = init.start;
        Ok(integrator)
    }

    /// A system from given radii r̃ and paper velocities ṽ = v/(R₀H₀Ω_m/2) at `start.time`,
    /// in the code units of `start` (R₀ = 𝔛_0 R_i/a_i), ending at `start.turnaround_time`.
    /// The shells are sorted by radius (ties keep their order); their ids are the input
    /// indices. `config.count` is ignored (the length of `radius` is the shell count).
    ///
    /// # Errors
    /// [`ShellError::InvalidConfig`] for bad settings, fewer than 2 shells, lengths that
    /// differ, a non-finite value, a radius not above 0 or a start not before the end. The inner
    /// sphere is `start.inner_radius`, the softening width `config.softening` in units of
    /// `start.inner_radius / config.inner_radius` (r̃ per unit of 𝔛_c).
    pub fn from_state(
        cosmo: &Cosmology,
        start: StartState,
        radius: Vec<f64>,
        velocity: Vec<f64>,
        config: &ShellConfig,
    ) -> Result<ShellIntegrator, ShellError> {
        ShellConfig {
            count: radius.len(),
            ..config.clone()
        }
        .validate()?;
        let bad = |name: &'static str, value: f64, allowed: &'static str| {
            Err(ShellError::InvalidConfig {
                name,
                value,
                allowed,
            })
        };
        if velocity.len() != radius.len() {
            return bad("velocity.len", velocity.len() as f64, "the number of radii");
        }
        if let Some(&r) = radius.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
            return bad("radius", r, "finite and > 0");
        }
        if let Some(&v) = velocity.iter().find(|v| !v.is_finite()) {
            return bad("velocity", v, "finite");
        }
        if !(start.outer_radius.is_finite() && start.outer_radius > 0.0) {
            return bad("start.outer_radius", start.outer_radius, "finite and > 0");
        }
        if !(start.inner_radius.is_finite() && start.inner_radius > 0.0) {
            return bad("start.inner_radius", start.inner_radius, "finite and > 0");
        }
        if start.time.partial_cmp(&start.turnaround_time) != Some(std::cmp::Ordering::Less) {
            return bad("start.time", start.time, "before start.turnaround_time");
        }
        let om = cosmo.omega_m();
        let mut order: Vec<usize> = (0..radius.len()).collect();
        order.sort_by(|&a, &b| radius[a].total_cmp(&radius[b]));
        let r: Vec<f64> = order.iter().map(|&i| radius[i]).collect();
        let u: Vec<f64> = order.iter().map(|&i| 0.5 * om * velocity[i]).collect();
        let mut integrator = Self::assemble(cosmo, start, r, u, config);
        integrator.system.arrays.id = order.iter().map(|&i| i as u32).collect();
        Ok(integrator)
    }

    fn assemble(
        cosmo: &Cosmology,
        start: StartState,
        radius: Vec<f64>,
        velocity: Vec<f64>,
        config: &ShellConfig,
    ) -> ShellIntegrator {
        let n = radius.len();
        let om = cosmo.omega_m();
        let dynamics = Dynamics {
            grav: om / (2.0 * start.outer_radius.powi(3) * n as f64),
            lambda: cosmo.omega_lambda(),
            inner_radius: start.inner_radius,
            shell_mass: 1.0 / n as f64,
            // w is in units of 𝔛_c like the sphere's fraction: r̃_in/f = 𝔛_c/𝔛_0.
            softening: config.softening * start.inner_radius / config.inner_radius,
        };
        // ℓ_max of the velocity and acceleration criteria in r̃: 𝔛_c (r̃_in/f = 𝔛_c/𝔛_0), the
        // length the inner sphere is fixed in, so the step does not depend on the start
        // (App. C takes R₀, the outer radius at t₀, within 2–24 % of 𝔛_c there)
        let length = start.inner_radius / config.inner_radius;
        let rule = StepRule {
            dyn_factor: config.safety_dyn * std::f64::consts::FRAC_PI_2,
            safety_v: config.safety_v * length,
            safety_a: config.safety_a * length.sqrt(),
            epsilon: config.epsilon * 0.5 * om * length,
            crossing: if config.softening > 0.0 {
                2.0 * config.softening * start.inner_radius
                    / (config.inner_radius * config.crossing_steps)
            } else {
                0.0
            },
        };
        ShellIntegrator {
            system: ShellSystem::new(
                radius,
                velocity,
                dynamics,
                rule,
                start.time,
                start.turnaround_time,
            ),
            start,
            omega_m: om,
        }
    }

    /// One global step min{Δt̃_dyn, Δt̃_v, Δt̃_a, Δt̃_end}; nothing once finished.
    pub fn step(&mut self) {
        self.advance(1);
    }

    /// Up to `steps` steps (fewer if the end is reached), on the CPU's vector units as in
    /// [`crate::simulate`].
    pub fn advance(&mut self, steps: u64) {
        on_vector_units(Steps {
            system: &mut self.system,
            steps,
        });
    }

    /// True once the clock is exactly at the outer turn-around.
    pub fn finished(&self) -> bool {
        self.system.finished()
    }

    /// H₀t now.
    pub fn time(&self) -> f64 {
        self.system.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.system.steps
    }

    /// Number of shells N.
    pub fn len(&self) -> usize {
        self.system.arrays.len()
    }

    /// Always false: a system has at least 2 shells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Pairwise shell crossings so far.
    pub fn crossings(&self) -> u64 {
        self.system.events.crossings
    }

    /// Bounces off the inner sphere so far.
    pub fn reflections(&self) -> u64 {
        self.system.events.reflections
    }

    /// The start and code units.
    pub fn start(&self) -> StartState {
        self.start
    }

    /// r̃ of the shells in radius order.
    pub fn radius(&self) -> &[f64] {
        &self.system.arrays.radius
    }

    /// ṽ = v/(R₀H₀Ω_m/2) of the shells in radius order.
    pub fn velocity(&self) -> Vec<f64> {
        let f = 2.0 / self.omega_m;
        self.system.arrays.velocity.iter().map(|u| f * u).collect()
    }

    /// Energies now, in code units.
    pub fn energies(&self) -> CodeEnergies {
        self.system.energies()
    }

    pub(crate) fn into_system(self) -> ShellSystem {
        self.system
    }
}

/// Up to `steps` global steps of a system (fewer if the end is reached).
struct Steps<'a> {
    system: &'a mut ShellSystem,
    steps: u64,
}

impl Kernel for Steps<'_> {
    type Output = ();

    #[inline(always)]
    fn run(self) {
        for _ in 0..self.steps {
            if self.system.finished() {
                break;
            }
            self.system.step();
        }
    }
}
