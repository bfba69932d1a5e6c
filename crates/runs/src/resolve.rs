//! From a parsed run file to typed, validated points with every default filled in.
//!
//! [`load`] parses a file and turns parser errors into one line naming the file, line and
//! dotted key; [`resolve`] checks one single-valued run file (a sweep point) against the
//! allowed ranges and returns a [`Point`]. Keys that do not apply to a point (say `beta` for a
//! top-hat) are dropped from it, so points that then coincide are evaluated once.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

use deltac::{
    CosmologyParams, FinalSpec, InitialSpec, PeakSpec, ShellConfig, Shortest, Smoothing,
    SpectrumChoice, StepScheme,
};
use peaks::TabulatedSpectrum;
use profiles::{InitialProfile, TabulatedFinal, TabulatedInitial};

use crate::error::CliError;
use crate::schema::{
    CentralRatio, Concentration, ConvergenceMode, FigureKind, FinalKind, InitialKind, Key, Method,
    OneOrMany, Preset, RunFile, SeedChoice, ShellStart, Stage,
};

/// Defaults of the `[shells]` section: the paper's configuration (App. C).
pub mod defaults {
    /// The embedded power spectrum.
    pub const POWER_SPECTRUM: &str = "eisenstein-hu";
    /// The growth-factor choice of the ν solve (the paper's Carroll–Press–Turner fit, App. B).
    pub const GROWTH: &str = "carroll-press-turner";
}

/// The `[shells]` convergence keys' defaults (the library's).
pub use deltac::convergence::defaults as convergence_defaults;

/// The convergence policy of a point's shell runs (the library's; `refine`'s caps after
/// `--shells-count` and `--shells-safety`).
pub use deltac::ConvergencePolicy as Convergence;

/// A parsed run file and where it came from.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The file as given on the command line.
    pub file: PathBuf,
    /// The directory relative file names in it are taken from.
    pub base_dir: PathBuf,
    /// Its contents.
    pub run: RunFile,
}

/// Read and parse a run file; every error is one line naming the file, line and key.
pub fn load(file: &Path) -> Result<Loaded, CliError> {
    regular_file(file).map_err(|source| CliError::Read {
        file: file.to_path_buf(),
        source,
    })?;
    let text = std::fs::read_to_string(file).map_err(|source| CliError::Read {
        file: file.to_path_buf(),
        source,
    })?;
    let base_dir = file
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
        .canonicalize()
        .unwrap_or_default();
    parse(file, &text, base_dir)
}

/// `Ok` if `path` is a regular file (after symbolic links); a FIFO, a device such as
/// `/dev/zero` or a directory would block or never end and is refused.
///
/// # Errors
/// The I/O error, or [`std::io::ErrorKind::InvalidInput`] "not a regular file".
pub fn regular_file(path: &Path) -> std::io::Result<()> {
    if std::fs::metadata(path)?.is_file() {
        Ok(())
    } else {
        Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        ))
    }
}

/// A run file's text, named `file` in messages, whose relative file names are taken from
/// `base_dir` (unless it is a `resolved.toml`, which records its own).
///
/// # Errors
/// [`CliError::Syntax`] naming the line and the dotted key.
pub fn parse(file: &Path, text: &str, base_dir: PathBuf) -> Result<Loaded, CliError> {
    let run: RunFile = toml::Deserializer::parse(text)
        .map_err(|e| {
            // not TOML at all: no key was read, the line's own `key =` names it
            let start = e.span().map_or(0, |s| s.start).min(text.len());
            syntax_error(file, text, &line_key(text, start).unwrap_or_default(), &e)
        })
        .and_then(|d| {
            serde_path_to_error::deserialize(d).map_err(|e| {
                let path = e.path().to_string();
                syntax_error(file, text, &path, e.inner())
            })
        })?;
    let base_dir = match &run.deltac {
        Some(p) => PathBuf::from(&p.base_dir),
        None => base_dir,
    };
    Ok(Loaded {
        file: file.to_path_buf(),
        base_dir,
        run,
    })
}

/// Turn a TOML error into one line: the file, the line, and the dotted key `path` (as
/// `serde_path_to_error` tracked it; `.` or empty where the error is not at a key) with the
/// value written after it on the error's line.
fn syntax_error(file: &Path, text: &str, path: &str, e: &toml::de::Error) -> CliError {
    let start = e.span().map_or(0, |s| s.start).min(text.len());
    let line = text[..start].matches('\n').count() + 1;
    let key = if path.is_empty() || path == "." {
        String::new()
    } else {
        match written_value(text, start) {
            Some(value) => format!("key `{path}` = {value}: "),
            None => format!("key `{path}`: "),
        }
    };
    CliError::Syntax {
        file: file.to_path_buf(),
        line,
        key,
        message: e.message().replace('\n', " "),
    }
}

/// The dotted key (`section.key`) written on the line containing byte `pos`, for a text that
/// is not TOML (where no deserializer tracked a path).
fn line_key(text: &str, pos: usize) -> Option<String> {
    let line_start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[pos..].find('\n').map_or(text.len(), |i| pos + i);
    let (key, _) = text[line_start..line_end].split_once('=')?;
    let key = key.trim();
    if key.is_empty() || key.starts_with('#') {
        return None;
    }
    let section = text[..line_start].lines().rev().find_map(|l| {
        let inner = l.trim().strip_prefix('[')?.split(']').next()?;
        Some(inner.trim_matches(['[', ']', ' ']).to_string())
    });
    Some(match section {
        Some(s) => format!("{s}.{key}"),
        None => key.to_string(),
    })
}

/// The value written on the line containing byte `pos` after its `=` (shortened), if the
/// line holds `key = value`.
fn written_value(text: &str, pos: usize) -> Option<String> {
    /// Longest value quoted back in a message.
    const VALUE_CHARS: usize = 40;
    let line_start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[pos..].find('\n').map_or(text.len(), |i| pos + i);
    let (key, value) = text[line_start..line_end].split_once('=')?;
    if key.trim().is_empty() || key.trim().starts_with('#') {
        return None;
    }
    Some(value.trim().chars().take(VALUE_CHARS).collect())
}

/// The file names a point reads, as written in the run file (relative to it).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Files {
    /// `initial.file`.
    pub initial: Option<String>,
    /// `initial.power_spectrum` when it is a file.
    pub power_spectrum: Option<String>,
    /// `final.file`.
    pub final_: Option<String>,
    /// Each data file's column (`initial_file`, `power_spectrum`, `final_file`) with the
    /// FNV-1a/64 hash of its bytes: part of the point's key.
    pub contents: Vec<(&'static str, u64)>,
}

/// One fully resolved point of a run: the library's inputs, and the names they came from.
#[derive(Debug, Clone)]
pub struct Point {
    /// The preset the cosmology started from.
    pub preset: Preset,
    /// The background.
    pub cosmology: CosmologyParams,
    /// z_c.
    pub z_c: f64,
    /// Seed rule.
    pub seed: SeedChoice,
    /// Requested solver.
    pub method: Method,
    /// How far the point goes.
    pub stage: Stage,
    /// Initial profile (tables loaded).
    pub initial: InitialSpec,
    /// Virialized profile (only at `stage = "virial"`).
    pub final_: Option<FinalSpec>,
    /// Shell settings (only where the shell code may run).
    pub shells: Option<ShellConfig>,
    /// The convergence policy of its shell runs (with `shells` only).
    pub convergence: Option<Convergence>,
    /// The files read.
    pub files: Files,
}

/// Tables read by a run, each loaded once, with the hash of its bytes, and shared by every
/// point that names it.
#[derive(Debug, Default)]
pub struct Tables {
    initial: Cache<TabulatedInitial>,
    final_: Cache<TabulatedFinal>,
    spectra: Cache<TabulatedSpectrum>,
}

/// Loaded tables by path, each with the FNV-1a/64 hash of the bytes it was read from.
type Cache<T> = Mutex<HashMap<PathBuf, (Arc<T>, u64)>>;

/// The table at `path` from `cache`, read by `load` the first time; the file's bytes are
/// hashed before and after `load` so that a file edited while being read is refused.
fn cached<T, E: std::fmt::Display>(
    cache: &Cache<T>,
    path: PathBuf,
    load: impl FnOnce(&Path) -> Result<T, E>,
) -> Result<(Arc<T>, u64), String> {
    let mut map = cache.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(t) = map.get(&path) {
        return Ok(t.clone());
    }
    let hash = || {
        std::fs::read(&path)
            .map(|b| crate::hash::fnv1a64(&b))
            .map_err(|e| e.to_string())
    };
    let before = hash()?;
    let t = Arc::new(load(&path).map_err(|e| e.to_string().replace('\n', " "))?);
    if hash()? != before {
        return Err("changed while being read; run again".to_string());
    }
    map.insert(path, (t.clone(), before));
    Ok((t, before))
}

/// Overrides from the command line, applied to every point before validation.
#[derive(Debug, Clone, Copy, Default)]
pub struct Overrides {
    /// `--shells-count`: cap on `shells.count`.
    pub shells_count: Option<u64>,
    /// `--shells-safety`: floor on every safety factor.
    pub shells_safety: Option<f64>,
}

/// Reads one key's single value.
fn one<T: Clone>(k: &Key<T>) -> Option<T> {
    k.as_ref().map(|v| v.get(0).clone())
}

struct Ctx<'a> {
    file: &'a Path,
    base_dir: &'a Path,
    tables: &'a Tables,
}

impl Ctx<'_> {
    fn invalid(&self, key: &str, value: impl ToString, allowed: &str) -> CliError {
        CliError::Invalid {
            file: self.file.to_path_buf(),
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    /// The library's refusal of an input, as the run file's.
    fn library(&self, e: deltac::Error) -> CliError {
        match e {
            deltac::Error::Invalid {
                field,
                value,
                allowed,
            } => CliError::Invalid {
                file: self.file.to_path_buf(),
                key: field.run_file_key(),
                value,
                allowed,
            },
            other => self.invalid("(input)", "", &other.to_string()),
        }
    }

    fn require<T: Clone>(&self, k: &Key<T>, key: &str, why: &str) -> Result<T, CliError> {
        one(k).ok_or_else(|| self.invalid(key, "(missing)", why))
    }

    fn check(&self, key: &str, v: f64, ok: bool, allowed: &str) -> Result<f64, CliError> {
        if v.is_finite() && ok {
            Ok(v)
        } else {
            Err(self.invalid(key, Shortest(v), allowed))
        }
    }

    /// Checks that `name` (relative to the run file) is a regular file; returns its path.
    fn path(&self, key: &str, name: &str) -> Result<PathBuf, CliError> {
        let path = self.base_dir.join(name);
        match regular_file(&path) {
            Ok(()) => Ok(path),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                Err(self.invalid(key, format!("\"{name}\""), "no such file"))
            }
            Err(e) => Err(self.invalid(key, format!("\"{name}\""), &e.to_string())),
        }
    }

    /// The table `name` of `key` (output column `column`) from `cache`, loaded by `load`;
    /// the hash of its bytes is added to `files`.
    fn table<T, E: std::fmt::Display>(
        &self,
        (key, column): (&str, &'static str),
        name: &str,
        cache: &Cache<T>,
        load: impl FnOnce(&Path) -> Result<T, E>,
        files: &mut Files,
    ) -> Result<Arc<T>, CliError> {
        let path = self.path(key, name)?;
        let (t, hash) =
            cached(cache, path, load).map_err(|e| self.invalid(key, format!("\"{name}\""), &e))?;
        files.contents.push((column, hash));
        Ok(t)
    }
}

/// Validate one sweep point (a run file whose keys hold one value each).
pub fn resolve(
    file: &Path,
    base_dir: &Path,
    tables: &Tables,
    run: &RunFile,
    ov: Overrides,
) -> Result<Point, CliError> {
    let cx = Ctx {
        file,
        base_dir,
        tables,
    };
    let c = &run.cosmology;
    let preset = one(&c.preset).unwrap_or(Preset::Wmap7);
    let cosmology = preset
        .with(&deltac::CosmologyOverrides {
            omega_m: one(&c.omega_m),
            omega_lambda: one(&c.omega_lambda),
            h: one(&c.h),
            omega_b: one(&c.omega_b),
            sigma8: one(&c.sigma8),
            n_s: one(&c.n_s),
        })
        .map_err(|e| cx.library(e))?;

    let k = &run.collapse;
    let z_c = one(&k.z_c).unwrap_or(0.0);
    cx.check("collapse.z_c", z_c, z_c >= 0.0, "allowed z_c ≥ 0")?;
    let seed = one(&k.seed).unwrap_or_default();
    let method = one(&k.method).unwrap_or_default();
    let stage = one(&k.stage).unwrap_or_default();

    let i = &run.initial;
    let kind = cx.require(
        &i.profile,
        "initial.profile",
        "required: one of \"power-law\", \"top-hat\", \"peak\", \"table\"",
    )?;
    if stage == Stage::Spectrum && kind != InitialKind::Peak {
        return Err(cx.invalid(
            "collapse.stage",
            "\"spectrum\"",
            "needs initial.profile = \"peak\"",
        ));
    }
    let mut files = Files::default();
    let initial = match kind {
        InitialKind::PowerLaw => {
            let beta = cx.require(&i.beta, "initial.beta", "required for a power law: β > 0")?;
            InitialSpec::PowerLaw {
                beta,
                central_ratio: one(&i.central_ratio).unwrap_or_default(),
            }
        }
        InitialKind::TopHat => InitialSpec::TopHat,
        InitialKind::Table => {
            let name = cx.require(&i.file, "initial.file", "required for a table: a CSV file")?;
            let table = cx.table(
                ("initial.file", "initial_file"),
                &name,
                &cx.tables.initial,
                TabulatedInitial::from_csv,
                &mut files,
            )?;
            if table.central_ratio() > deltac::MAX_SHELL_CENTRAL_RATIO
                && method.may_run_shells(stage)
            {
                return Err(cx.invalid(
                    "initial.file",
                    format!("\"{name}\""),
                    &format!(
                        "the table's central ratio {} is above the shell code's 100",
                        Shortest(table.central_ratio())
                    ),
                ));
            }
            files.initial = Some(name);
            InitialSpec::Table(table)
        }
        InitialKind::Peak => InitialSpec::Peak(resolve_peak(&cx, run, stage, &mut files)?),
    };
    initial.validate(method, stage).map_err(|e| cx.library(e))?;

    let final_ = if stage == Stage::Virial {
        Some(resolve_final(&cx, run, &mut files)?)
    } else {
        None
    };
    if let Some(FinalSpec::NfwRelation { model }) = &final_
        && !matches!(initial, InitialSpec::Peak(_))
    {
        return Err(cx.invalid(
            "final.concentration",
            format!("\"{}\"", model.name()),
            deltac::RELATION_NEEDS_PEAK,
        ));
    }

    let shells = if method.may_run_shells(stage) {
        Some(resolve_shells(&cx, run, ov)?)
    } else {
        None
    };
    let convergence = match &shells {
        Some(config) => Some(resolve_convergence(&cx, run, ov, config, stage)?),
        None => None,
    };
    Ok(Point {
        preset,
        cosmology,
        z_c,
        seed,
        method,
        stage,
        initial,
        final_,
        shells,
        convergence,
        files,
    })
}

fn resolve_peak(
    cx: &Ctx,
    run: &RunFile,
    stage: Stage,
    files: &mut Files,
) -> Result<PeakSpec, CliError> {
    let i = &run.initial;
    // The numbers' ranges are the library's (`PeakSpec::validate`, called by `resolve`).
    let mass = one(&i.mass_msun_h);
    if mass.is_none() && stage > Stage::Spectrum {
        return Err(cx.invalid(
            "initial.mass_msun_h",
            "(missing)",
            "required for a peak profile beyond stage = \"spectrum\"",
        ));
    }
    let smoothing = match (one(&i.smoothing_mass_msun_h), one(&i.smoothing_mass_ratio)) {
        (Some(m), None) => Smoothing::Mass(m),
        (None, Some(r)) => {
            if mass.is_none() {
                return Err(cx.invalid(
                    "initial.smoothing_mass_ratio",
                    Shortest(r),
                    "needs initial.mass_msun_h",
                ));
            }
            Smoothing::Ratio(r)
        }
        (Some(m), Some(_)) => {
            return Err(cx.invalid(
                "initial.smoothing_mass_msun_h",
                Shortest(m),
                "give either smoothing_mass_msun_h or smoothing_mass_ratio, not both",
            ));
        }
        (None, None) => {
            return Err(cx.invalid(
                "initial.smoothing_mass_msun_h",
                "(missing)",
                "a peak needs smoothing_mass_msun_h or smoothing_mass_ratio",
            ));
        }
    };
    let ps = one(&i.power_spectrum).unwrap_or_else(|| defaults::POWER_SPECTRUM.to_string());
    let spectrum = match SpectrumChoice::embedded(&ps) {
        Some(embedded) => embedded,
        None => {
            let table = cx.table(
                ("initial.power_spectrum", "power_spectrum"),
                &ps,
                &cx.tables.spectra,
                TabulatedSpectrum::from_file,
                files,
            )?;
            files.power_spectrum = Some(ps);
            SpectrumChoice::Table(table)
        }
    };
    let k_max_h_mpc = one(&i.k_max_h_mpc);
    let growth_name = one(&i.growth).unwrap_or_else(|| defaults::GROWTH.to_string());
    let Some(growth) = deltac::growth_choice(&growth_name) else {
        return Err(cx.invalid(
            "initial.growth",
            format!("\"{growth_name}\""),
            &format!("one of {:?}", deltac::GROWTH_CHOICES),
        ));
    };
    Ok(PeakSpec {
        mass_msun_h: mass,
        smoothing,
        spectrum,
        k_max_h_mpc,
        growth,
    })
}

fn resolve_final(cx: &Ctx, run: &RunFile, files: &mut Files) -> Result<FinalSpec, CliError> {
    let f = &run.final_;
    let kind = cx.require(
        &f.profile,
        "final.profile",
        "required at stage = \"virial\": one of \"nfw\", \"top-hat\", \"einasto\", \"hernquist\", \"table\"",
    )?;
    let given = |cx: &Ctx| {
        cx.require(
            &f.concentration,
            "final.concentration",
            "required: c > 0, or \"diemer19\" / \"duffy08\" for an NFW peak halo",
        )
    };
    let conc = |cx: &Ctx| match given(cx)? {
        Concentration::Fixed(c) => Ok(c),
        Concentration::Model(model) => Err(cx.invalid(
            "final.concentration",
            format!("\"{}\"", model.name()),
            "a concentration relation applies to profile = \"nfw\" only: give a number",
        )),
    };
    let spec = match kind {
        FinalKind::Nfw => match given(cx)? {
            Concentration::Fixed(concentration) => FinalSpec::Nfw { concentration },
            Concentration::Model(model) => FinalSpec::NfwRelation { model },
        },
        FinalKind::Hernquist => FinalSpec::Hernquist {
            concentration: conc(cx)?,
        },
        FinalKind::TopHat => FinalSpec::TopHat,
        FinalKind::Einasto => {
            let alpha = cx.require(&f.alpha, "final.alpha", "required for Einasto: α > 0")?;
            FinalSpec::Einasto {
                alpha,
                concentration: conc(cx)?,
            }
        }
        FinalKind::Table => {
            let name = cx.require(&f.file, "final.file", "required for a table: a CSV file")?;
            let table = cx.table(
                ("final.file", "final_file"),
                &name,
                &cx.tables.final_,
                TabulatedFinal::from_csv,
                files,
            )?;
            files.final_ = Some(name);
            FinalSpec::Table(table)
        }
    };
    spec.validate().map_err(|e| cx.library(e))?;
    Ok(spec)
}

fn resolve_shells(cx: &Ctx, run: &RunFile, ov: Overrides) -> Result<ShellConfig, CliError> {
    let s = &run.shells;
    let d = ShellConfig::default();
    let mut count = one(&s.count).unwrap_or(d.count as u64);
    if count < 2 {
        return Err(cx.invalid("shells.count", count, "allowed N_shells ≥ 2"));
    }
    if let Some(cap) = ov.shells_count {
        count = count.min(cap);
    }
    let common = one(&s.safety).unwrap_or(d.safety_dyn);
    // Each safety factor is `shells.safety` unless given apart; the --shells-safety floor
    // applies to all three.
    let safety = |k: &Key<f64>| {
        let v = one(k).unwrap_or(common);
        ov.shells_safety.map_or(v, |floor| v.max(floor))
    };
    let config = ShellConfig {
        count: usize::try_from(count).unwrap_or(usize::MAX),
        safety_dyn: safety(&s.safety_dyn),
        safety_v: safety(&s.safety_v),
        safety_a: safety(&s.safety_a),
        inner_radius: one(&s.inner_radius).unwrap_or(d.inner_radius),
        softening: one(&s.softening).unwrap_or(d.softening),
        crossing_steps: one(&s.crossing_steps).unwrap_or(d.crossing_steps),
        epsilon: one(&s.epsilon).unwrap_or(d.epsilon),
        energy_tolerance: one(&s.energy_tolerance).unwrap_or(d.energy_tolerance),
        steps: one(&s.steps).unwrap_or(d.steps),
        start: one(&s.start).unwrap_or_default().rule(),
        ..d
    };
    // The ranges are the shell code's own (`ShellConfig::validate`), named by run-file key:
    // a safety factor not given apart is `shells.safety`, as written.
    match config.validate() {
        Ok(()) => Ok(config),
        Err(deltac::ShellError::InvalidConfig {
            name,
            value,
            allowed,
        }) => {
            let given_apart = match name {
                "safety_dyn" => s.safety_dyn.is_some(),
                "safety_v" => s.safety_v.is_some(),
                "safety_a" => s.safety_a.is_some(),
                _ => true,
            };
            let key = if given_apart {
                format!("shells.{name}")
            } else {
                "shells.safety".to_string()
            };
            let allowed = if name == "softening" && value > 0.0 && config.steps == StepScheme::Block
            {
                "softening needs shells.steps = \"global\"".to_string()
            } else {
                format!(
                    "allowed {}",
                    allowed.replace("inner_radius", "shells.inner_radius")
                )
            };
            Err(cx.invalid(&key, Shortest(value), &allowed))
        }
        Err(other) => Err(cx.invalid("shells", "(settings)", &other.to_string())),
    }
}

/// The `[shells]` convergence keys of a point whose shell settings are `config`; the
/// command-line caps apply to `refine`'s caps too (`--shells-count` bounds `max_shells`,
/// `--shells-safety` raises `min_safety`).
fn resolve_convergence(
    cx: &Ctx,
    run: &RunFile,
    ov: Overrides,
    config: &ShellConfig,
    stage: Stage,
) -> Result<Convergence, CliError> {
    let s = &run.shells;
    let mode = s.convergence.unwrap_or_default();
    let tolerance = s.tolerance.unwrap_or(convergence_defaults::TOLERANCE);
    cx.check(
        "shells.tolerance",
        tolerance,
        tolerance > 0.0 && tolerance < 1.0,
        "allowed 0 < tolerance < 1 (relative error of Δ_c)",
    )?;
    let max_shells = s.max_shells.unwrap_or(convergence_defaults::MAX_SHELLS);
    if max_shells < 4 || max_shells > i32::MAX as u64 {
        return Err(cx.invalid(
            "shells.max_shells",
            max_shells,
            "allowed 4 ≤ max_shells ≤ 2147483647",
        ));
    }
    let min_safety = s.min_safety.unwrap_or(convergence_defaults::MIN_SAFETY);
    cx.check(
        "shells.min_safety",
        min_safety,
        min_safety > 0.0,
        "allowed min_safety > 0",
    )?;
    let count = config.count as u64;
    if mode != ConvergenceMode::Off && count < 4 {
        return Err(cx.invalid(
            "shells.count",
            count,
            "a convergence estimate needs N_shells ≥ 4 (its companion has N/2); or set shells.convergence = \"off\"",
        ));
    }
    if mode == ConvergenceMode::Refine {
        if stage != Stage::Virial {
            return Err(cx.invalid(
                "shells.convergence",
                "\"refine\"",
                "needs collapse.stage = \"virial\" (the tolerance is on Δ_c)",
            ));
        }
        if max_shells < count {
            return Err(cx.invalid(
                "shells.max_shells",
                max_shells,
                &format!("allowed max_shells ≥ shells.count = {count} (refine starts there)"),
            ));
        }
        if min_safety > config.safety_dyn {
            return Err(cx.invalid(
                "shells.min_safety",
                min_safety,
                &format!(
                    "allowed min_safety ≤ shells.safety_dyn = {} (refine starts there)",
                    config.safety_dyn
                ),
            ));
        }
    }
    let max_shells = ov
        .shells_count
        .map_or(max_shells, |cap| max_shells.min(cap));
    let min_safety = ov
        .shells_safety
        .map_or(min_safety, |floor| min_safety.max(floor));
    Ok(Convergence {
        mode,
        tolerance,
        max_shells: usize::try_from(max_shells).unwrap_or(usize::MAX),
        min_safety,
    })
}

/// The run file with every default that does not depend on other keys filled in.
pub fn with_defaults(loaded: &Loaded) -> RunFile {
    let mut run = loaded.run.clone();
    fn fill<T>(k: &mut Key<T>, v: T) {
        if k.is_none() {
            *k = Some(OneOrMany::One(v));
        }
    }
    fill(&mut run.cosmology.preset, Preset::default());
    fill(&mut run.collapse.z_c, 0.0);
    fill(&mut run.collapse.seed, SeedChoice::default());
    fill(&mut run.collapse.method, Method::default());
    fill(&mut run.collapse.stage, Stage::default());
    let i = &mut run.initial;
    let kinds = |k: &Key<InitialKind>, want: InitialKind| {
        k.as_ref()
            .is_some_and(|v| (0..v.len()).any(|n| *v.get(n) == want))
    };
    if kinds(&i.profile, InitialKind::PowerLaw) {
        fill(&mut i.central_ratio, CentralRatio::default());
    }
    if kinds(&i.profile, InitialKind::Peak) {
        fill(&mut i.power_spectrum, defaults::POWER_SPECTRUM.to_string());
        fill(&mut i.growth, defaults::GROWTH.to_string());
    }
    let s = &mut run.shells;
    let d = ShellConfig::default();
    fill(&mut s.count, d.count as u64);
    fill(&mut s.safety, d.safety_dyn);
    fill(&mut s.inner_radius, d.inner_radius);
    fill(&mut s.softening, d.softening);
    fill(&mut s.crossing_steps, d.crossing_steps);
    fill(&mut s.epsilon, d.epsilon);
    fill(&mut s.energy_tolerance, d.energy_tolerance);
    fill(&mut s.steps, d.steps);
    fill(&mut s.start, ShellStart::Auto);
    s.convergence.get_or_insert(ConvergenceMode::default());
    s.tolerance.get_or_insert(convergence_defaults::TOLERANCE);
    s.max_shells.get_or_insert(convergence_defaults::MAX_SHELLS);
    s.min_safety.get_or_insert(convergence_defaults::MIN_SAFETY);
    run.output.figure.get_or_insert(FigureKind::DeltaC);
    run
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_err(text: &str) -> String {
        parse(Path::new("bad.toml"), text, PathBuf::new())
            .expect_err("must fail")
            .to_string()
    }

    #[test]
    fn unknown_key_names_section_and_line() {
        let msg = parse_err("[collapse]\nz_c = 0\n[initial]\nprofile = \"top-hat\"\nbetta = 2\n");
        assert!(
            msg.starts_with("bad.toml:5: key `initial.betta` = 2: unknown field"),
            "{msg}"
        );
        assert!(!msg.contains('\n'), "{msg}");
    }

    #[test]
    fn keys_come_from_the_deserializer_not_from_the_text() {
        // A bad element on a continuation line of a multi-line list, and an unknown key in an
        // inline table: no `key = value` line to guess from, the path is still exact.
        let msg = parse_err("[initial]\nprofile = \"power-law\"\nbeta = [\n  1,\n  \"two\",\n]\n");
        assert!(msg.contains("key `initial.beta`"), "{msg}");
        let msg = parse_err("initial = { profile = \"power-law\", betta = 2 }\n");
        assert!(msg.contains("key `initial.betta`"), "{msg}");
    }

    #[test]
    fn wrong_type_inside_list_names_key() {
        let msg = parse_err("[initial]\nbeta = [1, \"two\"]\n");
        assert!(msg.contains("key `initial.beta` = [1, \"two\"]"), "{msg}");
    }

    #[test]
    fn out_of_range_beta_is_refused() {
        let e = resolve_err("[initial]\nprofile = \"power-law\"\nbeta = -1\n");
        assert_eq!(e, "f.toml: initial.beta = -1: allowed β > 0");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Every non-positive β is refused with one line naming the key and its value.
        #[test]
        fn non_positive_beta_is_always_named(beta in -1e6f64..=0.0) {
            let e = resolve_err(&format!("[initial]\nprofile = \"power-law\"\nbeta = {beta:?}\n"));
            proptest::prop_assert!(e.starts_with(&format!("f.toml: initial.beta = {}: ", Shortest(beta))), "{}", e);
        }
    }

    /// Resolves `text` and returns its error, one line.
    fn resolve_err(text: &str) -> String {
        let run: RunFile = toml::from_str(text).unwrap();
        let e = resolve(
            Path::new("f.toml"),
            Path::new("."),
            &Tables::default(),
            &run,
            Overrides::default(),
        )
        .expect_err("must be refused")
        .to_string();
        assert!(!e.contains('\n'), "{e}");
        e
    }

    /// A power law with shells settings `shells` (a TOML fragment).
    fn with_shells(shells: &str) -> String {
        format!(
            "[collapse]\nmethod = \"shells\"\n[initial]\nprofile = \"power-law\"\nbeta = 1\n\
             central_ratio = 3\n[final]\nprofile = \"nfw\"\nconcentration = 5\n[shells]\n{shells}\n"
        )
    }

    #[test]
    fn unbounded_shell_settings_are_refused_by_key_and_value() {
        // The inputs that ran for minutes without bound, and the ends of each range.
        let cases = [
            (
                "inner_radius = 1e-300",
                "shells.inner_radius = 1e-300: allowed 1e-4 ≤ r_in ≤ 0.1 (a fraction of the outer radius at the centre's collapse)",
            ),
            (
                "inner_radius = 0.2",
                "shells.inner_radius = 0.2: allowed 1e-4 ≤ r_in ≤ 0.1 (a fraction of the outer radius at the centre's collapse)",
            ),
            (
                "epsilon = 1e300",
                "shells.epsilon = 1e300: allowed 0 < ε ≤ 1e-3",
            ),
            ("epsilon = 0", "shells.epsilon = 0: allowed 0 < ε ≤ 1e-3"),
            (
                "softening = 1e-3\ncrossing_steps = 1e300",
                "shells.crossing_steps = 1e300: allowed 0 < n_cross ≤ 1024",
            ),
            (
                "safety = 1e-300",
                "shells.safety = 1e-300: allowed 1e-7 ≤ c ≤ 0.1",
            ),
            (
                "safety = 0.5",
                "shells.safety = 0.5: allowed 1e-7 ≤ c ≤ 0.1",
            ),
            (
                "safety_v = -1",
                "shells.safety_v = -1: allowed 1e-7 ≤ c ≤ 0.1",
            ),
            (
                "energy_tolerance = 2",
                "shells.energy_tolerance = 2: allowed 0 < tolerance ≤ 1",
            ),
            (
                "softening = 0.02",
                "shells.softening = 0.02: allowed 0 ≤ w ≤ shells.inner_radius",
            ),
            (
                "softening = 1e-3\nsteps = \"block\"",
                "shells.softening = 0.001: softening needs shells.steps = \"global\"",
            ),
            ("count = 1", "shells.count = 1: allowed N_shells ≥ 2"),
        ];
        for (shells, expected) in cases {
            assert_eq!(
                resolve_err(&with_shells(shells)),
                format!("f.toml: {expected}"),
                "{shells}"
            );
        }
    }

    #[test]
    fn profile_and_cosmology_ranges_name_the_key_in_shortest_form() {
        let power_law = |central: &str, final_: &str| {
            format!(
                "[initial]\nprofile = \"power-law\"\nbeta = 1\ncentral_ratio = {central}\n[final]\n{final_}\n"
            )
        };
        let nfw = "profile = \"nfw\"\nconcentration = 5";
        let shell_cap = "the shell code runs central ratios ≤ 100 (above, the core collapses thousands of its dynamical times before the outer turn-around: the steps grow as (ratio − 1)^1.5 and the inner sphere sets the result)";
        let cases = [
            (format!("[collapse]\nmethod = \"shells\"\n{}", power_law("1e308", nfw)), format!("initial.central_ratio = 1e308: {shell_cap}")),
            (format!("[collapse]\nmethod = \"shells\"\n{}", power_law("1000", nfw)), format!("initial.central_ratio = 1000: {shell_cap}")),
            (power_law("2", "profile = \"nfw\"\nconcentration = \"diemer19\""), format!("final.concentration = \"diemer19\": {}", deltac::RELATION_NEEDS_PEAK)),
            (power_law("2", "profile = \"einasto\"\nalpha = 0.2\nconcentration = \"duffy08\""), "final.concentration = \"duffy08\": a concentration relation applies to profile = \"nfw\" only: give a number".to_string()),
            (power_law("0.5", nfw), "initial.central_ratio = 0.5: allowed δ̄_i(0)/δ̄_i(R_i) ≥ 1, or \"max\"".to_string()),
            (power_law("2", "profile = \"nfw\"\nconcentration = 1000"), "final.concentration = 1000: allowed 0 < c ≤ 100 (simulated halos: 3–30)".to_string()),
            (power_law("2", "profile = \"hernquist\"\nconcentration = 0"), "final.concentration = 0: allowed 0 < c ≤ 100 (simulated halos: 3–30)".to_string()),
            (power_law("2", "profile = \"einasto\"\nalpha = 2\nconcentration = 5"), "final.alpha = 2: allowed 0.05 ≤ α ≤ 1 (simulated halos: 0.12–0.3)".to_string()),
            (format!("[cosmology]\nomega_m = 1e308\n{}", power_law("2", nfw)), "cosmology.omega_m = 1e308: allowed 0 < Ω_m ≤ 10".to_string()),
            (format!("[cosmology]\nomega_lambda = -0.1\n{}", power_law("2", nfw)), "cosmology.omega_lambda = -0.1: allowed 0 ≤ Ω_Λ ≤ 10 (a negative Λ is not supported)".to_string()),
            (format!("[cosmology]\nomega_b = 0.3\n{}", power_law("2", nfw)), "cosmology.omega_b = 0.3: allowed 0 ≤ Ω_b < Ω_m = 0.27".to_string()),
            (format!("[cosmology]\nn_s = 100\n{}", power_law("2", nfw)), "cosmology.n_s = 100: allowed 0 ≤ n_s ≤ 2".to_string()),
            ("[initial]\nprofile = \"power-law\"\nbeta = -1e308\n".to_string(), "initial.beta = -1e308: allowed β > 0".to_string()),
            ("[collapse]\nstage = \"profile\"\n[initial]\nprofile = \"peak\"\nmass_msun_h = 1e15\nsmoothing_mass_ratio = 1e-15\n".to_string(), "initial.smoothing_mass_ratio = 1e-15: allowed M_f/M ≥ 1e-10 (the paper's peaks: 1e-4 to 1e-6; below, the ν solve takes minutes and the profile's central ratio exceeds the shell code's 100)".to_string()),
            ("[collapse]\nstage = \"profile\"\n[initial]\nprofile = \"peak\"\nmass_msun_h = 1e15\nsmoothing_mass_msun_h = 1e3\n".to_string(), "initial.smoothing_mass_msun_h = 1000: allowed M_f/M ≥ 1e-10 (the paper's peaks: 1e-4 to 1e-6; below, the ν solve takes minutes and the profile's central ratio exceeds the shell code's 100)".to_string()),
        ];
        for (text, expected) in cases {
            assert_eq!(resolve_err(&text), format!("f.toml: {expected}"), "{text}");
        }
        // Where no shell code runs the shell code's cap does not apply: the mapping refuses a
        // ratio above the no-crossing limit itself, at evaluation, and the energy identity
        // (`energy`, and `auto` at stage virial) holds for any ratio.
        for method in ["analytic", "energy", "auto"] {
            let run: RunFile = toml::from_str(&format!(
                "[collapse]\nmethod = \"{method}\"\n{}",
                power_law("1000", nfw)
            ))
            .unwrap();
            assert!(
                resolve(
                    Path::new("f.toml"),
                    Path::new("."),
                    &Tables::default(),
                    &run,
                    Overrides::default()
                )
                .is_ok(),
                "{method}"
            );
        }
    }

    #[test]
    fn unknown_section_is_named() {
        let msg = parse_err("[intial]\nbeta = 1\n");
        assert!(msg.starts_with("bad.toml:1: "), "{msg}");
        assert!(msg.contains("unknown field `intial`"), "{msg}");
    }
}
