//! The output contract: flat records with fixed columns, `results.json` and `results.csv`.
//!
//! Every point is one [`Record`] holding every column of [`INPUT_COLUMNS`] then
//! [`OUTPUT_COLUMNS`], `null` (JSON) / empty (CSV) where a column does not apply. Numbers are
//! written in the shortest form that reads back to the same `f64` (serde_json's), in JSON and
//! CSV alike, so files are identical whatever the thread count or sharding.

use std::borrow::Cow;
use std::collections::HashMap;
use std::path::Path;
use std::sync::OnceLock;

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::atomic::write_atomic;
use crate::error::CliError;
use crate::hash::FnvBuild;
use deltac::{CentralRatio, FinalSpec, InitialSpec, ShellConfig, Smoothing, SpectrumChoice};

use crate::resolve::{Loaded, Point};
use crate::schema::{
    ConvergenceMode, FigureKind, Method, Preset, SeedChoice, ShellStart, Stage, StepScheme,
};

/// Input columns, in order (see the output contract, docs/cli.md).
pub const INPUT_COLUMNS: &[&str] = &[
    "preset",
    "omega_m",
    "omega_lambda",
    "omega_k",
    "h",
    "omega_b",
    "sigma8",
    "n_s",
    "z_c",
    "seed_method",
    "method_requested",
    "stage",
    "initial_profile",
    "beta",
    "central_ratio",
    "mass_msun_h",
    "smoothing_mass_msun_h",
    "smoothing_mass_ratio",
    "power_spectrum",
    "k_max_h_mpc",
    "growth",
    "initial_file",
    "final_profile",
    "concentration",
    "alpha",
    "final_file",
    "shell_count",
    "safety_dyn",
    "safety_v",
    "safety_a",
    "inner_radius",
    "softening",
    "crossing_steps",
    "epsilon",
    "energy_tolerance",
    "step_scheme",
    "start_rule",
    "convergence",
    "tolerance",
    "max_shells",
    "min_safety",
];

/// Output columns, in order (see the output contract, docs/cli.md).
pub const OUTPUT_COLUMNS: &[&str] = &[
    "method",
    "seed",
    "x_ta",
    "central_ratio_max",
    "sigma0",
    "gamma",
    "r_star",
    "smoothing_radius_mpc_h",
    "lagrangian_radius_mpc_h",
    "nu",
    "theta",
    "nu_threshold",
    "nu_mean",
    "nu_sigma",
    "theta_mean",
    "theta_sigma",
    "zeta",
    "u_ta",
    "k_ta",
    "u_ta_lambda",
    "binding",
    "binding_start",
    "u_vir",
    "u_vir_lambda",
    "radius_ratio",
    "delta_c",
    "delta_c_mean",
    "delta_c_identity",
    "delta_c_start",
    "halo_concentration",
    "concentration_200c",
    "mass_200c_msun_h",
    "inside_turnaround",
    "mass_function_ratio",
    "mass_function_ratio_extrapolated",
    "radius_ratio_top_hat",
    "delta_c_top_hat",
    "delta_c_bryan_norman",
    "shells",
    "shell_safety",
    "steps",
    "energy_error",
    "crossings",
    "reflections",
    "shell_start",
    "energy_ok",
    "delta_c_error",
    "delta_c_error_shells",
    "delta_c_error_safety",
    "delta_c_extrapolated",
    "delta_c_mean_error",
    "radius_ratio_error",
    "u_ta_error",
    "k_ta_error",
    "u_ta_lambda_error",
    "converged",
    "refine_stop",
];

/// What a column holds, in every file of the results (`results.parquet` types its columns
/// by it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Names.
    Name,
    /// Counts.
    Count,
    /// Real numbers (`concentration` holds the relation's name where one set it, and
    /// `central_ratio` the text `max` in a plan before it is evaluated).
    Real,
}

/// The columns that hold names.
const NAME_COLUMNS: &[&str] = &[
    "preset",
    "seed_method",
    "method_requested",
    "stage",
    "initial_profile",
    "power_spectrum",
    "growth",
    "initial_file",
    "final_profile",
    "final_file",
    "step_scheme",
    "start_rule",
    "convergence",
    "method",
    "shell_start",
    "energy_ok",
    "converged",
    "refine_stop",
    "inside_turnaround",
];

/// The columns that hold counts.
const COUNT_COLUMNS: &[&str] = &[
    "shell_count",
    "max_shells",
    "shells",
    "steps",
    "crossings",
    "reflections",
];

/// What column `name` holds.
pub fn kind(name: &str) -> Kind {
    if NAME_COLUMNS.contains(&name) {
        Kind::Name
    } else if COUNT_COLUMNS.contains(&name) {
        Kind::Count
    } else {
        Kind::Real
    }
}

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Scalar {
    /// Not applicable.
    Null,
    /// A real number (never NaN: NaN becomes `Null`).
    Num(f64),
    /// A count.
    Int(u64),
    /// A name.
    Text(String),
}

impl Scalar {
    /// A number, `Null` if not finite.
    pub fn num(x: f64) -> Scalar {
        if x.is_finite() {
            Scalar::Num(x)
        } else {
            Scalar::Null
        }
    }
    /// A name.
    pub fn text(s: &str) -> Scalar {
        Scalar::Text(s.to_string())
    }
    /// The value as a number, if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Scalar::Num(x) => Some(*x),
            Scalar::Int(n) => Some(*n as f64),
            _ => None,
        }
    }
    /// The CSV text: JSON's number form, text verbatim, empty for `Null`.
    pub fn csv(&self) -> String {
        match self {
            Scalar::Null => String::new(),
            Scalar::Num(x) => serde_json::Number::from_f64(*x)
                .map(|n| n.to_string())
                .unwrap_or_default(),
            Scalar::Int(n) => n.to_string(),
            Scalar::Text(t) => t.clone(),
        }
    }
}

impl Serialize for Scalar {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Scalar::Null => s.serialize_none(),
            Scalar::Num(x) => s.serialize_f64(*x),
            Scalar::Int(n) => s.serialize_u64(*n),
            Scalar::Text(t) => s.serialize_str(t),
        }
    }
}

impl<'de> Deserialize<'de> for Scalar {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(match serde_json::Value::deserialize(d)? {
            serde_json::Value::Null => Scalar::Null,
            serde_json::Value::Number(n) => match n.as_u64() {
                Some(u) if !n.is_f64() => Scalar::Int(u),
                _ => Scalar::Num(n.as_f64().unwrap_or(f64::NAN)),
            },
            serde_json::Value::String(t) => Scalar::Text(t),
            other => {
                return Err(serde::de::Error::custom(format!(
                    "expected a scalar, got {other}"
                )));
            }
        })
    }
}

/// An ordered list of named cells. A column of the contract is named by its `&'static`
/// name (no allocation), and found at once where the record is in contract order (as the
/// store and the results read them).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Record(Vec<(Cow<'static, str>, Scalar)>);

/// Position of each contract column in [`INPUT_COLUMNS`] then [`OUTPUT_COLUMNS`], with its
/// `'static` name.
fn contract_position(name: &str) -> Option<(usize, &'static str)> {
    static POSITIONS: OnceLock<HashMap<&'static str, usize, FnvBuild>> = OnceLock::new();
    let positions = POSITIONS.get_or_init(|| {
        INPUT_COLUMNS
            .iter()
            .chain(OUTPUT_COLUMNS)
            .enumerate()
            .map(|(i, c)| (*c, i))
            .collect()
    });
    positions.get_key_value(name).map(|(&c, &i)| (i, c))
}

impl Record {
    /// A record of `cells`, whose names are distinct (not checked).
    pub fn from_cells(cells: impl Iterator<Item = (&'static str, Scalar)>) -> Record {
        Record(cells.map(|(k, v)| (Cow::Borrowed(k), v)).collect())
    }
    /// The cells in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &Scalar)> {
        self.0.iter().map(|(k, v)| (k.as_ref(), v))
    }
    /// The position of the cell `name`.
    fn position(&self, name: &str) -> Option<usize> {
        self.0.iter().position(|(k, _)| k == name)
    }
    /// The cell `name`, looked for first at position `i` (where a record in contract order
    /// holds column `i`).
    pub fn get_at(&self, i: usize, name: &str) -> &Scalar {
        match self.0.get(i) {
            Some((k, v)) if k == name => v,
            _ => self.get(name),
        }
    }
    /// The cell `name`, `Null` if absent.
    pub fn get(&self, name: &str) -> &Scalar {
        self.position(name).map_or(&Scalar::Null, |i| &self.0[i].1)
    }
    /// Set (or append) the cell `name`.
    pub fn set(&mut self, name: &str, v: Scalar) {
        match self.position(name) {
            Some(i) => self.0[i].1 = v,
            None => {
                let key = contract_position(name)
                    .map_or_else(|| Cow::Owned(name.to_string()), |(_, c)| Cow::Borrowed(c));
                self.0.push((key, v));
            }
        }
    }
    /// The cell as a number.
    pub fn num(&self, name: &str) -> Option<f64> {
        self.get(name).as_f64()
    }
}

impl From<Vec<(&str, Scalar)>> for Record {
    fn from(v: Vec<(&str, Scalar)>) -> Self {
        let mut r = Record::default();
        for (k, s) in v {
            r.set(k, s);
        }
        r
    }
}

impl Serialize for Record {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for Record {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Record;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a flat object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Record, A::Error> {
                let mut cells = Vec::new();
                while let Some((k, v)) = a.next_entry::<String, Scalar>()? {
                    cells.push((Cow::Owned(k), v));
                }
                Ok(Record(cells))
            }
        }
        d.deserialize_map(V)
    }
}

fn opt(x: Option<f64>) -> Scalar {
    x.map_or(Scalar::Null, Scalar::num)
}

/// Serde's kebab-case name of a unit enum value.
fn name<T: Serialize>(v: &T) -> Scalar {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => Scalar::Text(s),
        _ => Scalar::Null,
    }
}

/// The input columns of a point (`central_ratio` is the text `max` until evaluated).
pub fn inputs(p: &Point) -> Record {
    let c = &p.cosmology;
    let mut r = Record::default();
    let omega_k = 1.0 - c.omega_m - c.omega_lambda;
    for (k, v) in [
        ("preset", name::<Preset>(&p.preset)),
        ("omega_m", Scalar::num(c.omega_m)),
        ("omega_lambda", Scalar::num(c.omega_lambda)),
        ("omega_k", Scalar::num(omega_k)),
        ("h", Scalar::num(c.h)),
        ("omega_b", Scalar::num(c.omega_b)),
        ("sigma8", Scalar::num(c.sigma8)),
        ("n_s", Scalar::num(c.n_s)),
        ("z_c", Scalar::num(p.z_c)),
        ("seed_method", name::<SeedChoice>(&p.seed)),
        ("method_requested", name::<Method>(&p.method)),
        ("stage", name::<Stage>(&p.stage)),
        ("initial_profile", Scalar::text(p.initial.kind_name())),
    ] {
        r.set(k, v);
    }
    let (mut beta, mut central, mut mass, mut mf, mut ratio) = (
        Scalar::Null,
        Scalar::Null,
        Scalar::Null,
        Scalar::Null,
        Scalar::Null,
    );
    let (mut ps, mut kmax, mut growth) = (Scalar::Null, Scalar::Null, Scalar::Null);
    let text = |s: &Option<String>| s.as_deref().map_or(Scalar::Null, Scalar::text);
    match &p.initial {
        InitialSpec::PowerLaw {
            beta: b,
            central_ratio,
        } => {
            beta = Scalar::num(*b);
            central = match central_ratio {
                CentralRatio::Value(v) => Scalar::num(*v),
                CentralRatio::Max => Scalar::text("max"),
            };
        }
        InitialSpec::TopHat => central = Scalar::Num(1.0),
        InitialSpec::Peak(pk) => {
            mass = opt(pk.mass_msun_h);
            (mf, ratio) = match pk.smoothing {
                Smoothing::Mass(m) => (Scalar::num(m), opt(pk.smoothing_ratio())),
                Smoothing::Ratio(q) => (opt(pk.smoothing_mass()), Scalar::num(q)),
            };
            ps = match &pk.spectrum {
                SpectrumChoice::Table(_) => text(&p.files.power_spectrum),
                embedded => Scalar::text(embedded.embedded_name().unwrap_or_default()),
            };
            kmax = opt(pk.k_max_h_mpc);
            growth = name(&pk.growth);
        }
        InitialSpec::Table(_) | InitialSpec::Custom(_) => {}
    }
    for (k, v) in [
        ("beta", beta),
        ("central_ratio", central),
        ("mass_msun_h", mass),
        ("smoothing_mass_msun_h", mf),
        ("smoothing_mass_ratio", ratio),
        ("power_spectrum", ps),
        ("k_max_h_mpc", kmax),
        ("growth", growth),
        ("initial_file", text(&p.files.initial)),
    ] {
        r.set(k, v);
    }
    let (mut fname, mut conc, mut alpha) = (Scalar::Null, Scalar::Null, Scalar::Null);
    if let Some(f) = &p.final_ {
        fname = Scalar::text(f.kind_name());
        match f {
            FinalSpec::Nfw { concentration } | FinalSpec::Hernquist { concentration } => {
                conc = Scalar::num(*concentration);
            }
            FinalSpec::Einasto {
                alpha: a,
                concentration,
            } => {
                alpha = Scalar::num(*a);
                conc = Scalar::num(*concentration);
            }
            FinalSpec::NfwRelation { model } => conc = Scalar::text(model.name()),
            FinalSpec::TopHat | FinalSpec::Table(_) | FinalSpec::Custom(_) => {}
        }
    }
    for (k, v) in [
        ("final_profile", fname),
        ("concentration", conc),
        ("alpha", alpha),
        ("final_file", text(&p.files.final_)),
    ] {
        r.set(k, v);
    }
    let s = p.shells.as_ref();
    r.set(
        "shell_count",
        s.map_or(Scalar::Null, |s| Scalar::Int(s.count as u64)),
    );
    r.set("safety_dyn", opt(s.map(|s| s.safety_dyn)));
    r.set("safety_v", opt(s.map(|s| s.safety_v)));
    r.set("safety_a", opt(s.map(|s| s.safety_a)));
    r.set("inner_radius", opt(s.map(|s| s.inner_radius)));
    r.set("softening", opt(s.map(|s| s.softening)));
    r.set("crossing_steps", opt(s.map(|s| s.crossing_steps)));
    r.set("epsilon", opt(s.map(|s| s.epsilon)));
    r.set("energy_tolerance", opt(s.map(|s| s.energy_tolerance)));
    r.set(
        "step_scheme",
        s.map_or(Scalar::Null, |s| name::<StepScheme>(&s.steps)),
    );
    r.set(
        "start_rule",
        s.map_or(Scalar::Null, |s| name(&ShellStart::of(s.start))),
    );
    // Only `refine`'s points depend on the policy (see `convergence::add_policy`).
    if let Some(c) = p.convergence.filter(|c| c.mode == ConvergenceMode::Refine) {
        r.set("convergence", Scalar::text(c.mode.name()));
        r.set("tolerance", Scalar::Num(c.tolerance));
        r.set("max_shells", Scalar::Int(c.max_shells as u64));
        r.set("min_safety", Scalar::Num(c.min_safety));
    }
    r
}

/// Every column of `rec` in contract order, `Null` where absent.
pub fn full_row(rec: &Record) -> Vec<Scalar> {
    INPUT_COLUMNS
        .iter()
        .chain(OUTPUT_COLUMNS)
        .enumerate()
        .map(|(i, c)| rec.get_at(i, c).clone())
        .collect()
}

/// `rec` with every column in contract order (`Null` where absent): a point of
/// `results.json`.
pub fn full_record(rec: &Record) -> Record {
    Record::from_cells(
        INPUT_COLUMNS
            .iter()
            .chain(OUTPUT_COLUMNS)
            .copied()
            .zip(full_row(rec)),
    )
}

/// `results.csv`: a header of every column, one row per point.
pub fn csv_text(records: &[Record]) -> Result<String, CliError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let header: Vec<&str> = INPUT_COLUMNS
        .iter()
        .chain(OUTPUT_COLUMNS)
        .copied()
        .collect();
    let err = |e: csv::Error| CliError::output("results.csv", e);
    w.write_record(&header).map_err(err)?;
    for r in records {
        w.write_record(full_row(r).iter().map(Scalar::csv))
            .map_err(err)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| CliError::output("results.csv", e))?;
    String::from_utf8(bytes).map_err(|e| CliError::output("results.csv", e))
}

/// Write `results.json` (`{"run": run, "points": [...]}`) and `results.csv` into `dir`.
pub fn write_results(
    dir: &Path,
    run: &serde_json::Value,
    records: &[Record],
) -> Result<(), CliError> {
    let rows: Vec<Record> = records.iter().map(full_record).collect();
    let json = serde_json::json!({ "run": run, "points": rows });
    let text = serde_json::to_string_pretty(&json).map_err(|e| CliError::output(dir, e))?;
    write_atomic(&dir.join("results.json"), text.as_bytes())?;
    write_atomic(&dir.join("results.csv"), csv_text(records)?.as_bytes())
}

/// Checks the column names of `[output]` (`x`, `color_by`, `panel_by`, `columns`,
/// `panels`), the arity of each panel (`[x, y, …]`; `[x, mean, sigma]` for bands) and that
/// every `record_shells` index is below every `shells.count` of the run.
///
/// # Errors
/// [`CliError::Invalid`] naming the key and the offending name.
pub fn check_output(loaded: &Loaded) -> Result<(), CliError> {
    let out = &loaded.run.output;
    let invalid = |key: &str, value: String, allowed: String| CliError::Invalid {
        file: loaded.file.clone(),
        key: key.to_string(),
        value,
        allowed,
    };
    let column = |key: &str, name: &str, inputs_only: bool| -> Result<(), CliError> {
        let known =
            INPUT_COLUMNS.contains(&name) || (!inputs_only && OUTPUT_COLUMNS.contains(&name));
        if known {
            Ok(())
        } else {
            let what = if inputs_only {
                "an input column"
            } else {
                "a column"
            };
            Err(invalid(
                key,
                format!("\"{name}\""),
                format!("not {what} of results.csv (see the output contract, docs/cli.md)"),
            ))
        }
    };
    if let Some(x) = &out.x {
        column("output.x", x, false)?;
    }
    if let Some(x) = &out.top_x {
        column("output.top_x", x, false)?;
    }
    if let Some(c) = &out.color_by {
        column("output.color_by", c, true)?;
    }
    for c in out.panel_by.iter().flatten() {
        column("output.panel_by", c, true)?;
    }
    let kind = out.figure.unwrap_or(FigureKind::DeltaC);
    match (&out.columns, kind) {
        (None, FigureKind::Table) => {
            return Err(invalid(
                "output.columns",
                "(missing)".to_string(),
                "required for figure = \"table\": the columns of the table".to_string(),
            ));
        }
        (Some(cols), _) if cols.is_empty() => {
            return Err(invalid(
                "output.columns",
                "[]".to_string(),
                "name at least one column".to_string(),
            ));
        }
        (cols, _) => {
            for c in cols.iter().flatten() {
                column("output.columns", c, false)?;
            }
        }
    }
    let arity = match kind {
        FigureKind::Bands => Some((3, 3, "[x, mean, sigma]")),
        FigureKind::Columns => Some((2, usize::MAX, "[x, y, …] (at least two columns)")),
        _ => None,
    };
    if let Some((lo, hi, shape)) = arity {
        let panels = out.panels.clone().unwrap_or_default();
        if panels.is_empty() {
            return Err(invalid(
                "output.panels",
                "(missing)".to_string(),
                format!("required for this figure: panels, each {shape}"),
            ));
        }
        for p in &panels {
            if !(lo..=hi).contains(&p.len()) {
                return Err(invalid(
                    "output.panels",
                    format!("{p:?}"),
                    format!("each panel is {shape}"),
                ));
            }
        }
    }
    for c in out.panels.iter().flatten().flatten() {
        column("output.panels", c, false)?;
    }
    if let Some(shells) = &out.record_shells {
        let counts = loaded.run.shells.count.clone();
        let counts: Vec<u64> = match &counts {
            Some(k) => (0..k.len()).map(|i| *k.get(i)).collect(),
            None => vec![ShellConfig::default().count as u64],
        };
        let n = counts.iter().copied().min().unwrap_or(0);
        if let Some(bad) = shells.iter().find(|&&i| i >= n) {
            return Err(invalid(
                "output.record_shells",
                bad.to_string(),
                format!("allowed 0 ≤ index < shells.count = {n}"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn record_round_trips_through_json_bit_for_bit() {
        let r = Record::from(vec![
            ("a", Scalar::Num(0.1 + 0.2)),
            ("b", Scalar::Int(10_000)),
            ("c", Scalar::text("nfw")),
            ("d", Scalar::Null),
            ("e", Scalar::Num(3.0)),
        ]);
        let text = serde_json::to_string(&r).unwrap();
        let back: Record = serde_json::from_str(&text).unwrap();
        assert_eq!(back, r);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]
        /// Point files and results must read back bit for bit (resume and collect rely on it).
        #[test]
        fn any_finite_number_round_trips_through_json_and_csv(bits in proptest::prelude::any::<u64>()) {
            let x = f64::from_bits(bits);
            proptest::prop_assume!(x.is_finite());
            let r = Record::from(vec![("x", Scalar::Num(x))]);
            let back: Record = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
            proptest::prop_assert_eq!(back.num("x").unwrap().to_bits(), bits);
            let cell: f64 = Scalar::Num(x).csv().parse().unwrap();
            proptest::prop_assert_eq!(cell.to_bits(), bits);
        }
    }

    #[test]
    fn csv_cells_use_shortest_round_trip_numbers() {
        assert_eq!(Scalar::Num(1e-10).csv(), "1e-10");
        assert_eq!(Scalar::Num(0.1).csv(), "0.1");
        assert_eq!(Scalar::Null.csv(), "");
        assert_eq!(Scalar::num(f64::NAN), Scalar::Null);
    }
}
