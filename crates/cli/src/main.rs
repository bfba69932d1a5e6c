//! `deltac`: the profile-dependent virialization overdensity Δ_c from TOML run files.
//!
//! `deltac run FILE` sweeps a run file's lists, evaluates each point with the physics crates
//! (cosmo → profiles → collapse/virial → peaks → shellsim) and writes `resolved.toml`,
//! `points/` (the point store), `results.csv`, `results.parquet`, `results.json` and a
//! figure; `deltac collect DIR` merges the points of a sharded run; `deltac reproduce` redraws every figure and table of the paper.
//!
//! Exit status: 0 on success; 1 when a command fails (a bad run file or value, a failed
//! point, a directory in use by another run or belonging to another run file, missing
//! points at collect, an I/O error), with one line `deltac: error: …` on stderr; 2 for a
//! malformed command line (unknown flag or subcommand, missing argument), reported by the
//! argument parser with a usage line.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use deltac_runs::error::CliError;
use deltac_runs::points::Shard;
use deltac_runs::resolve::Overrides;
use deltac_runs::{reproduce, run};

/// Command line.
#[derive(Debug, Parser)]
#[command(
    name = "deltac",
    version,
    about = "Virialization overdensity Δ_c for general initial and final halo profiles (Rubin & Loeb)",
    after_help = "Exit status: 0 success; 1 the command failed (bad run file or value, failed point, \
                  directory in use or owned by another run file, missing points, I/O error); \
                  2 malformed command line."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Settings shared by `run` and `reproduce`.
#[derive(Debug, clap::Args)]
struct Common {
    /// Threads for the points (default: all cores; at most the cores of this machine).
    #[arg(long)]
    threads: Option<usize>,
    /// Cap every shell simulation at N shells (for quick checks and tests).
    #[arg(long, value_name = "N")]
    shells_count: Option<u64>,
    /// Raise every shell safety factor to at least S (for quick checks and tests).
    #[arg(long, value_name = "S")]
    shells_safety: Option<f64>,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
    /// Refuse a run whose shell runs are estimated at more than SECONDS of CPU time
    /// (default 3600; the estimate is printed for runs above a minute).
    #[arg(long, value_name = "SECONDS")]
    max_cost: Option<f64>,
}

impl Common {
    fn overrides(&self) -> Result<Overrides, CliError> {
        if let Some(n) = self.shells_count
            && n < 2
        {
            return Err(CliError::Argument {
                flag: "--shells-count",
                value: n.to_string(),
                allowed: "allowed N ≥ 2".to_string(),
            });
        }
        if let Some(s) = self.shells_safety
            && !(s.is_finite() && s > 0.0)
        {
            return Err(CliError::Argument {
                flag: "--shells-safety",
                value: s.to_string(),
                allowed: "allowed S > 0".to_string(),
            });
        }
        Ok(Overrides {
            shells_count: self.shells_count,
            shells_safety: self.shells_safety,
        })
    }

    fn max_cost(&self) -> Result<Option<f64>, CliError> {
        match self.max_cost {
            Some(s) if !(s.is_finite() && s >= 0.0) => Err(CliError::Argument {
                flag: "--max-cost",
                value: s.to_string(),
                allowed: "allowed 0 ≤ SECONDS < ∞ (estimated CPU seconds)".to_string(),
            }),
            other => Ok(other),
        }
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a run file: every point of its sweep, then results.json/.csv and its figure.
    Run {
        /// The run file (TOML).
        file: PathBuf,
        /// Output directory (overrides output.dir).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Run only points K, K+N, K+2N, … (0 ≤ K < N); merge with `deltac collect`.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Do not draw the figure.
        #[arg(long)]
        no_plots: bool,
        #[command(flatten)]
        common: Common,
    },
    /// Merge the stored points of a (sharded) run directory into its results files.
    Collect {
        /// The run's output directory (holding resolved.toml and points/).
        dir: PathBuf,
        /// Do not draw the figure.
        #[arg(long)]
        no_plots: bool,
    },
    /// Run every file in runs/ and write each figure, table and an index.html.
    Reproduce {
        /// Output directory.
        #[arg(long, default_value = "out/reproduce")]
        out: PathBuf,
        /// Directory of run files (default: the repository's runs/).
        #[arg(long)]
        runs: Option<PathBuf>,
        /// Only these run files (names without .toml).
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
        /// Keep stored points from an earlier reproduce in the same directory (default: every
        /// point is recomputed, so a rebuilt deltac never reuses old numbers).
        #[arg(long)]
        resume: bool,
        /// Run the shell-code figures at the paper's resolution (10⁴ shells, safety 10⁻⁴);
        /// prints an estimate of the running time first.
        #[arg(long)]
        paper_resolution: bool,
        /// Run only points K, K+N, … of the shell-code run files (stored points only; 0 ≤ K < N);
        /// then `reproduce --collect` with the same flags draws everything.
        #[arg(long, value_name = "K/N", conflicts_with = "collect")]
        shard: Option<String>,
        /// Merge the shell-code run files' shards, run the others, draw every figure and
        /// write index.html.
        #[arg(long)]
        collect: bool,
        #[command(flatten)]
        common: Common,
    },
}

fn main() -> ExitCode {
    match real_main() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("deltac: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn real_main() -> Result<(), CliError> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            file,
            out,
            shard,
            no_plots,
            common,
        } => {
            let opts = run::RunOptions {
                out,
                shard: shard.as_deref().map_or(Ok(Shard::WHOLE), Shard::parse)?,
                threads: common.threads,
                overrides: common.overrides()?,
                no_plots,
                quiet: common.quiet,
                max_cost: common.max_cost()?,
                json: false,
            };
            let s = run::run(&file, &opts)?;
            if s.complete {
                eprintln!(
                    "deltac: {} points ({} evaluated{} in {:.2} s) -> {}",
                    s.total,
                    s.evaluated,
                    companions(s.companions),
                    s.elapsed.as_secs_f64(),
                    s.dir.join("results.csv").display()
                );
            } else {
                eprintln!(
                    "deltac: shard {}: {} of {} points evaluated{} in {:.2} s -> {}; run `deltac collect {}` when all shards are done",
                    shard.unwrap_or_default(),
                    s.evaluated,
                    s.total,
                    companions(s.companions),
                    s.elapsed.as_secs_f64(),
                    s.dir.join("points").display(),
                    s.dir.display()
                );
            }
            Ok(())
        }
        Command::Collect { dir, no_plots } => {
            run::collect(&dir, !no_plots)?;
            eprintln!("deltac: collected -> {}", dir.join("results.csv").display());
            Ok(())
        }
        Command::Reproduce {
            out,
            runs,
            only,
            resume,
            paper_resolution,
            shard,
            collect,
            common,
        } => {
            let runs = runs.unwrap_or_else(reproduce::default_runs_dir);
            let mut opts = common_opts(&common)?;
            let shells = match (&shard, collect) {
                (Some(s), _) => {
                    opts.shard = Shard::parse(s)?;
                    reproduce::ShellRuns::Shard
                }
                (None, true) => reproduce::ShellRuns::Collect,
                (None, false) => reproduce::ShellRuns::Whole,
            };
            let r = reproduce::Reproduce {
                only: &only,
                resume,
                paper: paper_resolution,
                shells,
            };
            reproduce::reproduce(&runs, &out, &r, &opts)
        }
    }
}

/// ", with N companion runs" where convergence companions were evaluated.
fn companions(n: usize) -> String {
    if n == 0 {
        String::new()
    } else {
        format!(", with {n} companion run(s)")
    }
}

fn common_opts(c: &Common) -> Result<run::RunOptions, CliError> {
    Ok(run::RunOptions {
        out: None,
        shard: Shard::WHOLE,
        threads: c.threads,
        overrides: c.overrides()?,
        no_plots: false,
        quiet: c.quiet,
        max_cost: c.max_cost()?,
        json: false,
    })
}
