//! A shell system advanced in time with the global adaptive step (App. C).

use crate::dynamics::Dynamics;
use crate::integrator::{EventCounts, ShellArrays, StepMaxima, StepRule};
use crate::soften;

/// Energies of the shell system in code units (mass M_0, length R_0, time 1/H₀).
///
/// With equal-mass shells in radius order the gravitational energy consistent with the force
/// −G m_j/r_j² (m_j counting shell j itself, App. C) is the simple sum −G Δm Σ_j m_j/r_j (plus
/// the overlap terms of thick shells, see [`crate::ShellConfig::softening`]); the Λ term is the potential of the outward force H₀²Ω_Λ r (eq:eom_appendix).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CodeEnergies {
    /// Kinetic energy Σ ½Δm̃ u_j², u = dr̃/dt̃.
    pub kinetic: f64,
    /// Gravitational energy −K Δm̃ Σ m̃_j/r̃_j with K = Ω_m/(2𝔛_0³).
    pub gravitational: f64,
    /// Λ energy −½ Ω_Λ Δm̃ Σ r̃_j².
    pub lambda: f64,
}

impl CodeEnergies {
    /// The total energy, conserved by eq:eom_appendix.
    pub fn total(&self) -> f64 {
        self.kinetic + self.gravitational + self.lambda
    }
}

/// A set of shells with its clock, step rule and counters.
#[derive(Debug, Clone)]
pub(crate) struct ShellSystem {
    pub arrays: ShellArrays,
    pub dynamics: Dynamics,
    pub rule: StepRule,
    pub time: f64,
    pub end_time: f64,
    pub steps: u64,
    pub events: EventCounts,
    maxima: StepMaxima,
}

impl ShellSystem {
    /// A system at `time` that will end at `end_time`, radii sorted ascending.
    pub(crate) fn new(
        radius: Vec<f64>,
        velocity: Vec<f64>,
        dynamics: Dynamics,
        rule: StepRule,
        time: f64,
        end_time: f64,
    ) -> ShellSystem {
        let mut arrays = ShellArrays::new(radius, velocity, &dynamics);
        let maxima = if dynamics.softening > 0.0 {
            arrays.soft_forces(&dynamics)
        } else {
            arrays.maxima(&dynamics)
        };
        ShellSystem {
            arrays,
            dynamics,
            rule,
            time,
            end_time,
            steps: 0,
            events: EventCounts::default(),
            maxima,
        }
    }

    /// True once the clock sits exactly on the end time.
    /// A NaN clock (a step maximum that became NaN) also ends the run, which `simulate` then
    /// reports as [`crate::ShellError::NonFinite`], rather than a loop that never ends.
    pub(crate) fn finished(&self) -> bool {
        self.time >= self.end_time || self.time.is_nan()
    }

    /// Advances one global step; the last one lands exactly on the end time.
    #[inline(always)]
    pub(crate) fn step(&mut self) {
        let remaining = self.end_time - self.time;
        let dt = self.rule.step(self.maxima);
        let (dt, last) = if dt >= remaining {
            (remaining, true)
        } else {
            (dt, false)
        };
        self.maxima = if self.dynamics.softening > 0.0 {
            self.arrays
                .step_softened(dt, &self.dynamics, &mut self.events)
        } else {
            self.arrays.step(dt, &self.dynamics, &mut self.events)
        };
        self.time = if last { self.end_time } else { self.time + dt };
        self.steps += 1;
    }

    /// Energies of the current state.
    pub(crate) fn energies(&self) -> CodeEnergies {
        code_energies(&self.arrays.radius, &self.arrays.velocity, &self.dynamics)
    }

    /// A synchronised snapshot for the diagnostics.
    pub(crate) fn view(&self) -> View<'_> {
        View {
            time: self.time,
            steps: self.steps,
            radius: &self.arrays.radius,
            velocity: &self.arrays.velocity,
            id: &self.arrays.id,
            energies: self.energies(),
        }
    }

    /// Hands back the final state and counters.
    pub(crate) fn outcome(self) -> Outcome {
        Outcome {
            steps: self.steps,
            shell_steps: self.steps * self.arrays.len() as u64,
            crossings: self.events.crossings,
            reflections: self.events.reflections,
            radius: self.arrays.radius,
            velocity: self.arrays.velocity,
            id: self.arrays.id,
        }
    }
}

/// Σ m̃_j/r̃_j, Σ u_j², Σ r̃_j² over shells in radius order (m̃_j = (rank+1)/N).
pub(crate) fn shell_sums(radius: &[f64], velocity: &[f64]) -> [f64; 3] {
    let n = radius.len() as f64;
    let mut m_over_r = 0.0;
    let mut u2 = 0.0;
    let mut r2 = 0.0;
    let mut rank = 1.0;
    for (&r, &v) in radius.iter().zip(velocity) {
        m_over_r += rank / r;
        u2 += v * v;
        r2 += r * r;
        rank += 1.0;
    }
    [m_over_r / n, u2, r2]
}

/// [`shell_sums`] with the gravitational sum of thick shells of width w (w = 0: thin shells):
/// the pair energies of overlapping shells are those of the `soften` module.
pub(crate) fn softened_sums(radius: &[f64], velocity: &[f64], w: f64) -> [f64; 3] {
    let mut sums = shell_sums(radius, velocity);
    if w > 0.0 {
        sums[0] += soften::energy_correction(radius, w) / radius.len() as f64;
    }
    sums
}

/// The code energies of shells in radius order with synchronised velocities (thick-shell
/// pair energies where `d.softening` > 0).
pub(crate) fn code_energies(radius: &[f64], velocity: &[f64], d: &Dynamics) -> CodeEnergies {
    let [m_over_r, u2, r2] = softened_sums(radius, velocity, d.softening);
    let dm = d.shell_mass;
    // d.grav = K·Δm̃, so −K Δm̃ Σ m̃_j/r̃_j = −grav · Σ m̃_j/r̃_j.
    CodeEnergies {
        kinetic: 0.5 * dm * u2,
        gravitational: -d.grav * m_over_r,
        lambda: -0.5 * d.lambda * dm * r2,
    }
}

/// A synchronised snapshot of a system for the diagnostics.
pub(crate) struct View<'a> {
    pub time: f64,
    pub steps: u64,
    pub radius: &'a [f64],
    pub velocity: &'a [f64],
    pub id: &'a [u32],
    pub energies: CodeEnergies,
}

/// What a finished system hands back.
pub(crate) struct Outcome {
    pub steps: u64,
    pub shell_steps: u64,
    pub crossings: u64,
    pub reflections: u64,
    pub radius: Vec<f64>,
    pub velocity: Vec<f64>,
    pub id: Vec<u32>,
}
