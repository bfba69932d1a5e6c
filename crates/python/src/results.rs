//! Results: `Collapse` (every quantity of a collapse) and `Halo` (a realistic halo), each a
//! table of typed columns over the call's broadcast shape. A column reads as `None` where
//! nothing was computed, a float (or bool, int, str) for a scalar call, and a NumPy array of
//! the shape otherwise (NaN where one element has no value).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple, PyType};

use deltac::{Outcome, RealisticHalo};

/// One value of a column.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Cell {
    /// Not computed for this element.
    None,
    /// A number.
    F(f64),
    /// A count.
    I(u64),
    /// A yes/no answer.
    B(bool),
    /// A name.
    S(String),
}

impl Cell {
    fn from_py(v: &Bound<'_, PyAny>) -> PyResult<Cell> {
        Ok(if v.is_none() {
            Cell::None
        } else if v.is_instance_of::<pyo3::types::PyBool>() {
            Cell::B(v.extract()?)
        } else if v.is_instance_of::<pyo3::types::PyInt>() {
            Cell::I(v.extract()?)
        } else if v.is_instance_of::<pyo3::types::PyString>() {
            Cell::S(v.extract()?)
        } else {
            Cell::F(v.extract()?)
        })
    }

    fn to_py(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(match self {
            Cell::None => py.None(),
            Cell::F(x) => x.into_pyobject(py)?.into_any().unbind(),
            Cell::I(n) => n.into_pyobject(py)?.into_any().unbind(),
            Cell::B(b) => b.into_pyobject(py)?.to_owned().into_any().unbind(),
            Cell::S(s) => s.into_pyobject(py)?.into_any().unbind(),
        })
    }
}

/// Columns over a shape, in a fixed order of names.
#[derive(Debug, Clone)]
pub(crate) struct Table {
    /// The call's broadcast shape (`[]`: a scalar call).
    pub(crate) shape: Vec<usize>,
    /// The stage the values come from.
    pub(crate) stage: String,
    /// Each column's cells, in the order of the result's names.
    pub(crate) columns: Vec<Vec<Cell>>,
}

impl Table {
    /// A table of `rows` (each a row of cells in `names`' order).
    pub(crate) fn new(
        names: &[&str],
        shape: Vec<usize>,
        stage: &str,
        rows: Vec<Vec<Cell>>,
    ) -> Table {
        let mut columns: Vec<Vec<Cell>> = vec![Vec::with_capacity(rows.len()); names.len()];
        for row in rows {
            for (c, cell) in row.into_iter().enumerate() {
                columns[c].push(cell);
            }
        }
        Table {
            shape,
            stage: stage.to_string(),
            columns,
        }
    }

    /// Column `k` as Python: `None` when nothing was computed, the value for a scalar call,
    /// else an array (float64 with NaN for missing numbers; bool; int64; object for names).
    pub(crate) fn get(&self, py: Python<'_>, k: usize) -> PyResult<Py<PyAny>> {
        let col = &self.columns[k];
        if col.iter().all(|c| *c == Cell::None) {
            return Ok(py.None());
        }
        if self.shape.is_empty() {
            return col[0].to_py(py);
        }
        let np = py.import("numpy")?;
        let shape = PyTuple::new(py, &self.shape)?;
        let complete = !col.contains(&Cell::None);
        let first = col.iter().find(|c| **c != Cell::None);
        let numbers = |col: &[Cell]| -> Vec<f64> {
            col.iter()
                .map(|c| match c {
                    Cell::F(x) => *x,
                    Cell::I(n) => *n as f64,
                    _ => f64::NAN,
                })
                .collect()
        };
        let (list, dtype): (Bound<'_, PyList>, &str) = match first {
            Some(Cell::F(_)) => (PyList::new(py, numbers(col))?, "float64"),
            Some(Cell::I(_)) if !complete => (PyList::new(py, numbers(col))?, "float64"),
            Some(first) => {
                let dtype = match first {
                    Cell::B(_) if complete => "bool",
                    Cell::I(_) => "int64",
                    _ => "object",
                };
                let items: PyResult<Vec<Py<PyAny>>> = col.iter().map(|c| c.to_py(py)).collect();
                (PyList::new(py, items?)?, dtype)
            }
            None => return Ok(py.None()),
        };
        Ok(np
            .call_method1("array", (list, dtype))?
            .call_method1("reshape", (shape,))?
            .unbind())
    }

    /// The pickle state: (shape, stage, columns as lists).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let cols: PyResult<Vec<Bound<'py, PyList>>> = self
            .columns
            .iter()
            .map(|col| {
                let cells: PyResult<Vec<Py<PyAny>>> = col.iter().map(|c| c.to_py(py)).collect();
                PyList::new(py, cells?)
            })
            .collect();
        PyTuple::new(
            py,
            [
                PyTuple::new(py, &self.shape)?.into_any(),
                self.stage.clone().into_pyobject(py)?.into_any(),
                PyList::new(py, cols?)?.into_any(),
            ],
        )
    }

    /// The table of a pickle state.
    fn from_state(
        shape: Vec<usize>,
        stage: String,
        columns: &Bound<'_, PyList>,
    ) -> PyResult<Table> {
        let columns: PyResult<Vec<Vec<Cell>>> = columns
            .iter()
            .map(|col| {
                col.try_iter()?
                    .map(|c| Cell::from_py(&c?))
                    .collect::<PyResult<Vec<Cell>>>()
            })
            .collect();
        Ok(Table {
            shape,
            stage,
            columns: columns?,
        })
    }
}

/// The methods every result class has, over its `table` and its column `NAMES`.
macro_rules! result_class {
    ($class:ident, $pyname:literal, $doc:literal, [$( $(#[doc = $fdoc:literal])* $field:ident ),* $(,)?]) => {
        #[doc = $doc]
        #[pyclass(frozen, module = "deltac", name = $pyname)]
        #[derive(Debug, Clone)]
        pub(crate) struct $class {
            pub(crate) table: Table,
        }

        impl $class {
            /// The column names, in order.
            pub(crate) const NAMES: &'static [&'static str] = &[$(stringify!($field)),*];
        }

        #[pymethods]
        impl $class {
            $(
                $(#[doc = $fdoc])*
                #[getter]
                fn $field(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
                    let k = Self::NAMES.iter().position(|n| *n == stringify!($field)).unwrap_or(0);
                    self.table.get(py, k)
                }
            )*

            /// The names of the columns, in order.
            #[classattr]
            fn columns() -> Vec<&'static str> {
                Self::NAMES.to_vec()
            }

            /// The stage the values come from (``"virial"``, ``"turnaround"``, ``"profile"``).
            #[getter]
            fn stage(&self) -> &str {
                &self.table.stage
            }

            /// The call's broadcast shape (``()`` for a scalar call).
            #[getter]
            fn shape(&self) -> Vec<usize> {
                self.table.shape.clone()
            }

            /// Every column that was computed, by name, in the documented order.
            fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                let d = PyDict::new(py);
                for (k, name) in Self::NAMES.iter().enumerate() {
                    let v = self.table.get(py, k)?;
                    if !v.is_none(py) {
                        d.set_item(name, v)?;
                    }
                }
                Ok(d)
            }

            /// The computed columns as a pandas ``DataFrame``, one row per element (C order).
            fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                let np = py.import("numpy")?;
                let d = self.as_dict(py)?;
                let flat = PyDict::new(py);
                for (k, v) in d.iter() {
                    flat.set_item(k, np.call_method1("ravel", (v,))?)?;
                }
                py.import("pandas")?.call_method1("DataFrame", (flat,))
            }

            /// The computed columns as an xarray ``Dataset`` over dimensions ``dim_0``, … of
            /// the call's shape.
            fn to_xarray<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                let dims: Vec<String> = (0..self.table.shape.len()).map(|d| format!("dim_{d}")).collect();
                let vars = PyDict::new(py);
                for (k, v) in self.as_dict(py)?.iter() {
                    vars.set_item(k, (PyTuple::new(py, &dims)?, v))?;
                }
                py.import("xarray")?.call_method1("Dataset", (vars,))
            }

            fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
                let d = self.as_dict(py)?;
                let shown: Vec<String> = ["z_c", "z", "mass", "method", "radius_ratio", "delta_c"]
                    .iter()
                    .filter_map(|k| d.get_item(k).ok().flatten().map(|v| (k, v)))
                    .map(|(k, v)| Ok(format!("{k}={}", v.repr()?)))
                    .collect::<PyResult<Vec<String>>>()?;
                Ok(format!("{}({})", $pyname, shown.join(", ")))
            }

            fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
                other.cast::<$class>().is_ok_and(|o| {
                    let o = o.get();
                    o.table.shape == self.table.shape
                        && o.table.stage == self.table.stage
                        && o.table.columns == self.table.columns
                })
            }

            #[classmethod]
            fn _from_state(
                _cls: &Bound<'_, PyType>,
                shape: Vec<usize>,
                stage: String,
                columns: &Bound<'_, PyList>,
            ) -> PyResult<Self> {
                Ok($class { table: Table::from_state(shape, stage, columns)? })
            }

            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
                let rebuild = slf.get_type().getattr("_from_state")?;
                Ok((rebuild, slf.get().table.state(slf.py())?))
            }

            fn __copy__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
                slf
            }

            fn __deepcopy__<'py>(slf: PyRef<'py, Self>, _memo: &Bound<'py, PyAny>) -> PyRef<'py, Self> {
                slf
            }
        }
    };
}

result_class!(
    Collapse,
    "Collapse",
    "Every quantity of a collapse (the outputs of `deltac run`'s results, typed): a column \
     is None where it was not computed (the stage was not reached, the profile is not a peak, \
     no shell code ran), a number for a scalar call, an array of the call's shape otherwise. \
     ``stage`` says how far the evaluation went; ``as_dict()``, ``to_pandas()`` and \
     ``to_xarray()`` convert it.",
    [
        /// z_c, the collapse redshift.
        z_c,
        /// The solver that gave 𝒰_ta, 𝒦_ta (``"energy"``: the identity alone, no split).
        method,
        /// δ̄_i(R_i)/a_i, the seed of a top-hat collapsing at z_c (dimensionless).
        seed,
        /// 𝔛_ta, the turn-around radius in units of (G M/H₀²)^{1/3} (eq:cubic_ta).
        x_ta,
        /// (δ̄_i(0)/δ̄_i(R_i))_max, the no-crossing limit at z_c (eq:t_ta_max).
        central_ratio_max,
        /// ζ (eq:zeta_gen), the Λ term of the virial theorem.
        zeta,
        /// Δ_c of the top-hat over the critical density, exact.
        delta_c_top_hat,
        /// R_vir/R_ta of the top-hat.
        radius_ratio_top_hat,
        /// Bryan & Norman's (1998) fit over the critical density (flat or Ω_Λ = 0).
        delta_c_bryan_norman,
        /// δ̄_i(0)/δ̄_i(R_i) of the profile used.
        central_ratio,
        /// σ_0 of the smoothing scale (peaks).
        sigma0,
        /// γ = σ_1²/(σ_2 σ_0) (peaks).
        gamma,
        /// r_* = √3 σ_1/σ_2, Mpc/h (peaks).
        r_star,
        /// R_f, the smoothing radius, Mpc/h (peaks).
        smoothing_radius_mpc_h,
        /// ν, the peak height.
        nu,
        /// θ(γν, γ) (peaks).
        theta,
        /// R_i,co, the comoving Lagrangian radius of M, Mpc/h (peaks).
        lagrangian_radius_mpc_h,
        /// 𝒰_ta, the potential energy at turn-around in units of the top-hat's.
        u_ta,
        /// 𝒦_ta, the kinetic energy at turn-around.
        k_ta,
        /// 𝒰_ta^Λ, the Λ potential at turn-around.
        u_ta_lambda,
        /// B = 𝒰_ta − 𝒦_ta + ζ𝒰_ta^Λ, the total turn-around energy Δ_c uses.
        binding,
        /// 𝒰_vir (eq:u_vir_gen).
        u_vir,
        /// 𝒰_vir^Λ.
        u_vir_lambda,
        /// R_vir/R_ta (eq:cubic_gen).
        radius_ratio,
        /// Δ_c over the critical density ρ_c(z_c) (eq:delta_c_gen).
        delta_c,
        /// Δ_c over the mean matter density, Δ_c/Ω_m(z_c).
        delta_c_mean,
        /// Δ_c of the energy identity beside a solver's own (methods analytic, shells).
        delta_c_identity,
        /// Δ_c of the shells' starting energy B₀ (shell runs).
        delta_c_start,
        /// A shell run's Δ_c error |E_N| + |E_c|, exact where the identity holds (issue 19):
        /// E_N = delta_c_start − delta_c_identity (the mass bins), E_c = delta_c −
        /// delta_c_start (the time integration).
        delta_c_error,
        /// E_N, the signed error of Δ_c from the mass bins.
        delta_c_error_shells,
        /// E_c, the signed error of Δ_c from the time step.
        delta_c_error_safety,
        /// Δ_c − E_N − E_c: the energy identity's Δ_c.
        delta_c_extrapolated,
        /// B₀, the shells' total energy at the start.
        binding_start,
        /// The NFW c = R_vir/r_s of a peak's halo, given or solved from a relation.
        halo_concentration,
        /// c_200c of the same NFW halo.
        concentration_200c,
        /// M_200c of the same NFW halo, M_⊙/h.
        mass_200c_msun_h,
        /// Whether the halo virializes inside its turn-around radius (outside: not a halo
        /// of the model).
        inside_turnaround,
        /// Watson et al.'s f_Δ/f_178 at the peak's mass and Δ_c, where Δ is in their range.
        mass_function_ratio,
        /// The same, where Δ_c/Ω_m(z) is outside Watson et al.'s calibrated range.
        mass_function_ratio_extrapolated,
        /// N_shells of a shell run.
        shells,
        /// Steps of a shell run (global steps plus block events).
        steps,
        /// max |E − E₀|/|E₀| of a shell run.
        energy_error,
        /// Whether the energy drift stayed within ``Shells.energy_tolerance``.
        energy_ok,
        /// Pairwise shell crossings.
        crossings,
        /// Bounces off the inner sphere.
        reflections,
        /// The start rule that applied: ``"bounce"`` (the paper's t₀) or ``"early"``.
        shell_start,
        /// The peak's ν_th (stage spectrum).
        nu_threshold,
    ]
);

impl Collapse {
    /// The row of one element: its z_c and outcome, in [`Collapse::NAMES`]' order.
    pub(crate) fn row(z_c: f64, out: &Outcome) -> Vec<Cell> {
        let f = |v: Option<f64>| v.map_or(Cell::None, Cell::F);
        let c = out.context.as_ref();
        let m = out.moments.as_ref();
        let pk = out.peak.as_ref();
        let ta = out.turnaround.as_ref();
        let vir = out.virial.as_ref();
        let s = out.shells.as_ref();
        let h = out.halo.as_ref();
        let mf = out.mass_function.as_ref();
        let dc = out.delta_c.as_ref();
        let split = match (dc, out.delta_c_identity, out.delta_c_start) {
            (Some(d), Some(identity), Some(start)) => Some(
                deltac::convergence::exact_delta_c_error(d.critical, identity, start),
            ),
            _ => None,
        };
        vec![
            Cell::F(z_c),
            out.solver
                .map_or(Cell::None, |s| Cell::S(s.name().to_string())),
            f(c.map(|c| c.seed.value())),
            f(c.map(|c| c.x_ta)),
            f(c.map(|c| c.max_central_ratio)),
            f(c.map(|c| c.zeta)),
            f(c.map(|c| c.top_hat.delta_c)),
            f(c.map(|c| c.top_hat.radius_ratio)),
            f(c.and_then(|c| c.top_hat.bryan_norman)),
            f(out.central_ratio),
            f(m.map(|m| m.sigma0)),
            f(m.map(|m| m.gamma)),
            f(m.map(|m| m.r_star)),
            f(m.map(|m| m.smoothing_radius)),
            f(pk.map(|p| p.nu)),
            f(pk.map(|p| p.theta)),
            f(pk.map(|p| p.lagrangian_radius_mpc_h)),
            f(ta.map(|e| e.potential)),
            f(ta.map(|e| e.kinetic)),
            f(ta.map(|e| e.lambda_potential)),
            f(out.binding),
            f(vir.map(|v| v.potential)),
            f(vir.map(|v| v.lambda_potential)),
            f(out.radius_ratio),
            f(dc.map(|d| d.critical)),
            f(dc.map(|d| d.mean)),
            f(out.delta_c_identity),
            f(out.delta_c_start),
            f(split.map(|e| e.error())),
            f(split.map(|e| e.shells_error)),
            f(split.map(|e| e.step_error)),
            f(split.map(|e| e.extrapolated())),
            f(s.map(|s| s.start_binding)),
            f(h.map(|h| h.concentration)),
            f(h.map(|h| h.concentration_200c)),
            f(h.map(|h| h.mass_200c_msun_h)),
            h.map_or(Cell::None, |h| Cell::B(h.inside_turnaround)),
            f(mf.filter(|w| w.in_calibrated_range).map(|w| w.ratio)),
            f(mf.filter(|w| !w.in_calibrated_range).map(|w| w.ratio)),
            s.map_or(Cell::None, |s| Cell::I(s.shells as u64)),
            s.map_or(Cell::None, |s| Cell::I(s.steps)),
            f(s.map(|s| s.energy_error)),
            s.map_or(Cell::None, |s| Cell::B(s.energy_ok())),
            s.map_or(Cell::None, |s| Cell::I(s.crossings)),
            s.map_or(Cell::None, |s| Cell::I(s.reflections)),
            s.map_or(Cell::None, |s| Cell::S(s.start_name().to_string())),
            f(out.averages.as_ref().map(|a| a.nu_threshold)),
        ]
    }
}

result_class!(
    Halo,
    "Halo",
    "A realistic halo (``deltac.realistic``): the Δ_c of the BBKS peak of mass M at z that \
     virializes into an NFW halo of its self-consistent (or given) concentration. Columns \
     as in :class:`Collapse`; ``inside_turnaround`` is False where the halo virializes beyond \
     its turn-around radius (outside the model; its numbers are NaN unless \
     ``outside=\"keep\"``).",
    [
        /// M, the halo's mass inside R_vir, M_⊙/h.
        mass,
        /// z, the collapse redshift.
        z,
        /// Δ_c over the critical density ρ_c(z).
        delta_c,
        /// Δ_c over the mean matter density, Δ_c/Ω_m(z).
        delta_c_mean,
        /// R_vir/R_ta (eq:cubic_gen).
        radius_ratio,
        /// The NFW c = R_vir/r_s at the halo's own Δ_c.
        concentration,
        /// c_200c of the same NFW profile.
        concentration_200c,
        /// M_200c of the same NFW profile, M_⊙/h.
        mass_200c_msun_h,
        /// ν, the peak height.
        nu,
        /// B, the total turn-around energy (energy identity).
        binding,
        /// Whether the halo is inside the model: it virializes inside its turn-around
        /// radius with a self-consistent concentration.
        inside_turnaround,
    ]
);

impl Halo {
    /// The row of one realistic halo; `keep`: report the numbers of a halo outside its
    /// turn-around radius (else NaN).
    pub(crate) fn row(mass: f64, z: f64, h: &RealisticHalo, keep: bool) -> Vec<Cell> {
        let ok = h.inside_turnaround || keep;
        let f = |v: f64| Cell::F(if ok { v } else { f64::NAN });
        vec![
            Cell::F(mass),
            Cell::F(z),
            f(h.delta_c.critical),
            f(h.delta_c.mean),
            f(h.radius_ratio),
            f(h.concentration),
            f(h.concentration_200c),
            f(h.mass_200c_msun_h),
            Cell::F(h.nu),
            Cell::F(h.binding),
            Cell::B(h.inside_turnaround),
        ]
    }

    /// The row of a mass for which no concentration is self-consistent: NaN, not inside.
    pub(crate) fn without_concentration(mass: f64, z: f64) -> Vec<Cell> {
        let mut row = vec![Cell::F(mass), Cell::F(z)];
        row.extend((2..Self::NAMES.len() - 1).map(|_| Cell::F(f64::NAN)));
        row.push(Cell::B(false));
        row
    }
}
