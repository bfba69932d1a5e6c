//! deltac's run files as a library: run files, sweeps, the point store, results and figures
//! over the `deltac` library crate. The `deltac` command (crate `deltac-cli`: its arguments)
//! and `deltac.run` in Python are its two front ends. The modules form one way: `schema` (the run
//! file as written; `keys`: the reference table of its keys) → `sweep` (its points) →
//! `resolve` (validated library inputs) → `evaluate` (the library call; `convergence`:
//! companion points and error columns) → `points`/`store` (keys and the point store) →
//! `output`/`results` (columns and the results files) → `legend` (labels and line styles) →
//! `figures`/`curves` (panels from stored results) → `plot` (PNG and SVG, labels set by
//! `markup`). `run` (ordered by `schedule`: cost estimates, the cap, costliest first) and
//! `reproduce` drive them; the `deltac` binary and the Python package call `run`.

pub mod atomic;
pub mod convergence;
pub mod curves;
pub mod error;
pub mod evaluate;
pub mod figures;
pub mod fingerprint;
pub mod hash;
pub mod keys;
pub mod legend;
pub mod lock;
pub mod markup;
pub mod output;
pub mod plot;
pub mod points;
pub mod progress;
pub mod reproduce;
pub mod resolve;
pub mod results;
pub mod run;
pub mod schedule;
pub mod schema;
pub mod store;
pub mod sweep;
pub mod traces;
