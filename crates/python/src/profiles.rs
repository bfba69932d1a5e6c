//! The profiles: immutable values over the library's `InitialSpec` and `FinalSpec`. Each
//! numeric parameter is a number or an array; a call broadcasts them with z_c and builds one
//! spec per element. Every element is checked by the library's own `validate` when the
//! profile is made, so a profile that exists is valid (the shell code's central-ratio bound,
//! which depends on the method, is checked by the call).

use std::hash::{Hash, Hasher};
use std::path::PathBuf;
use std::sync::Arc;

use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};

use deltac::{
    CentralRatio, Concentration, ConcentrationModel, FinalSpec, InitialSpec, Method, PeakSpec,
    Smoothing, SpectrumChoice, Stage,
};

use crate::errors::library_error;
use crate::helpers::{choice, column, text};
use crate::params::{Broadcast, Values, index_text};

/// A profile's numeric parameters, by argument name, in the order its spec reads them.
pub(crate) type Params<'a> = Vec<(&'static str, &'a Values)>;

/// What an initial profile is.
#[derive(Debug, Clone)]
pub(crate) enum InitialKind {
    /// A power law; `central_ratio` `None` is the no-crossing limit.
    PowerLaw {
        beta: Values,
        central_ratio: Option<Values>,
    },
    /// A uniform sphere.
    TopHat,
    /// A BBKS peak.
    Peak {
        mass: Values,
        /// The smoothing: `true` for M_f in M_⊙/h, `false` for M_f/M.
        smoothing: (bool, Values),
        /// The spectrum and the name it was given by (a file: its absolute path).
        spectrum: (SpectrumChoice, String),
        k_max: Option<Values>,
        growth: peaks::GrowthChoice,
    },
    /// A table, with its columns.
    Table(Arc<profiles::TabulatedInitial>, Arc<(Vec<f64>, Vec<f64>)>),
}

/// What a virialized profile is.
#[derive(Debug, Clone)]
pub(crate) enum FinalKind {
    /// NFW with a concentration or a relation.
    Nfw(ConcentrationArg),
    /// Einasto.
    Einasto {
        alpha: Values,
        concentration: Values,
    },
    /// Hernquist.
    Hernquist(Values),
    /// A uniform sphere.
    TopHat,
    /// A table, with its columns.
    Table(Arc<profiles::TabulatedFinal>, Arc<(Vec<f64>, Vec<f64>)>),
}

/// An NFW concentration: numbers, or a relation's name.
#[derive(Debug, Clone)]
pub(crate) enum ConcentrationArg {
    Values(Values),
    Model(ConcentrationModel),
}

impl InitialKind {
    /// The numeric parameters.
    pub(crate) fn params(&self) -> Params<'_> {
        match self {
            InitialKind::PowerLaw {
                beta,
                central_ratio,
            } => {
                let mut p = vec![("beta", beta)];
                if let Some(c) = central_ratio {
                    p.push(("central_ratio", c));
                }
                p
            }
            InitialKind::Peak {
                mass,
                smoothing,
                k_max,
                ..
            } => {
                let mut p = vec![
                    ("mass", mass),
                    (
                        if smoothing.0 {
                            "smoothing_mass"
                        } else {
                            "smoothing_ratio"
                        },
                        &smoothing.1,
                    ),
                ];
                if let Some(k) = k_max {
                    p.push(("k_max", k));
                }
                p
            }
            InitialKind::TopHat | InitialKind::Table(..) => Vec::new(),
        }
    }

    /// The spec of the element whose parameters are `v` (in [`Self::params`]'s order).
    pub(crate) fn spec(&self, v: &[f64]) -> InitialSpec {
        match self {
            InitialKind::PowerLaw { central_ratio, .. } => InitialSpec::PowerLaw {
                beta: v[0],
                central_ratio: match central_ratio {
                    Some(_) => CentralRatio::Value(v[1]),
                    None => CentralRatio::Max,
                },
            },
            InitialKind::TopHat => InitialSpec::TopHat,
            InitialKind::Peak {
                smoothing,
                spectrum,
                k_max,
                growth,
                ..
            } => InitialSpec::Peak(PeakSpec {
                mass_msun_h: Some(v[0]),
                smoothing: if smoothing.0 {
                    Smoothing::Mass(v[1])
                } else {
                    Smoothing::Ratio(v[1])
                },
                spectrum: spectrum.0.clone(),
                k_max_h_mpc: k_max.as_ref().map(|_| v[2]),
                growth: *growth,
            }),
            InitialKind::Table(t, _) => InitialSpec::Table(t.clone()),
        }
    }
}

impl FinalKind {
    /// The numeric parameters.
    pub(crate) fn params(&self) -> Params<'_> {
        match self {
            FinalKind::Nfw(ConcentrationArg::Values(c)) | FinalKind::Hernquist(c) => {
                vec![("concentration", c)]
            }
            FinalKind::Einasto {
                alpha,
                concentration,
            } => vec![("alpha", alpha), ("concentration", concentration)],
            FinalKind::Nfw(ConcentrationArg::Model(_))
            | FinalKind::TopHat
            | FinalKind::Table(..) => Vec::new(),
        }
    }

    /// The spec of the element whose parameters are `v` (in [`Self::params`]'s order).
    pub(crate) fn spec(&self, v: &[f64]) -> FinalSpec {
        match self {
            FinalKind::Nfw(ConcentrationArg::Values(_)) => FinalSpec::Nfw {
                concentration: v[0],
            },
            FinalKind::Nfw(ConcentrationArg::Model(model)) => {
                FinalSpec::NfwRelation { model: *model }
            }
            FinalKind::Hernquist(_) => FinalSpec::Hernquist {
                concentration: v[0],
            },
            FinalKind::Einasto { .. } => FinalSpec::Einasto {
                alpha: v[0],
                concentration: v[1],
            },
            FinalKind::TopHat => FinalSpec::TopHat,
            FinalKind::Table(t, _) => FinalSpec::Table(t.clone()),
        }
    }
}

/// The broadcast of a profile's own parameters, each element's spec checked by `check`; the
/// first failure names the argument and the element.
fn check_elements<S>(
    params: &Params<'_>,
    spec: impl Fn(&[f64]) -> S,
    check: impl Fn(&S) -> Result<(), deltac::Error>,
) -> PyResult<()> {
    let b = Broadcast::of(params)?;
    let mut vals = vec![0.0; params.len()];
    for i in 0..b.len() {
        for (k, (_, v)) in params.iter().enumerate() {
            vals[k] = b.read(k, v, i);
        }
        check(&spec(&vals)).map_err(|e| library_error(e, &index_text(&b.shape, i)))?;
    }
    Ok(())
}

/// The hash of a profile's kind name and parameters' bits.
fn params_hash(kind: &str, params: &Params<'_>, extra: &[u64]) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    kind.hash(&mut h);
    for (name, v) in params {
        name.hash(&mut h);
        v.bits().hash(&mut h);
    }
    extra.hash(&mut h);
    h.finish()
}

/// The base class of initial profiles δ̄_i(x)/δ̄_i(R_i): `PowerLaw`, `TopHat`, `Peak`,
/// `TableProfile`. Immutable, compared and hashed by value, picklable.
#[pyclass(frozen, subclass, module = "deltac", name = "InitialProfile")]
#[derive(Debug, Clone)]
pub(crate) struct PyInitial {
    pub(crate) kind: InitialKind,
}

/// The base class of virialized profiles ϱ(w): `NFW`, `Einasto`, `Hernquist`,
/// `TopHatHalo`, `TableHalo`. Immutable, compared and hashed by value, picklable.
#[pyclass(frozen, subclass, module = "deltac", name = "FinalProfile")]
#[derive(Debug, Clone)]
pub(crate) struct PyFinal {
    pub(crate) kind: FinalKind,
}

impl PyInitial {
    fn new(kind: InitialKind) -> PyResult<PyInitial> {
        check_elements(
            &kind.params(),
            |v| kind.spec(v),
            |s| s.validate(Method::Energy, Stage::Virial),
        )?;
        Ok(PyInitial { kind })
    }

    /// The constructor's arguments, for `repr` and pickling.
    fn args<'py>(&self, py: Python<'py>) -> PyResult<Vec<(&'static str, Py<PyAny>)>> {
        let v = |x: &Values| x.to_py(py);
        Ok(match &self.kind {
            InitialKind::PowerLaw {
                beta,
                central_ratio,
            } => vec![
                ("beta", v(beta)?),
                (
                    "central_ratio",
                    match central_ratio {
                        Some(c) => v(c)?,
                        None => PyString::new(py, "max").into_any().unbind(),
                    },
                ),
            ],
            InitialKind::TopHat => Vec::new(),
            InitialKind::Peak {
                mass,
                smoothing,
                spectrum,
                k_max,
                growth,
            } => {
                let none = || py.None();
                let (m, r) = if smoothing.0 {
                    (v(&smoothing.1)?, none())
                } else {
                    (none(), v(&smoothing.1)?)
                };
                vec![
                    ("mass", v(mass)?),
                    ("smoothing_mass", m),
                    ("smoothing_ratio", r),
                    (
                        "power_spectrum",
                        PyString::new(py, &spectrum.1).into_any().unbind(),
                    ),
                    (
                        "k_max",
                        match k_max {
                            Some(k) => v(k)?,
                            None => none(),
                        },
                    ),
                    (
                        "growth",
                        PyString::new(py, growth_name(*growth)).into_any().unbind(),
                    ),
                ]
            }
            InitialKind::Table(_, cols) => vec![
                ("x", crate::params::array(py, &cols.0, &[cols.0.len()])?),
                ("shape", crate::params::array(py, &cols.1, &[cols.1.len()])?),
            ],
        })
    }

    fn identity(&self) -> u64 {
        let extra: Vec<u64> = match &self.kind {
            InitialKind::Peak {
                spectrum, growth, ..
            } => {
                let mut h = std::collections::hash_map::DefaultHasher::new();
                spectrum.1.hash(&mut h);
                growth_name(*growth).hash(&mut h);
                vec![h.finish()]
            }
            InitialKind::PowerLaw { central_ratio, .. } => vec![u64::from(central_ratio.is_none())],
            InitialKind::Table(_, cols) => table_bits(cols),
            InitialKind::TopHat => Vec::new(),
        };
        params_hash(self.kind_name(), &self.kind.params(), &extra)
    }

    fn kind_name(&self) -> &'static str {
        match self.kind {
            InitialKind::PowerLaw { .. } => "PowerLaw",
            InitialKind::TopHat => "TopHat",
            InitialKind::Peak { .. } => "Peak",
            InitialKind::Table(..) => "TableProfile",
        }
    }

    fn same(&self, other: &PyInitial) -> bool {
        let eq_params = |a: &Params<'_>, b: &Params<'_>| {
            a.len() == b.len()
                && a.iter()
                    .zip(b)
                    .all(|(x, y)| x.0 == y.0 && x.1.bits() == y.1.bits())
        };
        match (&self.kind, &other.kind) {
            (InitialKind::Table(_, a), InitialKind::Table(_, b)) => table_bits(a) == table_bits(b),
            (
                InitialKind::Peak {
                    spectrum: s1,
                    growth: g1,
                    ..
                },
                InitialKind::Peak {
                    spectrum: s2,
                    growth: g2,
                    ..
                },
            ) => s1.1 == s2.1 && g1 == g2 && eq_params(&self.kind.params(), &other.kind.params()),
            (
                InitialKind::PowerLaw {
                    central_ratio: a, ..
                },
                InitialKind::PowerLaw {
                    central_ratio: b, ..
                },
            ) => a.is_none() == b.is_none() && eq_params(&self.kind.params(), &other.kind.params()),
            (InitialKind::TopHat, InitialKind::TopHat) => true,
            _ => false,
        }
    }
}

/// The bits of a table's two columns.
fn table_bits(cols: &(Vec<f64>, Vec<f64>)) -> Vec<u64> {
    cols.0
        .iter()
        .chain(std::iter::once(&f64::NAN))
        .chain(&cols.1)
        .map(|v| v.to_bits())
        .collect()
}

/// The name of a ν-solve growth choice.
fn growth_name(g: peaks::GrowthChoice) -> &'static str {
    match g {
        peaks::GrowthChoice::CarrollPressTurner => "carroll-press-turner",
        peaks::GrowthChoice::Exact => "exact",
    }
}

/// `Name(arg=value, …)`.
fn repr_of(py: Python<'_>, name: &str, args: Vec<(&'static str, Py<PyAny>)>) -> PyResult<String> {
    let parts: PyResult<Vec<String>> = args
        .into_iter()
        .map(|(k, v)| Ok(format!("{k}={}", v.bind(py).repr()?)))
        .collect();
    Ok(format!("{name}({})", parts?.join(", ")))
}

/// The pickle recipe `(type, args)` of a profile.
fn reduce<'py>(
    slf: &Bound<'py, PyAny>,
    args: Vec<(&'static str, Py<PyAny>)>,
) -> PyResult<(Bound<'py, pyo3::types::PyType>, Bound<'py, PyTuple>)> {
    let values: Vec<Py<PyAny>> = args.into_iter().map(|(_, v)| v).collect();
    Ok((slf.get_type(), PyTuple::new(slf.py(), values)?))
}

/// The methods both profile base classes have, over their `kind_name`, `args`, `identity`
/// and `same`: `repr`, value equality and hashing, pickling, copying and the broadcast shape.
macro_rules! value_methods {
    ($class:ident) => {
        #[pymethods]
        impl $class {
            fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
                repr_of(py, self.kind_name(), self.args(py)?)
            }
            fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
                other.cast::<$class>().is_ok_and(|o| self.same(o.get()))
            }
            fn __hash__(&self) -> u64 {
                self.identity()
            }
            #[allow(clippy::type_complexity)]
            fn __reduce__<'py>(
                slf: &Bound<'py, Self>,
            ) -> PyResult<(Bound<'py, pyo3::types::PyType>, Bound<'py, PyTuple>)> {
                reduce(slf.as_any(), slf.get().args(slf.py())?)
            }
            fn __copy__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
                slf
            }
            fn __deepcopy__<'py>(
                slf: PyRef<'py, Self>,
                _memo: &Bound<'py, PyAny>,
            ) -> PyRef<'py, Self> {
                slf
            }
            /// The broadcast shape of the profile's numeric parameters (`()` for numbers).
            #[getter]
            fn shape(&self) -> PyResult<Vec<usize>> {
                Broadcast::of(&self.kind.params()).map(|b| b.shape)
            }
        }
    };
}

value_methods!(PyInitial);

/// Initial profile δ̄_i(x)/δ̄_i(R_i) = 1 + (C − 1)(1 − x^β) (eq:initial_density_profile).
///
/// ``beta`` β > 0; ``central_ratio`` C = δ̄_i(0)/δ̄_i(R_i) ≥ 1, or ``"max"`` (default) for
/// the no-crossing limit at z_c (eq:t_ta_max), the most concentrated profile whose shells
/// do not cross before turn-around. Both dimensionless, numbers or arrays (broadcast).
#[pyclass(frozen, extends = PyInitial, module = "deltac", name = "PowerLaw")]
pub(crate) struct PowerLaw;

#[pymethods]
impl PowerLaw {
    #[new]
    #[pyo3(signature = (beta, central_ratio=None))]
    fn new(
        beta: &Bound<'_, PyAny>,
        central_ratio: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let beta = Values::from_py("beta", beta)?;
        let central_ratio = match central_ratio {
            None => None,
            Some(c) if c.is_instance_of::<PyString>() => {
                choice("central_ratio", c, &["max"])?;
                None
            }
            Some(c) => Some(Values::from_py("central_ratio", c)?),
        };
        let base = PyInitial::new(InitialKind::PowerLaw {
            beta,
            central_ratio,
        })?;
        Ok(PyClassInitializer::from(base).add_subclass(PowerLaw))
    }
    /// β.
    #[getter]
    fn beta(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<Py<PyAny>> {
        match &slf.as_super().kind {
            InitialKind::PowerLaw { beta, .. } => beta.to_py(py),
            _ => unreachable!("a PowerLaw's kind"),
        }
    }
    /// δ̄_i(0)/δ̄_i(R_i), or ``"max"``.
    #[getter]
    fn central_ratio(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<Py<PyAny>> {
        match &slf.as_super().kind {
            InitialKind::PowerLaw {
                central_ratio: Some(c),
                ..
            } => c.to_py(py),
            _ => Ok(PyString::new(py, "max").into_any().unbind()),
        }
    }
}

/// A uniform initial sphere (δ̄_i constant inside R_i): the textbook top-hat.
#[pyclass(frozen, extends = PyInitial, module = "deltac", name = "TopHat")]
pub(crate) struct TopHat;

#[pymethods]
impl TopHat {
    #[new]
    fn new() -> PyClassInitializer<Self> {
        PyClassInitializer::from(PyInitial {
            kind: InitialKind::TopHat,
        })
        .add_subclass(TopHat)
    }
}

/// The average profile of a BBKS peak of the Gaussian random field (App. B).
///
/// ``mass`` M, the halo's mass in M_⊙/h (M > 0); the smoothing scale as ``smoothing_mass``
/// M_f in M_⊙/h or ``smoothing_ratio`` M_f/M in [1e-10, 1) (exactly one; the paper's peaks
/// use 1e-4 to 1e-6); ``power_spectrum`` ``"eisenstein-hu"`` (default),
/// ``"eisenstein-hu-no-wiggle"``, ``"bbks"`` or a file of (k [h/Mpc], P [(Mpc/h)³])
/// renormalised to σ8; ``k_max`` the upper end of the k integrals in h/Mpc (default: the
/// spectrum's range); ``growth`` the growth factor of the ν solve, ``"carroll-press-turner"``
/// (the paper's) or ``"exact"``. Masses, the smoothing and ``k_max`` broadcast.
#[pyclass(frozen, extends = PyInitial, module = "deltac", name = "Peak")]
pub(crate) struct Peak;

#[pymethods]
impl Peak {
    #[new]
    #[pyo3(signature = (mass, smoothing_mass=None, smoothing_ratio=None, power_spectrum=None, k_max=None, growth=None))]
    fn new<'py>(
        mass: &Bound<'py, PyAny>,
        smoothing_mass: Option<&Bound<'py, PyAny>>,
        smoothing_ratio: Option<&Bound<'py, PyAny>>,
        power_spectrum: Option<&Bound<'py, PyAny>>,
        k_max: Option<&Bound<'py, PyAny>>,
        growth: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let given = |v: Option<&Bound<'py, PyAny>>| v.filter(|v| !v.is_none()).cloned();
        let mass = Values::from_py("mass", mass)?;
        let smoothing = match (given(smoothing_mass), given(smoothing_ratio)) {
            (Some(m), None) => (true, Values::from_py("smoothing_mass", &m)?),
            (None, Some(r)) => (false, Values::from_py("smoothing_ratio", &r)?),
            (Some(_), Some(_)) => {
                return Err(PyValueError::new_err(
                    "smoothing_mass, smoothing_ratio: give one, not both",
                ));
            }
            (None, None) => {
                return Err(PyValueError::new_err(
                    "smoothing_mass, smoothing_ratio: a peak needs one (the paper's: \
                     smoothing_ratio = 1e-4 to 1e-6)",
                ));
            }
        };
        let spectrum = match given(power_spectrum) {
            None => (SpectrumChoice::EisensteinHu, "eisenstein-hu".to_string()),
            Some(p) => {
                let name = text("power_spectrum", &p)?;
                match SpectrumChoice::embedded(&name) {
                    Some(s) => (s, name),
                    None => spectrum_file(&name)?,
                }
            }
        };
        let k_max = given(k_max)
            .map(|k| Values::from_py("k_max", &k))
            .transpose()?;
        let growth = match given(growth) {
            None => peaks::GrowthChoice::CarrollPressTurner,
            Some(g) => {
                let name = choice("growth", &g, deltac::GROWTH_CHOICES)?;
                deltac::growth_choice(name).unwrap_or(peaks::GrowthChoice::CarrollPressTurner)
            }
        };
        let base = PyInitial::new(InitialKind::Peak {
            mass,
            smoothing,
            spectrum,
            k_max,
            growth,
        })?;
        Ok(PyClassInitializer::from(base).add_subclass(Peak))
    }
    /// M, M_⊙/h.
    #[getter]
    fn mass(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<Py<PyAny>> {
        match &slf.as_super().kind {
            InitialKind::Peak { mass, .. } => mass.to_py(py),
            _ => unreachable!("a Peak's kind"),
        }
    }
}

/// A power-spectrum table read from `name` (relative to the current directory).
fn spectrum_file(name: &str) -> PyResult<(SpectrumChoice, String)> {
    let path = std::path::absolute(PathBuf::from(name)).unwrap_or_else(|_| PathBuf::from(name));
    if !path.is_file() {
        return Err(PyFileNotFoundError::new_err(format!(
            "power_spectrum = \"{name}\": no such file (or one of \"eisenstein-hu\", \
             \"eisenstein-hu-no-wiggle\", \"bbks\")"
        )));
    }
    let table = peaks::TabulatedSpectrum::from_file(&path).map_err(|e| {
        PyValueError::new_err(format!(
            "power_spectrum = \"{name}\": {}",
            e.to_string().replace('\n', " ")
        ))
    })?;
    Ok((
        SpectrumChoice::Table(Arc::new(table)),
        path.to_string_lossy().into_owned(),
    ))
}

/// A tabulated initial profile: ``x`` = r/R_i from 0 to 1 and ``shape`` = δ̄_i(x)/δ̄_i(R_i)
/// (1 at x = 1, non-increasing), monotone cubic interpolation between points.
#[pyclass(frozen, extends = PyInitial, module = "deltac", name = "TableProfile")]
pub(crate) struct TableProfile;

#[pymethods]
impl TableProfile {
    #[new]
    fn new(x: &Bound<'_, PyAny>, shape: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let cols = (column("x", x)?, column("shape", shape)?);
        let table = profiles::TabulatedInitial::from_points(cols.0.clone(), cols.1.clone())
            .map_err(|e| {
                PyValueError::new_err(format!(
                    "TableProfile(x, shape): {}",
                    e.to_string().replace('\n', " ")
                ))
            })?;
        let base = PyInitial {
            kind: InitialKind::Table(Arc::new(table), Arc::new(cols)),
        };
        Ok(PyClassInitializer::from(base).add_subclass(TableProfile))
    }
}

impl PyFinal {
    fn new(kind: FinalKind) -> PyResult<PyFinal> {
        check_elements(&kind.params(), |v| kind.spec(v), FinalSpec::validate)?;
        Ok(PyFinal { kind })
    }

    fn kind_name(&self) -> &'static str {
        match self.kind {
            FinalKind::Nfw(_) => "NFW",
            FinalKind::Einasto { .. } => "Einasto",
            FinalKind::Hernquist(_) => "Hernquist",
            FinalKind::TopHat => "TopHatHalo",
            FinalKind::Table(..) => "TableHalo",
        }
    }

    fn args(&self, py: Python<'_>) -> PyResult<Vec<(&'static str, Py<PyAny>)>> {
        Ok(match &self.kind {
            FinalKind::Nfw(ConcentrationArg::Values(c)) | FinalKind::Hernquist(c) => {
                vec![("concentration", c.to_py(py)?)]
            }
            FinalKind::Nfw(ConcentrationArg::Model(m)) => vec![(
                "concentration",
                PyString::new(py, m.name()).into_any().unbind(),
            )],
            FinalKind::Einasto {
                alpha,
                concentration,
            } => vec![
                ("alpha", alpha.to_py(py)?),
                ("concentration", concentration.to_py(py)?),
            ],
            FinalKind::TopHat => Vec::new(),
            FinalKind::Table(_, cols) => vec![
                ("w", crate::params::array(py, &cols.0, &[cols.0.len()])?),
                (
                    "density",
                    crate::params::array(py, &cols.1, &[cols.1.len()])?,
                ),
            ],
        })
    }

    fn identity(&self) -> u64 {
        let extra = match &self.kind {
            FinalKind::Nfw(ConcentrationArg::Model(m)) => vec![m.name().len() as u64 + 1],
            FinalKind::Table(_, cols) => table_bits(cols),
            _ => Vec::new(),
        };
        params_hash(self.kind_name(), &self.kind.params(), &extra)
    }

    fn same(&self, other: &PyFinal) -> bool {
        match (&self.kind, &other.kind) {
            (FinalKind::Table(_, a), FinalKind::Table(_, b)) => table_bits(a) == table_bits(b),
            (
                FinalKind::Nfw(ConcentrationArg::Model(a)),
                FinalKind::Nfw(ConcentrationArg::Model(b)),
            ) => a == b,
            _ => {
                let (a, b) = (self.kind.params(), other.kind.params());
                self.kind_name() == other.kind_name()
                    && a.len() == b.len()
                    && a.iter()
                        .zip(&b)
                        .all(|(x, y)| x.0 == y.0 && x.1.bits() == y.1.bits())
                    && matches!(
                        (&self.kind, &other.kind),
                        (
                            FinalKind::Nfw(ConcentrationArg::Values(_)),
                            FinalKind::Nfw(ConcentrationArg::Values(_))
                        ) | (FinalKind::Einasto { .. }, FinalKind::Einasto { .. })
                            | (FinalKind::Hernquist(_), FinalKind::Hernquist(_))
                            | (FinalKind::TopHat, FinalKind::TopHat)
                    )
            }
        }
    }
}

value_methods!(PyFinal);

/// A concentration argument: numbers, or a relation's name (NFW only).
fn concentration_arg(obj: &Bound<'_, PyAny>, relations: bool) -> PyResult<ConcentrationArg> {
    if relations && obj.is_instance_of::<PyString>() {
        let name = choice("concentration", obj, &["diemer19", "duffy08"])?;
        let model: ConcentrationModel = name
            .parse()
            .map_err(|_| PyValueError::new_err(format!("concentration = \"{name}\"")))?;
        return Ok(ConcentrationArg::Model(model));
    }
    Values::from_py("concentration", obj).map(ConcentrationArg::Values)
}

/// Navarro–Frenk–White halo ϱ ∝ 1/[cw(1 + cw)²] (eq:u_vir_nfw).
///
/// ``concentration`` c = R_vir/r_s at the halo's own Δ_c (0 < c ≤ 100; simulated halos
/// 3–30), a number or an array, or a concentration–mass relation, ``"diemer19"`` or
/// ``"duffy08"``: then c is solved so that the halo's c_200c is the relation's at its own
/// M_200c (needs a :class:`Peak`, whose mass is the halo's).
#[pyclass(frozen, extends = PyFinal, module = "deltac", name = "NFW")]
pub(crate) struct Nfw;

#[pymethods]
impl Nfw {
    #[new]
    fn new(concentration: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let base = PyFinal::new(FinalKind::Nfw(concentration_arg(concentration, true)?))?;
        Ok(PyClassInitializer::from(base).add_subclass(Nfw))
    }
    /// c, or the relation's name.
    #[getter]
    fn concentration(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<Py<PyAny>> {
        match &slf.as_super().kind {
            FinalKind::Nfw(ConcentrationArg::Values(c)) => c.to_py(py),
            FinalKind::Nfw(ConcentrationArg::Model(m)) => {
                Ok(PyString::new(py, m.name()).into_any().unbind())
            }
            _ => unreachable!("an NFW's kind"),
        }
    }
}

/// Einasto halo ϱ ∝ exp[−(2/α)((cw)^α − 1)]: shape ``alpha`` 0.05 ≤ α ≤ 1 (simulated halos
/// 0.12–0.3), ``concentration`` 0 < c ≤ 100; numbers or arrays (broadcast).
#[pyclass(frozen, extends = PyFinal, module = "deltac", name = "Einasto")]
pub(crate) struct Einasto;

#[pymethods]
impl Einasto {
    #[new]
    fn new(
        alpha: &Bound<'_, PyAny>,
        concentration: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let alpha = Values::from_py("alpha", alpha)?;
        let concentration = Values::from_py("concentration", concentration)?;
        let base = PyFinal::new(FinalKind::Einasto {
            alpha,
            concentration,
        })?;
        Ok(PyClassInitializer::from(base).add_subclass(Einasto))
    }
}

/// Hernquist halo ϱ ∝ 1/[cw(1 + cw)³] with ``concentration`` 0 < c ≤ 100 (number or array).
#[pyclass(frozen, extends = PyFinal, module = "deltac", name = "Hernquist")]
pub(crate) struct Hernquist;

#[pymethods]
impl Hernquist {
    #[new]
    fn new(concentration: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let c = Values::from_py("concentration", concentration)?;
        let base = PyFinal::new(FinalKind::Hernquist(c))?;
        Ok(PyClassInitializer::from(base).add_subclass(Hernquist))
    }
}

/// A uniform virialized sphere (𝒰_vir = 𝒰_vir^Λ = 1): the textbook Δ_c.
#[pyclass(frozen, extends = PyFinal, module = "deltac", name = "TopHatHalo")]
pub(crate) struct TopHatHalo;

#[pymethods]
impl TopHatHalo {
    #[new]
    fn new() -> PyClassInitializer<Self> {
        PyClassInitializer::from(PyFinal {
            kind: FinalKind::TopHat,
        })
        .add_subclass(TopHatHalo)
    }
}

/// A tabulated virialized profile: ``w`` = r/R_vir in (0, 1] and ``density`` ϱ(w), the
/// density over the halo's mean density.
#[pyclass(frozen, extends = PyFinal, module = "deltac", name = "TableHalo")]
pub(crate) struct TableHalo;

#[pymethods]
impl TableHalo {
    #[new]
    fn new(w: &Bound<'_, PyAny>, density: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let cols = (column("w", w)?, column("density", density)?);
        let table =
            profiles::TabulatedFinal::from_points(cols.0.clone(), cols.1.clone()).map_err(|e| {
                PyValueError::new_err(format!(
                    "TableHalo(w, density): {}",
                    e.to_string().replace('\n', " ")
                ))
            })?;
        let base = PyFinal {
            kind: FinalKind::Table(Arc::new(table), Arc::new(cols)),
        };
        Ok(PyClassInitializer::from(base).add_subclass(TableHalo))
    }
}

/// `Concentration` of an NFW argument, for the realistic-halo call.
pub(crate) fn concentration_of(obj: &Bound<'_, PyAny>) -> PyResult<ConcentrationOrValues> {
    Ok(match concentration_arg(obj, true)? {
        ConcentrationArg::Model(m) => ConcentrationOrValues::Model(Concentration::Model(m)),
        ConcentrationArg::Values(v) => ConcentrationOrValues::Values(v),
    })
}

/// A realistic halo's concentration argument.
#[derive(Debug, Clone)]
pub(crate) enum ConcentrationOrValues {
    /// A relation.
    Model(Concentration),
    /// Numbers.
    Values(Values),
}

/// A `TopHatHalo()` (the final profile of a call that needs one but does not use it).
pub(crate) fn top_hat_halo(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    Ok(Bound::new(py, TopHatHalo::new())?.into_any())
}
