//! One resolved point through the `deltac` library, its outcome written into the point's
//! record. The library does the physics and shares contexts, solvers, profiles and
//! turn-around energies between the points of a run; this module only translates.

use std::path::PathBuf;
use std::time::Instant;

use deltac::{Error, Evaluator, Outcome, Request, ShellConfig};
use rayon::prelude::*;

use crate::convergence::{self, ConvergenceMode};
use crate::error::CliError;
use crate::output::{Record, Scalar};
use crate::resolve::{Convergence, Point};

/// The run a point belongs to, for messages, and its cost cap.
#[derive(Debug, Clone)]
pub struct Context {
    /// The run file.
    pub file: PathBuf,
    /// The CPU seconds (`--max-cost`) one point's refinement may spend beyond its first
    /// round, which the run's estimate counted (`shells.convergence = "refine"`).
    pub max_cost: f64,
}

/// The library's error as the CLI's, naming the run file and the point.
pub fn cli_error(ctx: &Context, index: usize, e: Error) -> CliError {
    match e {
        Error::Invalid {
            field,
            value,
            allowed,
        } => CliError::Invalid {
            file: ctx.file.clone(),
            key: field.run_file_key(),
            value,
            allowed,
        },
        other => {
            let what = match &other {
                Error::Physics { step, .. } => step.clone(),
                Error::Halo(_) => "realistic halo (final.concentration)".to_string(),
                _ => String::new(),
            };
            CliError::Physics {
                file: ctx.file.clone(),
                index,
                what,
                message: other.reason(),
            }
        }
    }
}

/// The library request of a point.
pub fn request(p: &Point) -> Request {
    Request {
        initial: p.initial.clone(),
        final_profile: p.final_.clone(),
        method: p.method,
        stage: p.stage,
        shells: p.shells.clone().unwrap_or_default(),
        cancel: None,
    }
}

/// Evaluates point `index` with `eval`: its outcome, or the error naming the point.
pub fn outcome(
    eval: &Evaluator,
    ctx: &Context,
    index: usize,
    p: &Point,
) -> Result<Outcome, CliError> {
    let cosmology = cosmo::Cosmology::new(p.cosmology).map_err(|e| CliError::Physics {
        file: ctx.file.clone(),
        index,
        what: format!(
            "cosmology (cosmology.omega_m = {}, cosmology.omega_lambda = {})",
            p.cosmology.omega_m, p.cosmology.omega_lambda
        ),
        message: e.to_string().replace('\n', " "),
    })?;
    eval.evaluate(&cosmology, p.z_c, p.seed, &request(p))
        .map_err(|e| cli_error(ctx, index, e))
}

/// Evaluates point `index` into its record (`inputs` and every output column, `seconds`
/// the wall time it took): with `shells.convergence = "refine"` and the shell code, the
/// refined run with its estimate and `refine_stop` ([`refined`]). Returns the outcome
/// the record reports too. Prints no warning: [`warn_energy`] of the outcome does.
///
/// # Errors
/// As [`outcome`] and [`record`].
pub fn evaluate(
    eval: &Evaluator,
    ctx: &Context,
    index: usize,
    p: &Point,
    inputs: Record,
) -> Result<(Outcome, Record, f64), CliError> {
    let started = Instant::now();
    let out = outcome(eval, ctx, index, p)?;
    let (out, rec) = match (p.convergence, &p.shells, &out.shells) {
        (Some(c), Some(config), Some(_)) if c.mode == ConvergenceMode::Refine => {
            refined(eval, ctx, index, p, config, c, inputs)?
        }
        _ => {
            let rec = shell_record(ctx, index, &out, p.shells.as_ref(), inputs)?;
            (out, rec)
        }
    };
    Ok((out, rec, started.elapsed().as_secs_f64()))
}

/// [`record`] without the warning, with `shell_safety` (the c_dyn of `config`) where the
/// shell code ran.
fn shell_record(
    ctx: &Context,
    index: usize,
    out: &Outcome,
    config: Option<&ShellConfig>,
    mut rec: Record,
) -> Result<Record, CliError> {
    if let (Some(c), Some(_)) = (config, &out.shells) {
        rec.set("shell_safety", Scalar::Num(c.safety_dyn));
    }
    checked(ctx, index, out, rec)
}

/// Why a refinement failed: the shell code's combination, or a point's evaluation.
enum RefineError {
    Shells(deltac::ShellError),
    Cli(CliError),
}

impl From<deltac::ShellError> for RefineError {
    fn from(e: deltac::ShellError) -> Self {
        RefineError::Shells(e)
    }
}

/// `shells.convergence = "refine"` on a shell point: `deltac::convergence::refine_with` over the
/// library's evaluator (so every run is remembered and shared), Δ_c as the pipeline gives it
/// the target. Returns the outcome of the last run and its record, with the estimate from its
/// two companions and `refine_stop`.
fn refined(
    eval: &Evaluator,
    ctx: &Context,
    index: usize,
    p: &Point,
    config: &ShellConfig,
    c: Convergence,
    inputs: Record,
) -> Result<(Outcome, Record), CliError> {
    let at = |config: &ShellConfig| -> Result<Outcome, RefineError> {
        let q = Point {
            shells: Some(config.clone()),
            ..p.clone()
        };
        outcome(eval, ctx, index, &q).map_err(RefineError::Cli)
    };
    let missing = |what: &str| {
        RefineError::Cli(CliError::Physics {
            file: ctx.file.clone(),
            index,
            what: "shells.convergence = \"refine\"".to_string(),
            message: format!("a shell run gave no {what}"),
        })
    };
    let cosmology = cosmo::Cosmology::new(p.cosmology).ok();
    let context = cosmology.and_then(|c| eval.context(&c, p.z_c, p.seed).ok());
    let spent = std::cell::Cell::new(0.0);
    let calibration = deltac::convergence::Calibration::this_machine();
    let affordable = |configs: &[&ShellConfig]| {
        let Some(context) = &context else {
            return false;
        };
        let round: f64 = configs
            .iter()
            .map(|c| {
                let r = Request {
                    shells: (*c).clone(),
                    ..request(p)
                };
                eval.shell_cost(context, &r)
                    .ok()
                    .flatten()
                    .map_or(0.0, |e| calibration.seconds(&e))
            })
            .sum();
        let fits = spent.get() + round <= ctx.max_cost;
        if fits {
            spent.set(spent.get() + round);
        }
        fits
    };
    let refinement = deltac::convergence::refine_with(
        config,
        &c.refine_options(),
        |configs| configs.par_iter().map(|c| at(c)).collect(),
        |o: &Outcome| {
            o.turnaround.unwrap_or(deltac::TurnaroundEnergies {
                potential: f64::NAN,
                kinetic: f64::NAN,
                lambda_potential: f64::NAN,
            })
        },
        |o| o.delta_c.map(|d| d.critical).ok_or_else(|| missing("Δ_c")),
        affordable,
    )
    .map_err(|e| match e {
        RefineError::Cli(e) => e,
        RefineError::Shells(e) => CliError::Physics {
            file: ctx.file.clone(),
            index,
            what: "shells.convergence = \"refine\"".to_string(),
            message: e.to_string(),
        },
    })?;
    let [shells, step] =
        deltac::convergence::companion_configs(&refinement.config).map_err(|e| {
            CliError::Physics {
                file: ctx.file.clone(),
                index,
                what: "shells.convergence = \"refine\"".to_string(),
                message: e.to_string(),
            }
        })?;
    let mut rec = shell_record(
        ctx,
        index,
        &refinement.run,
        Some(&refinement.config),
        inputs.clone(),
    )?;
    let fewer = shell_record(
        ctx,
        index,
        &refinement.fewer_shells,
        Some(&shells),
        inputs.clone(),
    )?;
    let larger = shell_record(ctx, index, &refinement.larger_step, Some(&step), inputs)?;
    convergence::add_estimate(&mut rec, &fewer, &larger, c.tolerance).map_err(|message| {
        CliError::Physics {
            file: ctx.file.clone(),
            index,
            what: "convergence estimate".to_string(),
            message,
        }
    })?;
    rec.set(
        "refine_stop",
        Scalar::text(deltac::convergence::stop_name(refinement.stop)),
    );
    Ok((refinement.run, rec))
}

/// Writes the outputs of `out` into `rec` (the point's input columns); warns on stderr when
/// a shell run's energy drift exceeds its tolerance (the `energy_ok` column says so too).
///
/// # Errors
/// A quantity that is NaN or infinite is never written: it is an error naming the point and
/// the column.
pub fn record(ctx: &Context, index: usize, out: &Outcome, rec: Record) -> Result<Record, CliError> {
    let rec = checked(ctx, index, out, rec)?;
    warn_energy(ctx, index, out);
    Ok(rec)
}

/// The warning of a shell run whose energy drift exceeds its tolerance, on stderr.
pub fn warn_energy(ctx: &Context, index: usize, out: &Outcome) {
    if let Some(s) = out.shells.as_ref().filter(|s| !s.energy_ok()) {
        eprintln!(
            "deltac: warning: {}: point {index}: shell-code energy error {:e} exceeds the tolerance {:e}",
            ctx.file.display(),
            s.energy_error,
            s.energy_tolerance
        );
    }
}

/// [`record`] without the warning.
fn checked(ctx: &Context, index: usize, out: &Outcome, rec: Record) -> Result<Record, CliError> {
    let rec = fill(out, rec);
    let bad = rec.iter().find_map(|(column, v)| match v {
        Scalar::Num(x) if !x.is_finite() => Some((column.to_string(), *x)),
        _ => None,
    });
    match bad {
        Some((column, x)) => Err(CliError::Physics {
            file: ctx.file.clone(),
            index,
            what: format!("output column `{column}`"),
            message: format!("the computed value is {x}, not a finite number"),
        }),
        None => Ok(rec),
    }
}

/// [`record`] without the finiteness check and the warning.
fn fill(out: &Outcome, mut rec: Record) -> Record {
    let num = Scalar::Num;
    if let Some(c) = &out.context {
        rec.set("seed", num(c.seed.value()));
        rec.set("x_ta", num(c.x_ta));
        rec.set("central_ratio_max", num(c.max_central_ratio));
        rec.set("zeta", num(c.zeta));
        rec.set("delta_c_top_hat", num(c.top_hat.delta_c));
        rec.set("radius_ratio_top_hat", num(c.top_hat.radius_ratio));
        rec.set(
            "delta_c_bryan_norman",
            c.top_hat.bryan_norman.map_or(Scalar::Null, num),
        );
    }
    if let Some(central) = out.central_ratio {
        rec.set("central_ratio", num(central));
    }
    if let Some(m) = &out.moments {
        rec.set("sigma0", num(m.sigma0));
        rec.set("gamma", num(m.gamma));
        rec.set("r_star", num(m.r_star));
        rec.set("smoothing_radius_mpc_h", num(m.smoothing_radius));
    }
    if let Some(pk) = &out.peak {
        rec.set("nu", num(pk.nu));
        rec.set("theta", num(pk.theta));
        rec.set("lagrangian_radius_mpc_h", num(pk.lagrangian_radius_mpc_h));
    }
    if let Some(a) = &out.averages {
        rec.set("nu_threshold", num(a.nu_threshold));
        rec.set("nu_mean", num(a.nu_mean));
        rec.set("nu_sigma", num(a.nu_sigma));
        rec.set("theta_mean", num(a.theta_mean));
        rec.set("theta_sigma", num(a.theta_sigma));
    }
    if let Some(solver) = out.solver {
        rec.set("method", Scalar::text(solver.name()));
    }
    if let Some(s) = &out.shells {
        rec.set("shells", Scalar::Int(s.shells as u64));
        rec.set("steps", Scalar::Int(s.steps));
        rec.set("energy_error", num(s.energy_error));
        rec.set("binding_start", num(s.start_binding));
        rec.set("crossings", Scalar::Int(s.crossings));
        rec.set("reflections", Scalar::Int(s.reflections));
        rec.set("shell_start", Scalar::text(s.start_name()));
        rec.set(
            "energy_ok",
            Scalar::text(if s.energy_ok() { "yes" } else { "no" }),
        );
    }
    if let Some(e) = &out.turnaround {
        rec.set("u_ta", num(e.potential));
        rec.set("k_ta", num(e.kinetic));
        rec.set("u_ta_lambda", num(e.lambda_potential));
    }
    if let Some(v) = &out.virial {
        rec.set("u_vir", num(v.potential));
        rec.set("u_vir_lambda", num(v.lambda_potential));
    }
    if let Some(b) = out.binding {
        rec.set("binding", num(b));
    }
    if let Some(d) = out.delta_c_identity {
        rec.set("delta_c_identity", num(d));
    }
    if let Some(d) = out.delta_c_start {
        rec.set("delta_c_start", num(d));
    }
    if let Some(h) = out.halo {
        rec.set("halo_concentration", num(h.concentration));
        rec.set("concentration_200c", num(h.concentration_200c));
        rec.set("mass_200c_msun_h", num(h.mass_200c_msun_h));
        let inside = if h.inside_turnaround { "yes" } else { "no" };
        rec.set("inside_turnaround", Scalar::text(inside));
    }
    if let Some(w) = out.mass_function {
        let column = if w.in_calibrated_range {
            "mass_function_ratio"
        } else {
            "mass_function_ratio_extrapolated"
        };
        rec.set(column, num(w.ratio));
    }
    if let Some(r) = out.radius_ratio {
        rec.set("radius_ratio", num(r));
    }
    if let Some(d) = out.delta_c {
        rec.set("delta_c", num(d.critical));
        rec.set("delta_c_mean", num(d.mean));
    }
    rec
}
