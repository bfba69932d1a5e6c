//! Initial conditions from the non-linear theory (App. C, "Initial Conditions").
//!
//! Shell j = 0 … N−1 carries the mass between x_{j−1} and x_j of the initial sphere, with
//! x_j³ = (j+1)/N: eq:m0_initial with eq:initial_z (x_0 = N^{−1/3}, m̃ = Δm̃ at the innermost
//! shell) puts shell j where m̃_0 = (j+1)Δm̃ = x³ (δ̄_i ≪ 1, so the mass inside x is x³). Its
//! force uses m̃_j = (j+1)/N, exactly the mass its analytic orbit (eq:eq_of_motion with seed
//! shape(x_j)·δ̄_i(R_i)/a_i) encloses, so before any crossing each shell follows its own
//! [`cosmo::ShellOrbit`] up to the integration error. At the start time each shell sits at
//! 𝔵_j(t) (the orbit's angle at that time), r̃_j = 𝔵_j x_j/𝔛_0 (eq:def_x, eq:delta_0), with
//! velocity ±(x_j/𝔛_0)√(d𝔵/dt̃)² (eq:v0_initial, with the curvature term kept; + before the
//! shell's own turn-around, − after).
//!
//! The inner sphere ([`crate::ShellConfig::inner_radius`]) has a fixed radius R_in = f·𝔛_c in
//! the units of 𝔛 (r = 𝔛 R_i/a_i), whatever the start: 𝔛_c is the outer shell's radius at
//! t_c, the collapse time of the centre (the orbit with seed central_ratio·seed), or at t_ta
//! where the centre collapses later (no crossing). App. C sets r̃_in = 0.01 in units of R₀,
//! the outer radius at its t₀; that t₀ depends on N (through x_0) and tends to t_c as x_0
//! falls, and 𝔛(t₀) = 𝔛_c within 2 % for the central-ratio-3 power law at N = 10⁴ (9 % for a
//! 10⁹ M_⊙/h peak, 24 % for a 10¹⁵ M_⊙/h one). In code units r̃_in = R_in/𝔛_0.
//!
//! Start time ([`StartRule`]): the paper's t₀ solves eq:t0_in = eq:t0_out with the fixed
//! R_in, i.e. the innermost shell, falling in after its turn-around, is at R_in while the
//! outer shell is at 𝔛_0; its velocity is then reflected (it bounces off the inner sphere).
//! t₀ exists iff the innermost shell turns around outside R_in and is back inside it (or
//! collapsed) by the outer turn-around t_ta. Otherwise the run starts when the background
//! has scale factor a_start (default 10⁻³), where every shell is still expanding and the
//! same orbits give the state; shells may then start inside the inner sphere, which only
//! stops inward motion (see [`crate::ShellConfig::inner_radius`]).

use cosmo::{Cosmology, ShellOrbit};
use profiles::InitialProfile;
use rayon::prelude::*;
use std::cell::Cell;

use crate::{ShellConfig, ShellError, StartRule};

/// Which start the run used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartKind {
    /// The paper's t₀: the innermost shell bounces off the inner sphere (eq:t0_in, eq:t0_out).
    Bounce,
    /// An earlier time given by scale factor or time, before any shell reaches r̃_in.
    Early,
}

/// The start of a run and the scales of its code units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartState {
    /// Which rule gave the start.
    pub kind: StartKind,
    /// H₀t₀, the start time.
    pub time: f64,
    /// 𝔛_0 = R₀a_i/R_i, the outer shell's radius at t₀ (eq:t0_out), the unit of r̃.
    #[doc(alias = "X_0")]
    pub outer_radius: f64,
    /// H₀t_ta, the outer shell's turn-around time (eq:t_ta_1): the end of the run.
    pub turnaround_time: f64,
    /// 𝔛_ta, the outer shell's turn-around radius (eq:cubic_ta).
    #[doc(alias = "X_ta")]
    pub turnaround_radius: f64,
    /// r̃_in = R_in/𝔛_0, the reflecting inner sphere in code units (r/R₀); may exceed the
    /// innermost shells' radii at an early start.
    pub inner_radius: f64,
}

/// The initial state: radii r̃ (ascending), velocities u = dr̃/dt̃ and the start.
#[derive(Debug, Clone)]
pub(crate) struct InitialState {
    pub radius: Vec<f64>,
    pub velocity: Vec<f64>,
    pub start: StartState,
}

/// x_j = ((j+1)/N)^{1/3}, the initial coordinate of shell j (eq:m0_initial, eq:initial_z).
pub(crate) fn shell_coordinate(j: usize, count: usize) -> f64 {
    ((j + 1) as f64 / count as f64).cbrt()
}

/// The orbit of shell j: seed shape(x_j)·δ̄_i(R_i)/a_i.
pub(crate) fn shell_orbit(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    x: f64,
) -> Result<ShellOrbit, ShellError> {
    let shape = profile.shape(x);
    if !(shape.is_finite() && shape > 0.0) {
        return Err(ShellError::BadProfile { x, shape });
    }
    Ok(ShellOrbit::new(cosmo, shape * seed)?)
}

/// Radius 𝔵 of an orbit at time t and whether it is past its own turn-around.
fn orbit_radius(orbit: &ShellOrbit, t: f64) -> Result<(f64, bool), ShellError> {
    let psi = orbit.angle_at_time(t)?;
    Ok((orbit.radius_at_angle(psi), psi > std::f64::consts::PI))
}

/// 𝔛_c, the outer orbit's radius at min(t_c(centre), t_ta): the unit of the inner sphere.
pub(crate) fn collapse_radius(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    outer: &ShellOrbit,
) -> Result<f64, ShellError> {
    let ratio = profile.central_ratio();
    if !(ratio.is_finite() && ratio > 0.0) {
        return Err(ShellError::BadProfile {
            x: 0.0,
            shape: ratio,
        });
    }
    let t_ta = outer.turnaround_time();
    // A centre no denser than the edge collapses after t_ta (or never).
    let t = if ratio > 1.0 {
        ShellOrbit::new(cosmo, ratio * seed)?
            .collapse_time()
            .min(t_ta)
    } else {
        t_ta
    };
    Ok(orbit_radius(outer, t)?.0)
}

/// Solves eq:t0_in with eq:t0_out for (t₀, 𝔛_0), or says why there is no solution.
///
/// With the innermost orbit at x_0 and the inner sphere at R_in (units of 𝔛), f(t) =
/// 𝔵_in(t)·x_0 − R_in decreases on the innermost shell's infall, so t₀ is bracketed by
/// [t_TA,in, min(t_c,in, t_ta)] and found by Brent's method.
fn bounce_time(
    inner: &ShellOrbit,
    outer: &ShellOrbit,
    x_inner: f64,
    sphere: f64,
) -> Result<(f64, f64), ShellError> {
    let t_ta = outer.turnaround_time();
    let lo = inner.turnaround_time();
    let hi = inner.collapse_time().min(t_ta);
    let failure: Cell<Option<ShellError>> = Cell::new(None);
    let f = |t: f64| -> f64 {
        let value = (|| -> Result<f64, ShellError> {
            let (x_in, _) = orbit_radius(inner, t)?;
            Ok(x_in * x_inner - sphere)
        })();
        match value {
            Ok(v) => v,
            Err(e) => {
                failure.set(Some(e));
                f64::NAN
            }
        }
    };
    let at_hi = f(hi);
    if let Some(e) = failure.take() {
        return Err(e);
    }
    let apex = inner.turnaround_radius() * x_inner;
    if lo < hi && apex <= sphere {
        return Err(ShellError::TurnsAroundInsideSphere {
            x_inner,
            turnaround_radius: apex,
            sphere_radius: sphere,
        });
    }
    if lo >= hi || at_hi > 0.0 {
        return Err(ShellError::NoCrossingStart {
            x_inner,
            radius_at_turnaround: at_hi + sphere,
            sphere_radius: sphere,
        });
    }
    let options = numerics::Brent {
        x_relative: 0.0,
        x_absolute: 4.0 * f64::EPSILON * t_ta,
        f_absolute: 4.0 * f64::EPSILON * t_ta,
        max_iterations: 200,
    };
    let t0 = numerics::brent(&f, lo, hi, options).map_err(|e| {
        ShellError::Cosmo(cosmo::CosmoError::NoConvergence {
            what: "shellsim start time t0 (eq:t0_in = eq:t0_out)",
            detail: format!("Brent on [{lo}, {hi}]: {e}"),
        })
    })?;
    if let Some(e) = failure.take() {
        return Err(e);
    }
    let (x0, _) = orbit_radius(outer, t0)?;
    Ok((t0, x0))
}

/// Where a run starts.
struct Start {
    kind: StartKind,
    /// H₀t₀.
    t0: f64,
    /// The outer shell's radius X₀ at t₀.
    x0: f64,
    /// The outer shell's turn-around time H₀t_ta.
    t_ta: f64,
    /// The outer shell's turn-around radius 𝔛_ta.
    x_ta: f64,
    /// The inner sphere's radius R_in = f·𝔛_c.
    sphere: f64,
}

/// Where a run of `config.count` shells with an inner sphere of `config.inner_radius`·𝔛_c
/// starts under `config.start` (see the module documentation). Cheap: two orbits and a
/// root, no shell states.
fn start(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    config: &ShellConfig,
) -> Result<Start, ShellError> {
    let outer = ShellOrbit::new(cosmo, seed)?;
    let t_ta = outer.turnaround_time();
    let sphere = config.inner_radius * collapse_radius(cosmo, profile, seed, &outer)?;
    let x_first = shell_coordinate(0, config.count);
    let inner = shell_orbit(cosmo, profile, seed, x_first)?;
    let early = |t: f64| -> Result<(StartKind, f64, f64), ShellError> {
        if !(t > 0.0 && t < t_ta) {
            return Err(ShellError::InvalidStart {
                h0_t: t,
                turnaround_time: t_ta,
                reason: "not between the big bang and the outer turn-around".into(),
            });
        }
        let (x0, _) = orbit_radius(&outer, t)?;
        Ok((StartKind::Early, t, x0))
    };
    let (kind, t0, x0) = match config.start {
        StartRule::Paper => {
            let (t, x) = bounce_time(&inner, &outer, x_first, sphere)?;
            (StartKind::Bounce, t, x)
        }
        StartRule::Auto { early_scale_factor } => {
            match bounce_time(&inner, &outer, x_first, sphere) {
                Ok((t, x)) => (StartKind::Bounce, t, x),
                Err(
                    ShellError::NoCrossingStart { .. } | ShellError::TurnsAroundInsideSphere { .. },
                ) => early(cosmo.age(early_scale_factor)?)?,
                Err(e) => return Err(e),
            }
        }
        StartRule::ScaleFactor(a) => early(cosmo.age(a)?)?,
        StartRule::Time(t) => early(t)?,
    };
    Ok(Start {
        kind,
        t0,
        x0,
        t_ta,
        x_ta: outer.turnaround_radius(),
        sphere,
    })
}

/// How a run of `config` on `profile` starts: at the paper's t₀ ([`StartKind::Bounce`]) or
/// early, as [`StartRule::Auto`] decides it (the early start adds the steps of its
/// expansion: the cost estimate needs to know).
///
/// # Errors
/// As the run's start: no t₀ under [`StartRule::Paper`], an invalid start time.
pub fn start_kind(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    config: &ShellConfig,
) -> Result<StartKind, ShellError> {
    start(cosmo, profile, seed, config).map(|s| s.kind)
}

/// Builds the initial state for `config.count` shells (see the module documentation).
pub(crate) fn initial_state(
    cosmo: &Cosmology,
    profile: &dyn InitialProfile,
    seed: f64,
    config: &ShellConfig,
) -> Result<InitialState, ShellError> {
    let count = config.count;
    let Start {
        kind,
        t0,
        x0,
        t_ta,
        x_ta,
        sphere,
    } = start(cosmo, profile, seed, config)?;
    let states: Vec<(f64, f64)> = (0..count)
        .into_par_iter()
        .map(|j| -> Result<(f64, f64), ShellError> {
            let x = shell_coordinate(j, count);
            let orbit = shell_orbit(cosmo, profile, seed, x)?;
            let scale = x / x0;
            if t0 > orbit.collapse_time() {
                return Err(ShellError::InvalidStart {
                    h0_t: t0,
                    turnaround_time: t_ta,
                    reason: format!(
                        "shell {j} (x = {x}) has collapsed at H0·t = {}",
                        orbit.collapse_time()
                    ),
                });
            }
            let (xr, infall) = orbit_radius(&orbit, t0)?;
            let speed = scale * orbit.velocity_squared(xr).sqrt();
            Ok((scale * xr, if infall { -speed } else { speed }))
        })
        .collect::<Result<_, _>>()?;
    let (mut radius, mut velocity): (Vec<f64>, Vec<f64>) = states.into_iter().unzip();
    let inner_radius = sphere / x0;
    if kind == StartKind::Bounce {
        // eq:t0_in puts the innermost shell on the inner sphere, just bouncing (App. C).
        radius[0] = radius[0].max(inner_radius);
        velocity[0] = velocity[0].abs();
    }
    // Shells inside the sphere at an early start are still expanding; one falling there has
    // passed its turn-around inside it, after the innermost shell's arrival.
    if let Some(j) = (0..count).find(|&j| radius[j] < inner_radius && velocity[j] < 0.0) {
        return Err(ShellError::InvalidStart {
            h0_t: t0,
            turnaround_time: t_ta,
            reason: format!(
                "shell {j} is falling inside the inner sphere (r/R0 = {} < {inner_radius})",
                radius[j]
            ),
        });
    }
    if let Some(j) = radius.windows(2).position(|w| w[1] < w[0]) {
        return Err(ShellError::CrossedAtStart {
            inner: j,
            outer: j + 1,
            r_inner: radius[j],
            r_outer: radius[j + 1],
        });
    }
    Ok(InitialState {
        radius,
        velocity,
        start: StartState {
            kind,
            time: t0,
            outer_radius: x0,
            turnaround_time: t_ta,
            turnaround_radius: x_ta,
            inner_radius,
        },
    })
}
