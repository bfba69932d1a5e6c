//! The run file as written: one serde struct per TOML section, unknown keys refused.
//!
//! Every scalar key may also be given as a list ([`OneOrMany`]); a run is the cartesian product
//! of its lists (see `sweep`). The types here only check spelling and types; ranges and the
//! meaning of each key are checked in `resolve`.

use serde::de::{DeserializeOwned, Error as _};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

pub use deltac::{CentralRatio, Concentration, Method, Preset, SeedChoice, Stage, StepScheme};

/// A key's value: one scalar, or a list of them to sweep over.
#[derive(Debug, Clone, PartialEq)]
pub enum OneOrMany<T> {
    /// A single value.
    One(T),
    /// A non-empty list of values; each becomes its own point. Shared, so that a point of a
    /// sweep (a copy of the run file with one value selected) costs no copy of the lists.
    Many(std::sync::Arc<[T]>),
}

impl<T> OneOrMany<T> {
    /// The number of values (1 for a scalar).
    pub fn len(&self) -> usize {
        match self {
            OneOrMany::One(_) => 1,
            OneOrMany::Many(v) => v.len(),
        }
    }

    /// Never true: a list to sweep over is not empty (the parser refuses `[]`).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `i`-th value (`i < len()`).
    pub fn get(&self, i: usize) -> &T {
        match self {
            OneOrMany::One(v) => v,
            OneOrMany::Many(v) => &v[i],
        }
    }
}

impl<'de, T: DeserializeOwned> Deserialize<'de> for OneOrMany<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match toml::Value::deserialize(d)? {
            toml::Value::Array(items) => {
                if items.is_empty() {
                    return Err(D::Error::custom("an empty list sweeps over nothing"));
                }
                items
                    .into_iter()
                    .map(|item| T::deserialize(item).map_err(|e| D::Error::custom(e.message())))
                    .collect::<Result<Vec<T>, D::Error>>()
                    .map(|v| OneOrMany::Many(v.into()))
            }
            other => T::deserialize(other)
                .map(OneOrMany::One)
                .map_err(|e| D::Error::custom(e.message())),
        }
    }
}

impl<T: Serialize> Serialize for OneOrMany<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            OneOrMany::One(v) => v.serialize(s),
            OneOrMany::Many(v) => v.as_ref().serialize(s),
        }
    }
}

/// A key that may be swept: absent, one value or a list.
pub type Key<T> = Option<OneOrMany<T>>;

/// The initial profile family (`initial.profile`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialKind {
    /// eq:initial_density_profile with `beta` and `central_ratio`.
    PowerLaw,
    /// A uniform sphere.
    TopHat,
    /// A BBKS peak of a Gaussian random field (App. B).
    Peak,
    /// A CSV table (x, shape) in `file`.
    Table,
}

/// The virialized profile family (`final.profile`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FinalKind {
    /// NFW with `concentration`.
    Nfw,
    /// A uniform sphere (𝒰_vir = 𝒰_vir^Λ = 1).
    TopHat,
    /// Einasto with `alpha` and `concentration`.
    Einasto,
    /// Hernquist with `concentration`.
    Hernquist,
    /// A CSV table (w, density) in `file`.
    Table,
}

/// The kind of figure a run draws (`output.figure`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FigureKind {
    /// R_vir/R_ta and Δ_c against the swept parameter (the default).
    DeltaC,
    /// Any columns against any column: `output.panels = [[x, y, ...], ...]`.
    Columns,
    /// δ̄_i(x)/δ̄_i(R_i) (solid) and δ_i(x)/δ̄_i(R_i) (dashed) of every point.
    InitialProfiles,
    /// The turn-around position y(x) of every point (analytic mapping).
    Mapping,
    /// Velocity, density and enclosed mass at turn-around against y (analytic mapping).
    TurnaroundState,
    /// Means with ±1σ lines: `output.panels = [[x, mean, sigma], ...]` (fig:nu_theta).
    Bands,
    /// Watson et al.'s f_Δ/f_178 against halo mass for each point's Δ_c (fig:mass_func).
    MassFunction,
    /// Histories of chosen shells and the energy error of a shell run (fig:example).
    ShellExample,
    /// No figure: a table of `output.columns`.
    Table,
}

/// A line pattern named in a run file (`output.dashes`, `output.top_hat_style`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LineStyle {
    /// Continuous.
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Dash, dot.
    DotDashed,
    /// Dash and three dots.
    DotDotDotDashed,
}

/// A whole run file.
#[serde_with::skip_serializing_none]
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RunFile {
    /// Provenance written into `resolved.toml`; ignored on input.
    pub deltac: Option<Provenance>,
    /// `[cosmology]`.
    #[serde(default)]
    pub cosmology: CosmologySection,
    /// `[collapse]`.
    #[serde(default)]
    pub collapse: CollapseSection,
    /// `[initial]`.
    #[serde(default)]
    pub initial: InitialSection,
    /// `[final]`.
    #[serde(default, rename = "final")]
    pub final_: FinalSection,
    /// `[shells]`.
    #[serde(default)]
    pub shells: ShellsSection,
    /// `[output]`.
    #[serde(default)]
    pub output: OutputSection,
    /// `[sweep]`: lists to pair up instead of multiplying.
    pub sweep: Option<SweepSection>,
    /// A table per point, which `resolved.toml` held before deltac 0.1 recorded the point
    /// count and run id instead (`deltac.points`, `deltac.run_id`); read and ignored, never
    /// written.
    #[serde(default, skip_serializing)]
    pub points: Option<Vec<toml::Table>>,
}

/// `[sweep]`: how lists combine.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSection {
    /// Groups of dotted keys whose lists (of equal length) advance together, e.g.
    /// `zip = [["initial.mass_msun_h", "initial.smoothing_mass_msun_h"]]`.
    #[serde(default)]
    pub zip: Vec<Vec<String>>,
}

/// `[deltac]`: written by deltac into `resolved.toml`.
#[serde_with::skip_serializing_none]
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// The deltac version that wrote the file.
    pub version: String,
    /// The run file it was resolved from (its name without extension).
    pub source: String,
    /// The run file's path (absolute where it exists): the directory belongs to this file.
    pub file: Option<String>,
    /// FNV-1a/64 of the run file's path and every point key, in order: shards of one run
    /// agree on it, and `collect` plans the points again and must find it (else a data file
    /// or the physics changed since the run).
    pub run_id: Option<String>,
    /// The number of distinct points (a point's inputs follow from its index in the sweep:
    /// `resolved.toml` holds the resolved sweep, not a table per point).
    pub points: Option<u64>,
    /// The directory relative file names (`initial.file`, …) are taken from.
    pub base_dir: String,
    /// `--shells-count` of the run, if given.
    pub shells_count: Option<u64>,
    /// `--shells-safety` of the run, if given.
    pub shells_safety: Option<f64>,
}

/// `[cosmology]`: a preset, individual parameters overriding it.
#[serde_with::skip_serializing_none]
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CosmologySection {
    /// `eds`, `wmap7` (default) or `planck18`.
    pub preset: Option<OneOrMany<Preset>>,
    /// Ω_m.
    pub omega_m: Option<OneOrMany<f64>>,
    /// Ω_Λ.
    pub omega_lambda: Option<OneOrMany<f64>>,
    /// h = H0 / (100 km/s/Mpc).
    pub h: Option<OneOrMany<f64>>,
    /// Ω_b.
    pub omega_b: Option<OneOrMany<f64>>,
    /// σ8.
    pub sigma8: Option<OneOrMany<f64>>,
    /// n_s.
    pub n_s: Option<OneOrMany<f64>>,
}

/// `[collapse]`.
#[serde_with::skip_serializing_none]
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CollapseSection {
    /// Collapse redshift z_c.
    pub z_c: Option<OneOrMany<f64>>,
    /// `exact` or `fit`.
    pub seed: Option<OneOrMany<SeedChoice>>,
    /// `auto`, `analytic` or `shells`.
    pub method: Option<OneOrMany<Method>>,
    /// `spectrum`, `profile`, `turnaround` or `virial`.
    pub stage: Option<OneOrMany<Stage>>,
}

/// `[initial]`.
#[serde_with::skip_serializing_none]
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSection {
    /// `power-law`, `top-hat`, `peak` or `table`.
    pub profile: Option<OneOrMany<InitialKind>>,
    /// Power-law slope β.
    pub beta: Option<OneOrMany<f64>>,
    /// δ̄_i(0)/δ̄_i(R_i) or `"max"`.
    pub central_ratio: Option<OneOrMany<CentralRatio>>,
    /// Halo mass M in M_⊙/h.
    pub mass_msun_h: Option<OneOrMany<f64>>,
    /// Smoothing mass M_f in M_⊙/h.
    pub smoothing_mass_msun_h: Option<OneOrMany<f64>>,
    /// M_f / M.
    pub smoothing_mass_ratio: Option<OneOrMany<f64>>,
    /// `eisenstein-hu`, `eisenstein-hu-no-wiggle`, `bbks` or a file name.
    pub power_spectrum: Option<OneOrMany<String>>,
    /// Upper limit of every k integral, in h/Mpc.
    pub k_max_h_mpc: Option<OneOrMany<f64>>,
    /// The growth-factor choice of the ν solve.
    pub growth: Option<OneOrMany<String>>,
    /// CSV table for `profile = "table"`.
    pub file: Option<OneOrMany<String>>,
}

/// `[final]`.
#[serde_with::skip_serializing_none]
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FinalSection {
    /// `nfw`, `top-hat`, `einasto`, `hernquist` or `table`.
    pub profile: Option<OneOrMany<FinalKind>>,
    /// Concentration c, or a concentration–mass relation (`"diemer19"`, `"duffy08"`) solved
    /// at the halo's own Δ_c (NFW of a peak).
    pub concentration: Option<OneOrMany<Concentration>>,
    /// Einasto α.
    pub alpha: Option<OneOrMany<f64>>,
    /// CSV table for `profile = "table"`.
    pub file: Option<OneOrMany<String>>,
}

/// `[shells]`: the Lagrangian shell code's settings.
#[serde_with::skip_serializing_none]
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ShellsSection {
    /// Number of equal-mass shells.
    pub count: Option<OneOrMany<u64>>,
    /// c_dyn = c_v = c_a.
    pub safety: Option<OneOrMany<f64>>,
    /// c_dyn.
    pub safety_dyn: Option<OneOrMany<f64>>,
    /// c_v.
    pub safety_v: Option<OneOrMany<f64>>,
    /// c_a.
    pub safety_a: Option<OneOrMany<f64>>,
    /// Reflecting inner sphere r_in / R.
    pub inner_radius: Option<OneOrMany<f64>>,
    /// Thick-shell softening width w in r/R₀ (sec. soften); 0 = thin shells.
    pub softening: Option<OneOrMany<f64>>,
    /// Steps per overlap of a crossing pair with softening (n_cross).
    pub crossing_steps: Option<OneOrMany<f64>>,
    /// ε, the floor added to |v| and |a| in the step criteria (App. C).
    pub epsilon: Option<OneOrMany<f64>>,
    /// Largest tolerated relative energy drift before a point is flagged.
    pub energy_tolerance: Option<OneOrMany<f64>>,
    /// `global` or `block`.
    pub steps: Option<OneOrMany<StepScheme>>,
    /// When a shell run starts: `auto`, `t0` or `early`.
    pub start: Option<OneOrMany<ShellStart>>,
    /// `estimate` (default), `refine` or `off`: the convergence estimate of shell points
    /// (one policy per run: never swept).
    pub convergence: Option<ConvergenceMode>,
    /// Relative error of Δ_c a shell point is held to (`converged`; `refine`'s goal).
    pub tolerance: Option<f64>,
    /// The most shells `refine` may use.
    pub max_shells: Option<u64>,
    /// The smallest safety factor `refine` may use.
    pub min_safety: Option<f64>,
}

/// `[shells] start`: when a shell run starts (App. C).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShellStart {
    /// The paper's t₀ (the innermost shell reaches the inner sphere, eq:t0_in = eq:t0_out)
    /// where it exists for the run's N and inner sphere, else the early start; the
    /// `shell_start` column and a note say which it took.
    #[default]
    Auto,
    /// The paper's t₀ only: a point without one is an error.
    T0,
    /// At the background scale factor a = 10⁻³, whatever the profile (costlier: the step
    /// criteria resolve the whole early expansion).
    Early,
}

impl ShellStart {
    /// The library's rule.
    pub fn rule(self) -> deltac::StartRule {
        match (self, deltac::StartRule::default()) {
            (ShellStart::Auto, auto) => auto,
            (ShellStart::T0, _) => deltac::StartRule::Paper,
            (ShellStart::Early, deltac::StartRule::Auto { early_scale_factor }) => {
                deltac::StartRule::ScaleFactor(early_scale_factor)
            }
            (ShellStart::Early, other) => other,
        }
    }

    /// The run-file name of a library rule (an explicit time or scale factor is early).
    pub fn of(rule: deltac::StartRule) -> ShellStart {
        match rule {
            deltac::StartRule::Auto { .. } => ShellStart::Auto,
            deltac::StartRule::Paper => ShellStart::T0,
            deltac::StartRule::ScaleFactor(_) | deltac::StartRule::Time(_) => ShellStart::Early,
        }
    }
}

/// What a run does about the convergence of its shell points (`shells.convergence`): the
/// library's policy.
pub use deltac::ConvergenceMode;

/// `[output]`: where results go and which figure a run draws (never swept).
#[serde_with::skip_serializing_none]
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Output directory (`--out` overrides it).
    pub dir: Option<String>,
    /// Draw the run's figure (PNG and SVG); default: for runs of at most 100 000 points.
    pub plots: Option<bool>,
    /// Write `results.json` beside `results.csv` and `results.parquet`; default: for runs of
    /// at most 100 000 points.
    pub json: Option<bool>,
    /// Which figure: see `plot::FigureKind`.
    pub figure: Option<FigureKind>,
    /// The swept key (flat output name, e.g. `beta`) on the figure's x axis.
    pub x: Option<String>,
    /// The figure's title.
    pub title: Option<String>,
    /// What the figure shows, in words (used by `deltac reproduce`'s index.html).
    pub caption: Option<String>,
    /// For `figure = "columns"`: panels, each `[x_column, y_column, ...]`.
    pub panels: Option<Vec<Vec<String>>>,
    /// For `figure = "columns"`: a panel whose x column is this one is drawn into the panel
    /// before it, against a second x axis on top (fig:ke_u_v_beta: β below, c above).
    pub top_x: Option<String>,
    /// The swept column that sets line colours (default: the last varying one); the others
    /// set the dash pattern.
    pub color_by: Option<String>,
    /// Shells whose histories `figure = "shell-example"` draws (initial index, 0 = innermost).
    pub record_shells: Option<Vec<u64>>,
    /// One panel per combination of these swept columns (profile and mapping figures).
    pub panel_by: Option<Vec<String>>,
    /// Logarithmic x axis.
    pub log_x: Option<bool>,
    /// Logarithmic y axis.
    pub log_y: Option<bool>,
    /// Line patterns, in order, of the values of the column that sets the dash pattern (the
    /// first varying one; the only one, when alone); for `figure = "columns"` with a panel of
    /// several y columns, of the y columns in the order the panels list them.
    pub dashes: Option<Vec<LineStyle>>,
    /// Draw the standard top-hat line in `figure = "delta-c"` (default true).
    pub top_hat: Option<bool>,
    /// The top-hat line's pattern (default dashed; it is black).
    pub top_hat_style: Option<LineStyle>,
    /// Logarithmic Δ_c axis in `figure = "delta-c"` (the radius-ratio panel stays linear).
    pub log_delta_c: Option<bool>,
    /// Columns written to the table CSV (`figure = "table"`), in order.
    pub columns: Option<Vec<String>>,
}
