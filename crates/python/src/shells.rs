//! `deltac.Shells`: the shell code's settings (App. C), the library's `ShellConfig`.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};

use deltac::{ShellConfig, Shortest, StepScheme};

use crate::helpers::{choice, number};
use deltac_runs::schema::ShellStart;

/// The run-file name of a config's start rule.
fn start_name(c: &ShellConfig) -> &'static str {
    match ShellStart::of(c.start) {
        ShellStart::Auto => "auto",
        ShellStart::T0 => "t0",
        ShellStart::Early => "early",
    }
}

/// Settings of the Lagrangian shell code (App. C); the defaults are the paper's.
///
/// ``count`` N_shells ≥ 2 (10⁴); ``safety`` the three step safety factors c_dyn = c_v = c_a
/// (10⁻⁴; ``safety_dyn``, ``safety_v``, ``safety_a`` set one apart), each in [1e-7, 0.1];
/// ``inner_radius`` the reflecting inner sphere R_in/𝔛_c in [1e-4, 0.1] (0.01); ``softening``
/// the shell thickness w/𝔛_c in [0, inner_radius] (0: thin shells; needs
/// ``steps="global"``); ``crossing_steps`` steps per overlap of crossing softened shells
/// (16); ``epsilon`` the floor of |ṽ| and |ã| in the step criteria (1e-10); ``energy_tolerance``
/// the largest tolerated relative energy drift (1e-3); ``steps`` ``"global"`` (the paper's)
/// or ``"block"`` (hierarchical block steps, faster for concentrated profiles); ``start``
/// ``"auto"`` (the paper's t₀ where it exists, else the early start at a = 10⁻³: the
/// result's ``shell_start`` says which), ``"t0"`` (t₀ only: an error without one) or
/// ``"early"``, as the run files' ``shells.start``. All dimensionless. Immutable, compared by
/// value, picklable.
#[pyclass(frozen, eq, module = "deltac", name = "Shells")]
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct PyShells {
    pub(crate) config: ShellConfig,
}

/// The pickle recipe of keyword-made values: `deltac._rebuild(cls, kwargs)`.
type Recipe<'py> = (Bound<'py, PyAny>, (Bound<'py, PyType>, Bound<'py, PyDict>));

impl PyShells {
    /// Settings from a dict of the same keywords (the package's former `shells=` form).
    pub(crate) fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<PyShells> {
        let cls = d.py().get_type::<PyShells>();
        let made = cls.call((), Some(d))?;
        Ok(made.cast::<PyShells>()?.get().clone())
    }
}

#[pymethods]
impl PyShells {
    #[new]
    #[pyo3(signature = (*, count=None, safety=None, safety_dyn=None, safety_v=None, safety_a=None, inner_radius=None, softening=None, crossing_steps=None, epsilon=None, energy_tolerance=None, steps=None, start=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        count: Option<&Bound<'_, PyAny>>,
        safety: Option<&Bound<'_, PyAny>>,
        safety_dyn: Option<&Bound<'_, PyAny>>,
        safety_v: Option<&Bound<'_, PyAny>>,
        safety_a: Option<&Bound<'_, PyAny>>,
        inner_radius: Option<&Bound<'_, PyAny>>,
        softening: Option<&Bound<'_, PyAny>>,
        crossing_steps: Option<&Bound<'_, PyAny>>,
        epsilon: Option<&Bound<'_, PyAny>>,
        energy_tolerance: Option<&Bound<'_, PyAny>>,
        steps: Option<&Bound<'_, PyAny>>,
        start: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let d = ShellConfig::default();
        let num = |name: &str, v: Option<&Bound<'_, PyAny>>, default: f64| match v {
            Some(v) if !v.is_none() => number(name, v),
            _ => Ok(default),
        };
        let count = match count {
            Some(c) if !c.is_none() => {
                let n = number("count", c)?;
                if !(n.fract() == 0.0 && n >= 2.0 && n <= f64::from(i32::MAX)) {
                    return Err(PyValueError::new_err(format!(
                        "count = {}: allowed a whole N_shells ≥ 2",
                        Shortest(n)
                    )));
                }
                n as usize
            }
            _ => d.count,
        };
        let common = num("safety", safety, d.safety_dyn)?;
        let steps = match steps {
            Some(s) if !s.is_none() => match choice("steps", s, &["global", "block"])? {
                "block" => StepScheme::Block,
                _ => StepScheme::Global,
            },
            _ => d.steps,
        };
        let start = match start {
            Some(s) if !s.is_none() => match choice("start", s, &["auto", "t0", "early"])? {
                "t0" => ShellStart::T0,
                "early" => ShellStart::Early,
                _ => ShellStart::Auto,
            },
            _ => ShellStart::Auto,
        };
        let config = ShellConfig {
            count,
            safety_dyn: num("safety_dyn", safety_dyn, common)?,
            safety_v: num("safety_v", safety_v, common)?,
            safety_a: num("safety_a", safety_a, common)?,
            inner_radius: num("inner_radius", inner_radius, d.inner_radius)?,
            softening: num("softening", softening, d.softening)?,
            crossing_steps: num("crossing_steps", crossing_steps, d.crossing_steps)?,
            epsilon: num("epsilon", epsilon, d.epsilon)?,
            energy_tolerance: num("energy_tolerance", energy_tolerance, d.energy_tolerance)?,
            steps,
            start: start.rule(),
            ..d
        };
        match config.validate() {
            Ok(()) => Ok(PyShells { config }),
            Err(deltac::ShellError::InvalidConfig {
                name,
                value,
                allowed,
            }) => {
                let apart = match name {
                    "safety_dyn" => safety_dyn.is_some(),
                    "safety_v" => safety_v.is_some(),
                    "safety_a" => safety_a.is_some(),
                    _ => true,
                };
                let name = if apart { name } else { "safety" };
                let allowed = if name == "softening" && value > 0.0 && steps == StepScheme::Block {
                    "softening needs steps = \"global\"".to_string()
                } else {
                    format!("allowed {allowed}")
                };
                Err(PyValueError::new_err(format!(
                    "{name} = {}: {allowed}",
                    Shortest(value)
                )))
            }
            Err(other) => Err(PyValueError::new_err(other.to_string())),
        }
    }

    /// The paper's settings (App. C): 10⁴ shells, safety 10⁻⁴, global steps.
    #[classmethod]
    fn paper(_cls: &Bound<'_, PyType>) -> Self {
        PyShells::default()
    }

    /// N_shells.
    #[getter]
    fn count(&self) -> usize {
        self.config.count
    }

    fn __repr__(&self) -> String {
        let c = &self.config;
        let s = |v: f64| Shortest(v).to_string();
        format!(
            "Shells(count={}, safety_dyn={}, safety_v={}, safety_a={}, inner_radius={}, softening={}, crossing_steps={}, epsilon={}, energy_tolerance={}, steps='{}', start='{}')",
            c.count,
            s(c.safety_dyn),
            s(c.safety_v),
            s(c.safety_a),
            s(c.inner_radius),
            s(c.softening),
            s(c.crossing_steps),
            s(c.epsilon),
            s(c.energy_tolerance),
            match c.steps {
                StepScheme::Global => "global",
                StepScheme::Block => "block",
            },
            start_name(c)
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Recipe<'py>> {
        let c = &slf.get().config;
        let py = slf.py();
        let kw = PyDict::new(py);
        kw.set_item("count", c.count)?;
        kw.set_item("safety_dyn", c.safety_dyn)?;
        kw.set_item("safety_v", c.safety_v)?;
        kw.set_item("safety_a", c.safety_a)?;
        kw.set_item("inner_radius", c.inner_radius)?;
        kw.set_item("softening", c.softening)?;
        kw.set_item("crossing_steps", c.crossing_steps)?;
        kw.set_item("epsilon", c.epsilon)?;
        kw.set_item("energy_tolerance", c.energy_tolerance)?;
        kw.set_item(
            "steps",
            match c.steps {
                StepScheme::Global => "global",
                StepScheme::Block => "block",
            },
        )?;
        kw.set_item("start", start_name(c))?;
        let rebuild = py.import("deltac")?.getattr("_rebuild")?;
        Ok((rebuild, (slf.get_type(), kw)))
    }
}
