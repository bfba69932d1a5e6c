//! The package's functions: Δ_c and every quantity of a collapse over broadcast arguments,
//! realistic halos, and the helpers (top-hat Δ_c, Bryan & Norman, the seed, the no-crossing
//! limit, the growth factor, concentrations, Watson et al.'s rescaling). Each reads its
//! arguments into the library's types, broadcasts them, and evaluates every element with
//! the process's shared `deltac::Evaluator` (see `worker`).

use std::sync::atomic::Ordering;

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat};
use rayon::prelude::*;

use deltac::{
    CollapseContext, Concentration, Error, HaloRequest, MassDefinition, Method, Outcome, Request,
    SeedChoice, ShellConfig, Stage,
};

use crate::cosmology::PyCosmology;
use crate::errors::{Failure, type_name};
use crate::helpers::choice;
use crate::params::{Broadcast, Reader, Values, array, index_text};
use crate::profiles::{ConcentrationOrValues, FinalKind, InitialKind, PyFinal, PyInitial};
use crate::results::{Collapse, Halo};
use crate::shells::PyShells;
use crate::worker::{self, Cancel};

/// The cosmology argument.
fn cosmology_arg(obj: &Bound<'_, PyAny>) -> PyResult<deltac::Cosmology> {
    obj.cast::<PyCosmology>()
        .map(|c| c.get().inner)
        .map_err(|_| {
            PyTypeError::new_err(format!(
                "cosmology: expected a deltac.Cosmology, got {}",
                type_name(obj)
            ))
        })
}

/// The seed rule argument.
fn seed_arg(obj: &Bound<'_, PyAny>) -> PyResult<SeedChoice> {
    Ok(match choice("seed", obj, &["exact", "fit"])? {
        "fit" => SeedChoice::Fit,
        _ => SeedChoice::Exact,
    })
}

/// The threads argument: a count ≥ 1, or `None` for the default.
fn threads_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
    match obj {
        Some(t) if !t.is_none() => {
            let n = crate::helpers::number("threads", t)?;
            if n.fract() == 0.0 && (1.0..=4096.0).contains(&n) {
                Ok(n as usize)
            } else {
                Err(PyValueError::new_err(format!(
                    "threads = {}: allowed a whole number from 1 to 4096 (default: \
                     RAYON_NUM_THREADS, else every core)",
                    deltac::Shortest(n)
                )))
            }
        }
        _ => Ok(worker::default_threads()),
    }
}

/// `reference` as "mean" (`true`) or "critical".
fn mean_reference(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    Ok(choice("reference", obj, &["critical", "mean"])? == "mean")
}

/// The library's error at element `flat` of a result of `shape`.
fn at(shape: &[usize], flat: usize) -> impl Fn(Error) -> Failure + '_ {
    move |error| Failure::Library {
        error: Box::new(error),
        index: index_text(shape, flat),
    }
}

/// Element-wise `f` over `n` elements, in the pool when the work runs in one; the first
/// element that fails (by index) is the error, and every element checks `cancel` first.
fn each<T: Send>(
    n: usize,
    cancel: &Cancel,
    f: impl Fn(usize) -> Result<T, Failure> + Sync,
) -> Result<Vec<T>, Failure> {
    let one = |i: usize| {
        if cancel.load(Ordering::Relaxed) {
            return Err(Failure::Cancelled);
        }
        f(i)
    };
    let results: Vec<Result<T, Failure>> = if rayon::current_thread_index().is_some() {
        (0..n).into_par_iter().map(one).collect()
    } else {
        (0..n).map(one).collect()
    };
    results.into_iter().collect()
}

/// `v`, or the string `d` where it is not given.
fn or_text<'py>(py: Python<'py>, v: Option<&Bound<'py, PyAny>>, d: &str) -> Bound<'py, PyAny> {
    v.cloned()
        .unwrap_or_else(|| pyo3::types::PyString::new(py, d).into_any())
}

/// The numbers of a result: a float for a scalar call, else an array of `shape`.
fn numbers(py: Python<'_>, values: &[f64], shape: &[usize]) -> PyResult<Py<PyAny>> {
    if shape.is_empty() {
        Ok(PyFloat::new(py, values[0]).into_any().unbind())
    } else {
        array(py, values, shape)
    }
}

/// One collapse call: the arguments in the library's types, broadcast.
struct CollapseCall {
    cosmology: deltac::Cosmology,
    seed: SeedChoice,
    method: Method,
    stage: Stage,
    shells: ShellConfig,
    z: Values,
    initial: InitialKind,
    final_: Option<FinalKind>,
    /// The broadcast shape.
    shape: Vec<usize>,
    /// Where each element reads z_c, then the initial and final parameters.
    readers: Vec<Reader>,
    /// The cap on the shell runs' estimated CPU seconds.
    max_cost: f64,
}

/// The default cap on a call's estimated shell-code CPU time, as the CLI's `--max-cost`.
const DEFAULT_MAX_COST: f64 = 3600.0;

/// The `max_cost` argument: CPU seconds > 0, default [`DEFAULT_MAX_COST`].
fn max_cost_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<f64> {
    match obj {
        Some(m) if !m.is_none() => {
            let v = crate::helpers::number("max_cost", m)?;
            if v > 0.0 {
                Ok(v)
            } else {
                Err(PyValueError::new_err(format!(
                    "max_cost = {}: allowed CPU seconds > 0 (default {DEFAULT_MAX_COST}; \
                     float(\"inf\") for no cap)",
                    deltac::Shortest(v)
                )))
            }
        }
        _ => Ok(DEFAULT_MAX_COST),
    }
}

impl CollapseCall {
    #[allow(clippy::too_many_arguments)]
    fn new(
        cosmology: &Bound<'_, PyAny>,
        z_c: &Bound<'_, PyAny>,
        initial: &Bound<'_, PyAny>,
        final_: Option<&Bound<'_, PyAny>>,
        method: &Bound<'_, PyAny>,
        seed: &Bound<'_, PyAny>,
        shells: Option<&Bound<'_, PyAny>>,
        stage: Stage,
        max_cost: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<CollapseCall> {
        let cosmology = cosmology_arg(cosmology)?;
        let z = Values::from_py("z_c", z_c)?;
        let initial = initial
            .cast::<PyInitial>()
            .map_err(|_| {
                PyTypeError::new_err(format!(
                    "initial: expected an initial profile (PowerLaw, TopHat, Peak, \
                     TableProfile), got {}",
                    type_name(initial)
                ))
            })?
            .get()
            .kind
            .clone();
        let final_ = match final_ {
            Some(f) if !f.is_none() => Some(
                f.cast::<PyFinal>()
                    .map_err(|_| {
                        PyTypeError::new_err(format!(
                            "final: expected a final profile (NFW, Einasto, Hernquist, \
                             TopHatHalo, TableHalo), got {}",
                            type_name(f)
                        ))
                    })?
                    .get()
                    .kind
                    .clone(),
            ),
            _ => None,
        };
        if stage == Stage::Virial && final_.is_none() {
            return Err(PyTypeError::new_err(
                "final: a final profile is needed for Δ_c (NFW, Einasto, Hernquist, \
                 TopHatHalo, TableHalo)",
            ));
        }
        if matches!(
            final_,
            Some(FinalKind::Nfw(crate::profiles::ConcentrationArg::Model(_)))
        ) && !matches!(initial, InitialKind::Peak { .. })
        {
            return Err(PyValueError::new_err(
                "final: NFW(concentration=\"diemer19\" or \"duffy08\") needs a Peak initial \
                 profile, whose mass is the halo's",
            ));
        }
        let method = match choice("method", method, &["auto", "energy", "analytic", "shells"])? {
            "energy" => Method::Energy,
            "analytic" => Method::Analytic,
            "shells" => Method::Shells,
            _ => Method::Auto,
        };
        let shells = match shells {
            Some(s) if !s.is_none() => {
                if let Ok(s) = s.cast::<PyShells>() {
                    s.get().config.clone()
                } else if let Ok(d) = s.cast::<PyDict>() {
                    PyShells::from_dict(d)?.config
                } else {
                    return Err(PyTypeError::new_err(format!(
                        "shells: expected a deltac.Shells, got {}",
                        type_name(s)
                    )));
                }
            }
            _ => ShellConfig::default(),
        };
        let mut args: Vec<(&str, &Values)> = vec![("z_c", &z)];
        args.extend(initial.params());
        if let Some(f) = &final_ {
            args.extend(f.params());
        }
        let Broadcast { shape, readers } = Broadcast::of(&args)?;
        Ok(CollapseCall {
            cosmology,
            seed: seed_arg(seed)?,
            method,
            stage,
            shells,
            z,
            initial,
            final_,
            shape,
            readers,
            max_cost: max_cost_arg(max_cost)?,
        })
    }

    /// Elements of the result.
    fn len(&self) -> usize {
        self.shape.iter().product()
    }

    /// Whether the call is long (see `worker`): several elements, a peak's ν solve or the
    /// shell code.
    fn long(&self) -> bool {
        self.len() > 1
            || matches!(self.initial, InitialKind::Peak { .. })
            || self.method.may_run_shells(self.stage)
    }

    /// Element `i`'s z_c and request.
    fn element(&self, i: usize, cancel: &Cancel) -> (f64, Request) {
        let read = |k: usize, v: &Values| v.values[self.readers[k].index(&self.shape, i)];
        let z = read(0, &self.z);
        let ip = self.initial.params();
        let iv: Vec<f64> = ip
            .iter()
            .enumerate()
            .map(|(k, (_, v))| read(1 + k, v))
            .collect();
        let final_profile = self.final_.as_ref().map(|f| {
            let fp = f.params();
            let fv: Vec<f64> = fp
                .iter()
                .enumerate()
                .map(|(k, (_, v))| read(1 + ip.len() + k, v))
                .collect();
            f.spec(&fv)
        });
        (
            z,
            Request {
                initial: self.initial.spec(&iv),
                final_profile,
                method: self.method,
                stage: self.stage,
                shells: self.shells.clone(),
                cancel: Some(cancel.clone()),
            },
        )
    }

    /// The shell runs the call makes and their estimated CPU seconds
    /// (`deltac::Evaluator::shell_cost`).
    fn cost(&self, cancel: &Cancel) -> Result<(usize, f64), Failure> {
        if !self.method.may_run_shells(self.stage) {
            return Ok((0, 0.0));
        }
        let eval = worker::evaluator();
        let costs = each(self.len(), cancel, |i| {
            let (z, request) = self.element(i, cancel);
            eval.context(&self.cosmology, z, self.seed)
                .and_then(|c| eval.shell_cost(&c, &request))
                .map_err(at(&self.shape, i))
        })?;
        let runs = costs.iter().flatten().count();
        let calibration = deltac::convergence::Calibration::this_machine();
        Ok((
            runs,
            costs.iter().flatten().map(|c| calibration.seconds(c)).sum(),
        ))
    }

    /// Every element's z_c and outcome through `keep`, once the shell runs' estimated cost
    /// is within the cap.
    fn evaluate<T: Send>(
        &self,
        cancel: &Cancel,
        keep: impl Fn(f64, Outcome) -> T + Sync,
    ) -> Result<Vec<T>, Failure> {
        let (runs, seconds) = self.cost(cancel)?;
        if seconds > self.max_cost {
            return Err(Failure::Value(format!(
                "estimated cost = {seconds:.0} CPU seconds ({runs} shell run(s)): above \
                 max_cost = {}; raise it (max_cost={:.0}), or use fewer shells or larger \
                 safety factors (Shells(count=…, safety=…))",
                deltac::Shortest(self.max_cost),
                (seconds * 1.2).ceil()
            )));
        }
        let eval = worker::evaluator();
        each(self.len(), cancel, |i| {
            let (z, request) = self.element(i, cancel);
            eval.evaluate(&self.cosmology, z, self.seed, &request)
                .map(|out| keep(z, out))
                .map_err(at(&self.shape, i))
        })
    }
}

/// Δ_c of a halo that collapses at redshift z_c (eq:delta_c_gen).
///
/// Δ_c = ρ̄_halo/ρ_c(z_c): the mean density inside R_vir over the *critical* density at
/// z_c (``reference="critical"``, the paper's convention), or over the mean matter density
/// Ω_m(z_c) ρ_c(z_c) (``reference="mean"``, Δ_c/Ω_m(z_c)). Dimensionless.
///
/// ``z_c`` ≥ 0 and every numeric parameter of the profiles (β, central ratio, mass,
/// smoothing, concentration, α) broadcast as NumPy does: a float for numbers, else an array
/// of the broadcast shape, evaluated on ``threads`` threads (default every core, or
/// ``RAYON_NUM_THREADS``) with the GIL released. ``method``: ``"auto"`` (default) and
/// ``"energy"`` give Δ_c from the energy identity (exact for every profile whose outer
/// shell is not crossed before turn-around: the total turn-around energy B is conserved
/// through shell crossing); ``"analytic"`` from the mapping's energies (no crossing) and
/// ``"shells"`` from the shell code of App. C (``shells``: a :class:`Shells`). ``seed``:
/// ``"exact"`` or the paper's fit ``"fit"`` (eq:fitting_di_ai).
///
/// Shell runs are estimated first (``estimate_cost``) and a call above ``max_cost`` CPU
/// seconds (default 3600, as the CLI's ``--max-cost``) is refused before any runs.
///
/// Raises ValueError naming the argument and element (``z_c[2] = -1: allowed z_c ≥ 0``),
/// :class:`CollapseError` (a ValueError) for a collapse without an answer, TypeError for an
/// argument of the wrong type, KeyboardInterrupt on Ctrl-C (shell runs stop within a step).
#[pyfunction]
#[pyo3(signature = (cosmology, z_c, initial, r#final, *, method=None, seed=None, reference=None, shells=None, threads=None, max_cost=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn delta_c<'py>(
    py: Python<'py>,
    cosmology: &Bound<'py, PyAny>,
    z_c: &Bound<'py, PyAny>,
    initial: &Bound<'py, PyAny>,
    r#final: &Bound<'py, PyAny>,
    method: Option<&Bound<'py, PyAny>>,
    seed: Option<&Bound<'py, PyAny>>,
    reference: Option<&Bound<'py, PyAny>>,
    shells: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    max_cost: Option<&Bound<'py, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let default = |v: Option<&Bound<'py, PyAny>>, d: &str| or_text(py, v, d);
    let call = CollapseCall::new(
        cosmology,
        z_c,
        initial,
        Some(r#final),
        &default(method, "auto"),
        &default(seed, "exact"),
        shells,
        Stage::Virial,
        max_cost,
    )?;
    let mean = mean_reference(&default(reference, "critical"))?;
    let threads = threads_arg(threads)?;
    let shape = call.shape.clone();
    let values = worker::run(py, call.long(), threads, move |cancel| {
        call.evaluate(cancel, |_, out| {
            out.delta_c
                .map_or(f64::NAN, |d| if mean { d.mean } else { d.critical })
        })
    })?;
    numbers(py, &values, &shape)
}

/// Every quantity of the collapse at z_c (arguments as :func:`delta_c`): a
/// :class:`Collapse`, its columns floats for a scalar call and arrays of the broadcast
/// shape otherwise. ``stage`` stops early: ``"profile"`` (the initial profile, the seed,
/// the no-crossing limit, a peak's ν), ``"turnaround"`` (also 𝒰_ta, 𝒦_ta, B; ``final`` may
/// be None) or ``"virial"`` (default: also R_vir/R_ta and Δ_c).
#[pyfunction]
#[pyo3(signature = (cosmology, z_c, initial, r#final=None, *, method=None, seed=None, stage=None, shells=None, threads=None, max_cost=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn collapse<'py>(
    py: Python<'py>,
    cosmology: &Bound<'py, PyAny>,
    z_c: &Bound<'py, PyAny>,
    initial: &Bound<'py, PyAny>,
    r#final: Option<&Bound<'py, PyAny>>,
    method: Option<&Bound<'py, PyAny>>,
    seed: Option<&Bound<'py, PyAny>>,
    stage: Option<&Bound<'py, PyAny>>,
    shells: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    max_cost: Option<&Bound<'py, PyAny>>,
) -> PyResult<Collapse> {
    let default = |v: Option<&Bound<'py, PyAny>>, d: &str| or_text(py, v, d);
    let stage_name = choice(
        "stage",
        &default(stage, "virial"),
        &["spectrum", "profile", "turnaround", "virial"],
    )?;
    let stage = match stage_name {
        "spectrum" => Stage::Spectrum,
        "profile" => Stage::Profile,
        "turnaround" => Stage::Turnaround,
        _ => Stage::Virial,
    };
    let call = CollapseCall::new(
        cosmology,
        z_c,
        initial,
        r#final,
        &default(method, "auto"),
        &default(seed, "exact"),
        shells,
        stage,
        max_cost,
    )?;
    let threads = threads_arg(threads)?;
    let shape = call.shape.clone();
    let rows = worker::run(py, call.long(), threads, move |cancel| {
        call.evaluate(cancel, |z, out| Collapse::row(z, &out))
    })?;
    Ok(Collapse {
        table: crate::results::Table::new(Collapse::NAMES, shape, stage_name, rows),
    })
}

/// The estimated CPU seconds (one core of the development machine; for the order of
/// magnitude) of the shell runs that :func:`collapse` with these arguments would make, and
/// how many: ``(seconds, runs)``. Nothing is simulated (a peak's profile is solved).
#[pyfunction]
#[pyo3(signature = (cosmology, z_c, initial, *, method=None, seed=None, stage=None, shells=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn estimate_cost<'py>(
    py: Python<'py>,
    cosmology: &Bound<'py, PyAny>,
    z_c: &Bound<'py, PyAny>,
    initial: &Bound<'py, PyAny>,
    method: Option<&Bound<'py, PyAny>>,
    seed: Option<&Bound<'py, PyAny>>,
    stage: Option<&Bound<'py, PyAny>>,
    shells: Option<&Bound<'py, PyAny>>,
) -> PyResult<(f64, usize)> {
    let default = |v: Option<&Bound<'py, PyAny>>, d: &str| or_text(py, v, d);
    let stage = match choice(
        "stage",
        &default(stage, "virial"),
        &["turnaround", "virial"],
    )? {
        "turnaround" => Stage::Turnaround,
        _ => Stage::Virial,
    };
    let call = CollapseCall::new(
        cosmology,
        z_c,
        initial,
        Some(&crate::profiles::top_hat_halo(py)?),
        &default(method, "shells"),
        &default(seed, "exact"),
        shells,
        stage,
        None,
    )?;
    let (runs, seconds) = worker::run(py, true, worker::default_threads(), move |cancel| {
        call.cost(cancel)
    })?;
    Ok((seconds, runs))
}

/// A realistic halo of mass ``mass`` (M_⊙/h, inside R_vir) collapsing at ``z``: the BBKS peak
/// of M on the Eisenstein & Hu spectrum (exact growth, smoothing ``smoothing_ratio`` M_f/M,
/// default 1e-5) whose turn-around energy B comes from the energy identity, virializing into
/// an NFW halo whose concentration is self-consistent with ``concentration`` —
/// ``"diemer19"`` (default, Diemer & Joyce 2019) or ``"duffy08"``: its c_200c at its own
/// M_200c is the relation's — or given as numbers. Returns a :class:`Halo` (``delta_c`` over
/// ρ_c(z), ``delta_c_mean``, ``concentration``, ``concentration_200c``, ``mass_200c_msun_h``,
/// ``nu``, ``inside_turnaround``). A halo that virializes beyond its turn-around radius, or
/// for which no concentration 0.5 ≤ c ≤ 100 is self-consistent, is outside the model:
/// ``outside="nan"`` (default) reports NaN for its numbers (``inside_turnaround`` False),
/// ``"raise"`` raises CollapseError, ``"keep"`` keeps the numbers of a halo beyond R_ta. ``mass``, ``z``,
/// ``smoothing_ratio`` and numeric concentrations broadcast.
#[pyfunction]
#[pyo3(signature = (cosmology, mass, z, *, concentration=None, smoothing_ratio=None, seed=None, outside=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn realistic(
    py: Python<'_>,
    cosmology: &Bound<'_, PyAny>,
    mass: &Bound<'_, PyAny>,
    z: &Bound<'_, PyAny>,
    concentration: Option<&Bound<'_, PyAny>>,
    smoothing_ratio: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
    outside: Option<&Bound<'_, PyAny>>,
    threads: Option<&Bound<'_, PyAny>>,
) -> PyResult<Halo> {
    let cosmology = cosmology_arg(cosmology)?;
    let mass = Values::from_py("mass", mass)?;
    let z = Values::from_py("z", z)?;
    let ratio = match smoothing_ratio {
        Some(r) if !r.is_none() => Values::from_py("smoothing_ratio", r)?,
        _ => Values::scalar(deltac::DEFAULT_SMOOTHING_RATIO),
    };
    let conc = match concentration {
        Some(c) if !c.is_none() => crate::profiles::concentration_of(c)?,
        _ => {
            ConcentrationOrValues::Model(Concentration::Model(deltac::ConcentrationModel::Diemer19))
        }
    };
    let seed = match seed {
        Some(s) => seed_arg(s)?,
        None => SeedChoice::Exact,
    };
    let outside = match outside {
        Some(o) => choice("outside", o, &["nan", "raise", "keep"])?,
        None => "nan",
    };
    let threads = threads_arg(threads)?;
    let mut args: Vec<(&str, &Values)> =
        vec![("mass", &mass), ("z", &z), ("smoothing_ratio", &ratio)];
    if let ConcentrationOrValues::Values(v) = &conc {
        args.push(("concentration", v));
    }
    let b = Broadcast::of(&args)?;
    let values: Vec<Values> = args.iter().map(|(_, v)| (*v).clone()).collect();
    let n = b.len();
    let out_shape = b.shape.clone();
    let rows = worker::run(py, true, threads, move |cancel| {
        let eval = worker::evaluator();
        each(n, cancel, |i| {
            let v = |k: usize| b.read(k, &values[k], i);
            let request = HaloRequest {
                mass_msun_h: v(0),
                z: v(1),
                smoothing_ratio: v(2),
                concentration: match &conc {
                    ConcentrationOrValues::Model(c) => *c,
                    ConcentrationOrValues::Values(_) => Concentration::Fixed(v(3)),
                },
                seed,
            };
            let halo = match eval.realistic_halo(&cosmology, &request) {
                Err(Error::Halo(deltac::HaloError::NoConcentration { .. }))
                    if outside != "raise" =>
                {
                    return Ok(Halo::without_concentration(v(0), v(1)));
                }
                other => other.map_err(at(&b.shape, i))?,
            };
            if outside == "raise" {
                halo.require_inside_turnaround(&request)
                    .map_err(at(&b.shape, i))?;
            }
            Ok(Halo::row(v(0), v(1), &halo, outside == "keep"))
        })
    })?;
    Ok(Halo {
        table: crate::results::Table::new(Halo::NAMES, out_shape, "virial", rows),
    })
}

/// The textbook top-hat Δ_c(z) over the critical density, exact (no fit): the exact seed,
/// (𝒰_ta, 𝒦_ta, 𝒰_ta^Λ) = (1, 0, 1) and (𝒰_vir, 𝒰_vir^Λ) = (1, 1) in eq:cubic_gen and
/// eq:delta_c_gen; 18π² in E-dS. ``z`` ≥ 0, number or array.
#[pyfunction]
pub(crate) fn top_hat_delta_c(
    py: Python<'_>,
    cosmology: &Bound<'_, PyAny>,
    z: &Bound<'_, PyAny>,
) -> PyResult<Py<PyAny>> {
    // The value every collapse context carries (`TopHatValues::delta_c`), without the rest
    // of the context.
    over_z(
        py,
        (cosmology, z),
        ("top_hat_delta_c", "z"),
        false,
        |c, z| {
            virial::delta_c_top_hat(c, z)
                .map_err(|e| Failure::Value(e.to_string().replace('\n', " ")))
        },
    )
}

/// (δ̄_i(0)/δ̄_i(R_i))_max (eq:t_ta_max): the largest central ratio whose shells do not
/// cross before turn-around at z_c (the analytic mapping's range). Dimensionless; ``z_c`` ≥ 0,
/// number or array.
#[pyfunction]
pub(crate) fn no_crossing_limit(
    py: Python<'_>,
    cosmology: &Bound<'_, PyAny>,
    z_c: &Bound<'_, PyAny>,
) -> PyResult<Py<PyAny>> {
    let limit = context_value(SeedChoice::Exact, CollapseContext::max_central_ratio);
    over_z(
        py,
        (cosmology, z_c),
        ("no_crossing_limit", "z_c"),
        false,
        limit,
    )
}

/// The seed δ̄_i(R_i)/a_i of a top-hat that collapses at z_c (linear, extrapolated to a → 0,
/// dimensionless): ``method="exact"`` from the exact collapse time, ``"fit"`` the paper's fit
/// (eq:fitting_di_ai). ``z_c`` ≥ 0, number or array.
#[pyfunction]
#[pyo3(signature = (cosmology, z_c, method=None))]
pub(crate) fn seed(
    py: Python<'_>,
    cosmology: &Bound<'_, PyAny>,
    z_c: &Bound<'_, PyAny>,
    method: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let choice = match method {
        Some(m) => match crate::helpers::choice("method", m, &["exact", "fit"])? {
            "fit" => SeedChoice::Fit,
            _ => SeedChoice::Exact,
        },
        None => SeedChoice::Exact,
    };
    let seed = context_value(choice, |c| c.seed().value());
    over_z(py, (cosmology, z_c), ("seed", "z_c"), false, seed)
}

/// Element-wise `f(cosmology, z)` of the function `what` over its argument `name` (a
/// redshift, number or array), on all cores for an array. `past` allows −1 < z < 0 (a fit,
/// the growth factor); otherwise z ≥ 0 (a collapse). `f` fails with a message
/// ([`Failure::Value`], given the element) or a library error.
fn over_z(
    py: Python<'_>,
    (cosmology, z): (&Bound<'_, PyAny>, &Bound<'_, PyAny>),
    (what, name): (&'static str, &'static str),
    past: bool,
    f: impl Fn(&deltac::Cosmology, f64) -> Result<f64, Failure> + Send + Sync + 'static,
) -> PyResult<Py<PyAny>> {
    let cosmology = cosmology_arg(cosmology)?;
    let z = Values::from_py(name, z)?;
    let shape = z.shape.clone();
    let n = z.values.len();
    let values = worker::run(py, n > 1, worker::default_threads(), move |cancel| {
        each(n, cancel, |i| {
            let zi = z.values[i];
            let index = index_text(&z.shape, i);
            let ok = zi.is_finite() && if past { zi > -1.0 } else { zi >= 0.0 };
            if !ok {
                let allowed = if past { "−1 < z < ∞" } else { "z ≥ 0" };
                return Err(Failure::Value(format!(
                    "{name}{index} = {}: allowed {}",
                    deltac::Shortest(zi),
                    allowed.replace('z', name)
                )));
            }
            f(&cosmology, zi).map_err(|e| match e {
                Failure::Library { error, .. } => Failure::Library { error, index },
                Failure::Value(m) => Failure::Value(format!(
                    "{what} ({name}{index} = {}): {m}",
                    deltac::Shortest(zi)
                )),
                other => other,
            })
        })
    })?;
    numbers(py, &values, &shape)
}

/// A value of the collapse context at z_c by the seed rule `seed`, for [`over_z`] (the
/// shared evaluator is taken once per call, not once per element).
fn context_value(
    seed: SeedChoice,
    value: fn(&CollapseContext) -> f64,
) -> impl Fn(&deltac::Cosmology, f64) -> Result<f64, Failure> + Send + Sync + 'static {
    let eval = worker::evaluator();
    move |cosmology, z| {
        eval.context(cosmology, z, seed)
            .map(|c| value(&c))
            .map_err(|error| Failure::Library {
                error: Box::new(error),
                index: String::new(),
            })
    }
}

/// Bryan & Norman's (1998, ApJ 495, 80) fit to the top-hat Δ_c over the critical density,
/// 18π² + 82x − 39x² (flat) or 18π² + 60x − 32x² (Ω_Λ = 0), x = Ω_m(z) − 1 (Colossus's
/// ``deltaVir``); ValueError in other cosmologies. ``z`` > −1, number or array.
#[pyfunction]
pub(crate) fn bryan_norman(
    py: Python<'_>,
    cosmology: &Bound<'_, PyAny>,
    z: &Bound<'_, PyAny>,
) -> PyResult<Py<PyAny>> {
    over_z(py, (cosmology, z), ("bryan_norman", "z"), true, |c, z| {
        virial::delta_c_bryan_norman(c, z).map_err(|e| Failure::Value(format!("not defined: {e}")))
    })
}

/// The exact linear growth factor D(z) = (5Ω_m/2) E(a) ∫₀^a da'/(a'E(a'))³ (Heath 1977),
/// normalised D → a as a → 0 (D = a = 1/(1+z) in E-dS). ``z`` > −1, number or array.
#[pyfunction]
pub(crate) fn growth(
    py: Python<'_>,
    cosmology: &Bound<'_, PyAny>,
    z: &Bound<'_, PyAny>,
) -> PyResult<Py<PyAny>> {
    over_z(py, (cosmology, z), ("growth", "z"), true, |c, z| {
        c.growth(1.0 / (1.0 + z))
            .map_err(|e| Failure::Value(e.to_string()))
    })
}

/// The NFW concentration of a relation at mass ``mass`` (M_⊙/h) and redshift ``z`` in the
/// mass definition ``mdef`` (Colossus's spellings: ``"200c"``, ``"vir"``, ``"500c"``,
/// ``"200m"``, any ``"<Δ>c"``/``"<Δ>m"``): ``model="diemer19"`` (Diemer & Joyce 2019, on
/// this cosmology's Eisenstein & Hu spectrum, as Colossus) or ``"duffy08"`` (Duffy et al.
/// 2008, full sample). Outside a model's native definitions the native mass is solved for
/// with the NFW conversion. ``mass`` and ``z`` broadcast.
#[pyfunction]
#[pyo3(signature = (cosmology, mass, z, model=None, mdef=None))]
pub(crate) fn concentration(
    py: Python<'_>,
    cosmology: &Bound<'_, PyAny>,
    mass: &Bound<'_, PyAny>,
    z: &Bound<'_, PyAny>,
    model: Option<&Bound<'_, PyAny>>,
    mdef: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let cosmology = cosmology_arg(cosmology)?;
    let mass = Values::from_py("mass", mass)?;
    let z = Values::from_py("z", z)?;
    let model: deltac::ConcentrationModel = match model {
        Some(m) => choice("model", m, &["diemer19", "duffy08"])?,
        None => "diemer19",
    }
    .parse()
    .map_err(|_| PyValueError::new_err("model: unknown"))?;
    let mdef_text = match mdef {
        Some(m) => crate::helpers::text("mdef", m)?,
        None => "200c".to_string(),
    };
    let mdef: MassDefinition = mdef_text.parse().map_err(|e: virial::VirialError| {
        PyValueError::new_err(format!("mdef = \"{mdef_text}\": {e}"))
    })?;
    let b = Broadcast::of(&[("mass", &mass), ("z", &z)])?;
    let n = b.len();
    let out_shape = b.shape.clone();
    let values = worker::run(py, n > 1, worker::default_threads(), move |cancel| {
        let spectrum = peaks::EisensteinHu::new(&cosmology, peaks::EhForm::Wiggles)
            .map_err(|e| Failure::Value(format!("power spectrum: {e}")))?;
        each(n, cancel, |i| {
            let (m, zi) = (b.read(0, &mass, i), b.read(1, &z, i));
            virial::concentration(model, &cosmology, &spectrum, m, zi, mdef).map_err(|e| {
                Failure::Value(format!(
                    "concentration (mass{} = {}, z = {}): {}",
                    index_text(&b.shape, i),
                    deltac::Shortest(m),
                    deltac::Shortest(zi),
                    e.to_string().replace('\n', " ")
                ))
            })
        })
    })?;
    numbers(py, &values, &out_shape)
}

/// Γ = f_Δ/f_178 (Watson et al. 2013, MNRAS 433, 1230, eqs. 13–15): the SO mass function at
/// overdensity Δ over that at Δ = 178 times the mean density, Γ = C(Δ)(Δ'/178)^d(z)
/// exp[p(1 − Δ'/178)/σ^q], Δ' = Δ over the mean matter density, C = exp[0.023(Δ'/178 − 1)],
/// d = −0.456 Ω_m(z) − 0.139, p = 0.072, q = 2.130 (the paper's fig:mass_func). ``delta``
/// Δ > 0 over the ``reference`` density (``"critical"`` or ``"mean"``), ``sigma`` σ(M, z) > 0,
/// ``z`` > −1; numbers or arrays, broadcast.
#[pyfunction]
#[pyo3(signature = (cosmology, delta, sigma, z, reference=None))]
pub(crate) fn watson_rescaling(
    py: Python<'_>,
    cosmology: &Bound<'_, PyAny>,
    delta: &Bound<'_, PyAny>,
    sigma: &Bound<'_, PyAny>,
    z: &Bound<'_, PyAny>,
    reference: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let cosmology = cosmology_arg(cosmology)?;
    let mean = match reference {
        Some(r) => mean_reference(r)?,
        None => false,
    };
    let (d, s, zv) = (
        Values::from_py("delta", delta)?,
        Values::from_py("sigma", sigma)?,
        Values::from_py("z", z)?,
    );
    let b = Broadcast::of(&[("delta", &d), ("sigma", &s), ("z", &zv)])?;
    let shape = b.shape.clone();
    let mut out = Vec::with_capacity(b.len());
    for i in 0..b.len() {
        let (di, si, zi) = (b.read(0, &d, i), b.read(1, &s, i), b.read(2, &zv, i));
        let overdensity = if mean {
            virial::Overdensity::Mean(di)
        } else {
            virial::Overdensity::Critical(di)
        };
        out.push(
            virial::watson_rescaling(&cosmology, overdensity, si, zi).map_err(|e| {
                PyValueError::new_err(format!(
                    "watson_rescaling (delta = {}, sigma = {}, z = {}{}): {}",
                    deltac::Shortest(di),
                    deltac::Shortest(si),
                    deltac::Shortest(zi),
                    if shape.is_empty() {
                        String::new()
                    } else {
                        format!(", element {}", index_text(&shape, i))
                    },
                    e.to_string().replace('\n', " ")
                ))
            })?,
        );
    }
    numbers(py, &out, &shape)
}

/// The thread count a call uses by default (``threads=None``): ``RAYON_NUM_THREADS`` if
/// set, else the cores this process may use.
#[pyfunction]
pub(crate) fn default_threads() -> usize {
    worker::default_threads()
}

/// Forgets every intermediate the package remembers between calls (collapse contexts, peak
/// solvers, turn-around energies; at most 10⁴ of each are kept). Numbers never change.
#[pyfunction]
pub(crate) fn clear_cache() {
    worker::clear();
}
