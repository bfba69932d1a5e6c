//! `deltac reproduce`: every `fig_*.toml` and `tab_*.toml` in runs/, then one index.html.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::atomic::write_atomic;
use crate::error::CliError;
use crate::points::Shard;
use crate::resolve::{self, Loaded};
use crate::run::{self, RunOptions};
use crate::schedule;
use crate::schema::OneOrMany;

/// The paper's shell-code resolution (App. C): N_shells = 10⁴ …
pub const PAPER_SHELLS: u64 = 10_000;
/// … and safety factors 10⁻⁴.
pub const PAPER_SAFETY: f64 = 1e-4;

/// The repository's runs/ (next to this crate; as a plain path, not `crates/cli/../../runs`,
/// since messages name files under it), else ./runs.
pub fn default_runs_dir() -> PathBuf {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../runs");
    if repo.is_dir() {
        repo.canonicalize().unwrap_or(repo)
    } else {
        PathBuf::from("runs")
    }
}

/// One reproduced figure or table.
struct Entry {
    name: String,
    /// The table's CSV text, shown inline.
    table: Option<String>,
    title: String,
    caption: String,
    files: Vec<PathBuf>,
    points: usize,
    seconds: f64,
    error: Option<String>,
}

/// The paper's run files in `runs`, sorted by name (`only` restricts them).
fn run_files(runs: &Path, only: &[String]) -> Result<Vec<PathBuf>, CliError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(runs)
        .map_err(|e| CliError::io(runs, "listing the run files", &e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let stem = run::stem(p);
            p.extension().is_some_and(|x| x == "toml")
                && (stem.starts_with("fig_") || stem.starts_with("tab_"))
                && (only.is_empty() || only.contains(&stem))
        })
        .collect();
    files.sort();
    Ok(files)
}

/// Set a shell-code run file to the paper's resolution ([`PAPER_SHELLS`], [`PAPER_SAFETY`]).
fn at_paper_resolution(loaded: &mut Loaded) {
    let s = &mut loaded.run.shells;
    s.count = Some(OneOrMany::One(PAPER_SHELLS));
    s.safety = Some(OneOrMany::One(PAPER_SAFETY));
    (s.safety_dyn, s.safety_v, s.safety_a) = (None, None, None);
}

/// Whether a run file uses the shell code (it has a `[shells]` count).
fn uses_shells(loaded: &Loaded) -> bool {
    loaded.run.shells.count.is_some()
}

/// "N shells, safety S" of a shell run as it will run: the file's values under the
/// `--shells-count` cap and `--shells-safety` floor.
fn resolution(loaded: &Loaded, opts: &RunOptions) -> String {
    let s = &loaded.run.shells;
    let first = |k: &Option<OneOrMany<f64>>| match k {
        Some(OneOrMany::One(v)) => Some(*v),
        Some(OneOrMany::Many(v)) => v.first().copied(),
        None => None,
    };
    let count = match &s.count {
        Some(OneOrMany::One(n)) => Some(*n),
        Some(OneOrMany::Many(v)) => v.first().copied(),
        None => None,
    };
    let count = match (count, opts.overrides.shells_count) {
        (Some(n), Some(cap)) => Some(n.min(cap)),
        (n, _) => n,
    };
    let safety = first(&s.safety).or(first(&s.safety_dyn));
    let safety = match (safety, opts.overrides.shells_safety) {
        (Some(v), Some(floor)) => Some(v.max(floor)),
        (v, _) => v,
    };
    let paper = count == Some(PAPER_SHELLS) && safety == Some(PAPER_SAFETY);
    format!(
        "{} shells, safety {}{}",
        count.map_or_else(|| "default".into(), |n| n.to_string()),
        safety.map_or_else(|| "default".into(), crate::legend::power_of_ten),
        if paper {
            " (the paper's resolution)"
        } else {
            " (reduced; the paper: 10000 shells, safety 10^{−4})"
        }
    )
}

/// How `reproduce` runs the shell-code run files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShellRuns {
    /// Whole, like the others.
    Whole,
    /// Only this shard of each (`opts.shard`, as `deltac run --shard`): stored points only; the
    /// other run files, the figures and the index wait for [`ShellRuns::Collect`].
    Shard,
    /// Merge the shards' stored points (`deltac collect`), run the other run files, draw
    /// everything and write the index.
    Collect,
}

/// What `deltac reproduce` was asked for.
#[derive(Debug, Clone, Copy)]
pub struct Reproduce<'a> {
    /// Only these run files (stems; empty: all).
    pub only: &'a [String],
    /// Keep earlier stored points.
    pub resume: bool,
    /// The shell-code run files at the paper's resolution.
    pub paper: bool,
    /// Whole, one shard, or collected from shards.
    pub shells: ShellRuns,
}

/// Run every paper run file into `out/<name>/`, copy each figure and table to `out/`, and
/// write `out/index.html`. Failing runs are listed in the index; the command then fails.
/// Without `resume`, each run's earlier stored points are removed first (never by a shard,
/// whose directory other shards share). With `paper`, the shell-code run files run at the
/// paper's resolution (an estimate of the time is printed first and checked against the
/// cost cap, once for all of them); every shell-code figure's title says at which
/// resolution it was made. `shells` says whether the shell-code run files run whole, as
/// one shard, or are collected from their shards.
pub fn reproduce(
    runs: &Path,
    out: &Path,
    what: &Reproduce,
    opts: &RunOptions,
) -> Result<(), CliError> {
    let Reproduce {
        only,
        resume,
        paper,
        shells,
    } = *what;
    if (shells == ShellRuns::Shard) == (opts.shard == Shard::WHOLE) {
        return Err(CliError::Argument {
            flag: "--shard",
            value: format!("{}/{}", opts.shard.index, opts.shard.count),
            allowed: "a shard K/N with N ≥ 2 runs the shell-code run files' points only; \
                      without --shard, run whole or --collect"
                .to_string(),
        });
    }
    let files = run_files(runs, only)?;
    // one memo of the library stages for the estimate and every run
    let eval = deltac::Evaluator::new();
    if files.is_empty() {
        return Err(CliError::output(
            runs,
            "no fig_*.toml or tab_*.toml run files",
        ));
    }
    let mut all = Vec::new();
    for file in &files {
        let mut loaded = resolve::load(file)?;
        if paper && uses_shells(&loaded) {
            at_paper_resolution(&mut loaded);
        }
        all.push(loaded);
    }
    if paper && shells != ShellRuns::Collect {
        // one estimate and one cap check for every shell-code run file, before any runs
        let (mut runs_to_do, mut cost) = (0, 0.0);
        for (file, l) in files.iter().zip(&all).filter(|(_, l)| uses_shells(l)) {
            let mut o = opts.clone();
            o.out = Some(out.join(run::stem(file)));
            let (n, seconds) = run::estimate(l, &o, resume || shells == ShellRuns::Shard, &eval)?;
            runs_to_do += n;
            cost += seconds;
        }
        let threads = opts
            .threads
            .unwrap_or_else(rayon::current_num_threads)
            .max(1);
        let shard = if opts.shard == Shard::WHOLE {
            String::new()
        } else {
            format!(" in shard {}/{}", opts.shard.index, opts.shard.count)
        };
        eprintln!(
            "deltac: paper resolution ({PAPER_SHELLS} shells, safety {PAPER_SAFETY:e}){shard}: \
             {runs_to_do} shell run(s) (points and their convergence companions), estimated \
             {} of CPU time, about {} on {threads} thread(s) (--only to choose run files; \
             --resume continues an interrupted run; --shard K/N, then --collect, spreads it \
             over machines; {})",
            schedule::duration(cost),
            schedule::duration(cost / threads as f64),
            schedule::calibration_note()
        );
        schedule::check_cost(runs, runs_to_do, cost, opts.max_cost, threads, true)?;
    }
    let started = Instant::now();
    let mut entries = Vec::new();
    for (file, mut loaded) in files.iter().zip(all) {
        let name = run::stem(file);
        let shell_run = uses_shells(&loaded);
        if shells == ShellRuns::Shard && !shell_run {
            continue;
        }
        if shell_run {
            let res = resolution(&loaded, opts);
            let out = &mut loaded.run.output;
            out.title = Some(format!("{} [{res}]", out.title.clone().unwrap_or_default()));
        }
        let t0 = Instant::now();
        let mut o = opts.clone();
        o.out = Some(out.join(&name));
        let dir = out.join(&name);
        let points = dir.join("points");
        let collect = shell_run && shells == ShellRuns::Collect;
        if !resume && shells == ShellRuns::Whole && points.is_dir() {
            std::fs::remove_dir_all(&points)
                .map_err(|e| CliError::io(&points, "removing the old point store", &e))?;
        }
        if !shell_run {
            o.shard = Shard::WHOLE;
        }
        // (points, evaluated now, complete, figure files)
        let result = if collect {
            run::collect(&dir, true).and_then(|figures| {
                Ok((run::plan(&loaded, opts.overrides)?.len(), 0, true, figures))
            })
        } else {
            run::run_loaded_with(&loaded, &o, &eval)
                .map(|s| (s.total, s.evaluated, s.complete, s.figures))
        };
        let seconds = t0.elapsed().as_secs_f64();
        // Collected points were run by the shards: their title (and its resolution) is the
        // one in the directory's resolved.toml, whatever this invocation's flags say.
        let title = if collect {
            crate::resolve::load(&dir.join("resolved.toml"))
                .ok()
                .and_then(|on_disk| on_disk.run.output.title)
        } else {
            None
        };
        let mut entry = Entry {
            name: name.clone(),
            table: None,
            title: title
                .or_else(|| loaded.run.output.title.clone())
                .unwrap_or_else(|| name.clone()),
            caption: loaded.run.output.caption.clone().unwrap_or_default(),
            files: Vec::new(),
            points: 0,
            seconds,
            error: None,
        };
        match result {
            Ok((total, evaluated, complete, figures)) => {
                entry.points = total;
                for f in &figures {
                    let Some(fname) = f.file_name() else { continue };
                    let dest = out.join(fname);
                    let bytes = std::fs::read(f)
                        .map_err(|e| CliError::io(f, "reading the figure to copy", &e))?;
                    write_atomic(&dest, &bytes)?;
                    if dest.extension().is_some_and(|x| x == "csv") {
                        entry.table = Some(String::from_utf8_lossy(&bytes).into_owned());
                    }
                    entry.files.push(PathBuf::from(fname));
                }
                if complete {
                    eprintln!("deltac: {name}: {total} point(s) in {seconds:.1} s");
                } else {
                    eprintln!(
                        "deltac: {name}: shard {}/{}: {evaluated} of {total} point(s) in {seconds:.1} s",
                        opts.shard.index, opts.shard.count
                    );
                }
            }
            Err(e) => {
                eprintln!("deltac: {name}: FAILED: {e}");
                entry.error = Some(e.to_string());
            }
        }
        entries.push(entry);
    }
    let total = started.elapsed().as_secs_f64();
    if shells == ShellRuns::Shard {
        eprintln!(
            "deltac: shard {}/{} done in {total:.1} s; when every shard is, run `deltac reproduce \
             --collect` with the same --out and flags",
            opts.shard.index, opts.shard.count
        );
        return failures(out, &entries);
    }
    write_atomic(
        &out.join("index.html"),
        index_html(&entries, total).as_bytes(),
    )?;
    eprintln!(
        "deltac: reproduced {} run files in {total:.1} s -> {}",
        entries.len(),
        out.join("index.html").display()
    );
    failures(out, &entries)
}

/// Err naming the failed run files, if any.
fn failures(out: &Path, entries: &[Entry]) -> Result<(), CliError> {
    let failed: Vec<&str> = entries
        .iter()
        .filter(|e| e.error.is_some())
        .map(|e| e.name.as_str())
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::output(
            out,
            format!("{} run file(s) failed: {}", failed.len(), failed.join(", ")),
        ))
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn index_html(entries: &[Entry], total: f64) -> String {
    let mut h = String::from(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>deltac: the paper reproduced</title>\n\
         <style>body{font-family:sans-serif;max-width:1200px;margin:auto;padding:1em}\
         img{max-width:100%;border:1px solid #ddd}figure{margin:2em 0}td,th{padding:2px 8px;text-align:left}\
         .err{color:#b00}</style></head><body>\n\
         <h1>Rubin &amp; Loeb, virialization overdensity: figures and tables reproduced by deltac</h1>\n",
    );
    let _ = writeln!(
        h,
        "<p>{} run files in {total:.1} s (deltac {}). Each section shows one run file of <code>runs/</code>; \
         its full results are in <code>NAME/results.csv</code> and <code>NAME/results.json</code>. \
         The two shell-code run files (fig_results_realistic, fig_example) say their resolution in their titles: \
         by default a reduced one (2000 shells, safety factors 10<sup>-3</sup>), so that this page is made in about a minute; \
         <code>deltac reproduce --paper-resolution</code> runs them at the paper's (10<sup>4</sup> shells, 10<sup>-4</sup>). \
         <a href=\"#errata\">Where we differ from the paper</a> is listed at the end.</p>",
        entries.len(),
        env!("CARGO_PKG_VERSION")
    );
    h.push_str("<table><tr><th>run file</th><th>points</th><th>seconds</th></tr>\n");
    for e in entries {
        let _ = writeln!(
            h,
            "<tr><td><a href=\"#{0}\">{0}</a></td><td>{1}</td><td>{2:.2}</td></tr>",
            e.name, e.points, e.seconds
        );
    }
    h.push_str("</table>\n");
    for e in entries {
        let _ = writeln!(
            h,
            "<figure id=\"{}\"><h2>{}</h2>",
            e.name,
            crate::markup::html(&e.title)
        );
        if let Some(err) = &e.error {
            let _ = writeln!(h, "<p class=\"err\">failed: {}</p>", escape(err));
        }
        for f in &e.files {
            let f = f.to_string_lossy();
            if f.ends_with(".png") {
                let _ = writeln!(h, "<img src=\"{f}\" alt=\"{}\">", e.name);
            } else if f.ends_with(".csv") {
                let _ = writeln!(h, "<p>table: <a href=\"{f}\">{f}</a></p>");
            } else if f.ends_with(".svg") {
                let _ = writeln!(h, "<p><a href=\"{f}\">SVG</a></p>");
            }
        }
        if let Some(table) = &e.table {
            h.push_str("<table border=\"1\" style=\"border-collapse:collapse\">\n");
            for (i, line) in table.lines().enumerate() {
                let cell = if i == 0 { "th" } else { "td" };
                h.push_str("<tr>");
                for v in line.split(',') {
                    let _ = write!(h, "<{cell}>{}</{cell}>", escape(v));
                }
                h.push_str("</tr>\n");
            }
            h.push_str("</table>\n");
        }
        let _ = writeln!(
            h,
            "<figcaption>{} <a href=\"{}/results.csv\">results.csv</a></figcaption></figure>",
            escape(&e.caption),
            e.name
        );
    }
    h.push_str(ERRATA);
    h.push_str("</body></html>\n");
    h
}

/// The section "Where we differ from the paper": each entry with its evidence (a run file of
/// runs/ or a test).
const ERRATA: &str = r#"<section id="errata"><h2>Where we differ from the paper</h2>
<ol>
<li><b>The sign of Ω<sub>Λ</sub>(z<sub>c</sub>) in eq:fitting_di_ai.</b> The fitted seed is δ<sub>c</sub>(z<sub>c</sub>)/D(z<sub>c</sub>) with the Carroll–Press–Turner growth of App. B, whose braces read Ω<sub>m</sub><sup>4/7</sup> <b>−</b> Ω<sub>Λ</sub> + (1 + Ω<sub>m</sub>/2)(1 + Ω<sub>Λ</sub>/70); the printed fit has <b>+</b>Ω<sub>Λ</sub>(z<sub>c</sub>). We use the minus sign. For (Ω<sub>m</sub>, Ω<sub>Λ</sub>) = (0.27, 0.73), δ̄<sub>i</sub>(R<sub>i</sub>)/a<sub>i</sub>:
<table border="1" style="border-collapse:collapse"><tr><th>z<sub>c</sub></th><th>exact (root of eq:collapse_time = eq:friedmann)</th><th>fit, corrected sign</th><th>fit as printed</th></tr>
<tr><td>0</td><td>2.203296</td><td>2.207831 (+0.21%)</td><td>5.829429 (+164.6%)</td></tr>
<tr><td>1</td><td>3.557544</td><td>3.555491 (−0.058%)</td><td>4.465975 (+25.5%)</td></tr>
<tr><td>10</td><td>18.557830</td><td>18.557742 (−0.0005%)</td><td>18.587889 (+0.16%)</td></tr></table>
The corrected form has the accuracy the paper claims (~0.25% near z<sub>c</sub> = 0); the printed one is off by a factor 2.6 today. Evidence: <code>crates/cosmo/tests/seed.rs</code> (<code>corrected_fit_reproduces_the_claimed_accuracy_and_the_printed_one_does_not</code>), <code>tests/cosmo_reference.rs</code>; used by fig_density_profiles_gen, fig_results_realistic and tab_nu_table (<code>seed = "fit"</code>).</li>
<li><b>(δ̄<sub>i</sub>(0)/δ̄<sub>i</sub>(R<sub>i</sub>))<sub>max</sub> at z<sub>c</sub> = 0.</b> The paper prints 1.479450 for (0.27, 0.73); we find 1.4794973629 (root of eq:t_ta_max to 10<sup>−14</sup>, with the exact seed), 4.7×10<sup>−5</sup> higher. The limit moves by 0.38 times any relative change of the seed and by 0.31 per unit change of Ω<sub>m</sub>: the printed digits follow from a seed 1.2×10<sup>−4</sup> low (a collapse-time or seed solve converged to ~10<sup>−4</sup>) or from Ω<sub>m</sub> = 0.26985; the fitted seed instead gives 1.48026, so the paper did not use the fit here. The first five digits agree. Evidence: fig_d_max_v_zc; <code>crates/collapse/tests/mapping.rs</code> (<code>no_crossing_limit_in_lcdm_today</code>), <code>crates/cli/tests/runs.rs</code> (<code>fig_d_max_v_zc</code>).</li>
<li><b>The reference density of the mass-function rescaling (fig:mass_func, the abstract).</b> Watson et al.'s f<sub>Δ</sub>/f<sub>178</sub> takes Δ relative to the <i>mean</i> matter density; our Δ<sub>c</sub> is relative to the critical density, so it enters as Δ<sub>c</sub>/Ω<sub>m</sub>(z). Done so, the enhancement today (NFW c = 5, β = 0.1 … 7) is 1.03 to 1.48, and below 1.1 for β = 7 at every mass. The abstract's "enhanced at all halo masses by a factor of a few" follows instead when Δ<sub>c</sub>(critical) is passed as if it were Δ<sub>mean</sub>: that gives 1.43 to 2.25 today at every mass for every slope (up to 4.3 at z = 1). fig_mass_func draws that reading as thin dashed curves beside ours. At z = 3, where Ω<sub>m</sub>(z) ≈ 0.98, the two readings nearly coincide and the large enhancements there (up to 28 for β = 0.1 at 10<sup>15</sup> M<sub>⊙</sub>/h) are real. With the c = 4 of an earlier draft of our run file, β = 7 today has Δ<sub>mean</sub> above 178 and its abundance falls, contrary to the caption's "raises". Evidence: fig_mass_func; <code>crates/cli/tests/runs.rs</code> (<code>fig_mass_func</code>: both readings against an independent evaluation of Watson et al.'s eqs. 13–15).</li>
<li><b>fig:ke_u_v_beta's caption says "the former two quantities are independent of cosmology since they are computed directly from the NFW profile".</b> Those are the <i>latter</i> two (𝒰<sub>vir</sub> and 𝒰<sup>Λ</sup><sub>vir</sub>); 𝒦<sub>ta</sub> and 𝒰<sub>ta</sub> depend on the cosmology through the mapping. Evidence: fig_ke_u_v_beta (U<sub>vir</sub> against an independent Simpson quadrature of the NFW profile in <code>crates/cli/tests/runs.rs</code>), fig_non_dim_energies (𝒦<sub>ta</sub>, 𝒰<sub>ta</sub> varying with z<sub>c</sub> in ΛCDM).</li>
<li><b>fig:physical_cond_at_ta's caption orders the curves "from top line to bottom line: β = 7, 3, 1, 0.5 and 0.1" in all panels.</b> That holds for the velocity panel if it shows 𝓋<sup>2</sup> of eq:v_def (which we now plot, on a log axis) and for the mass panel, but not for the density: every profile has mean density 1 inside the sphere, so the density curves must cross (steep profiles are above at the centre and below near the edge). Evidence: fig_physical_cond_at_ta; <code>crates/cli/tests/runs.rs</code> (<code>fig_physical_cond_at_ta</code> checks the 𝓋<sup>2</sup> ordering and the crossing).</li>
<li><b>The BBKS fit to θ (BBKS eq. 6.14) is quoted as 1% accurate for 0.4 &lt; γ &lt; 0.7, 1 &lt; γν &lt; 3.</b> Against the exact integral ratio of App. B it is within 0.78% for γν ≤ 2 but reaches 2.58% at the corner γ → 0.4, γν → 3 (both θ values confirmed by 25-digit quadrature), and 5% outside the range (γ = 0.7, γν = 6). We use the exact ratio. Evidence: <code>crates/peaks/tests/statistics.rs</code> (<code>bbks_fit_inside_its_stated_range</code>, <code>theta_outside_fit_range_and_asymptote</code>); fig_nu_theta, tab_nu_table.</li>
<li><b>fig:results_realistic.</b> As in the paper, the top-hat line is left out ("it goes significantly above 120"); we run to z<sub>c</sub> = 10 on a grid dense below z<sub>c</sub> = 2, where the curves bend. Evidence: fig_results_realistic.</li>
<li><b>App. C: Δ<sub>c</sub> needs no shell code, and the shell code's Δ<sub>c</sub> sits about 2/N high.</b> eq:cubic_gen uses the turn-around energies only through their total B = 𝒰<sub>ta</sub> − 𝒦<sub>ta</sub> + ζ𝒰<sup>Λ</sup><sub>ta</sub>, and the total energy of the shells is conserved through every crossing and reflection ("these equations only assume global conservation of energy"), so B = 𝔛<sub>ta</sub>[(5/3) m<sub>4</sub> δ̄<sub>i</sub>(R<sub>i</sub>)/a<sub>i</sub> − Ω<sub>k</sub>/Ω<sub>m</sub>] with m<sub>4</sub> = 5∫<sub>0</sub><sup>1</sup> x<sup>4</sup> δ̄<sub>i</sub>(x)/δ̄<sub>i</sub>(R<sub>i</sub>) dx for every profile whose outer shell is not crossed before turn-around. On the paper's crossing run (β = 1, central ratio 3, WMAP7, z<sub>c</sub> = 0, NFW c = 4) the identity gives Δ<sub>c</sub> = 58.0165; the shell code (block steps, c = 10<sup>−3</sup>) gives 58.137 at N = 10<sup>3</sup> and 58.040 at 4·10<sup>3</sup>, tending to it as about +2/N: its starting shells' own energy, the identity's discrete sum over its mass bins, is 0.3/N to 0.7/N above the continuum's, and the run keeps that energy to its energy error. Every shell-code Δ<sub>c</sub> of the paper, at N = 10<sup>4</sup>, is therefore about 2·10<sup>−4</sup> high. Every shell point here reports <code>delta_c_identity</code> beside its own Δ<sub>c</sub>. Evidence: <code>tests/energy_identity.rs</code>; fig_results_realistic (its <code>delta_c_identity</code> column).</li>
<li><b>App. C's step length ℓ<sub>max</sub> = R<sub>0</sub>.</b> R<sub>0</sub> is the outer radius at the start, so the velocity and acceleration criteria, c<sub>v</sub>ℓ<sub>max</sub>/|v| and c<sub>a</sub>(ℓ<sub>max</sub>/|a|)<sup>1/2</sup>, change with the start: from a = 10<sup>−3</sup> R<sub>0</sub> is 213× smaller than at the paper's t<sub>0</sub>, and the run took 22× the steps (760 167 against 34 480 for central ratio 3 at N = 10<sup>3</sup>, c = 10<sup>−3</sup>). We take ℓ<sub>max</sub> = 𝔛<sub>c</sub>R<sub>i</sub>/a<sub>i</sub>, the length the inner sphere is fixed in (0.01 R<sub>0</sub> in the paper). From t<sub>0</sub>, where R<sub>0</sub> is within 2–24 % of it, power-law runs are bit for bit what they were (the dynamical time sets their step) and fig_results_realistic's peaks move by at most 0.8 of their error bars (2 % more steps in all); from the early start a run takes the t<sub>0</sub> run's steps plus its expansion's (39 103). Evidence: <code>crates/shellsim/tests/simulate.rs</code> (<code>the_step_does_not_depend_on_the_start</code>).</li>
<li><b>fig:density_profiles_gen's lower panels</b> compare the two smoothing scales of the 10<sup>9</sup> M<sub>⊙</sub>/h halo at z<sub>c</sub> = 0 and at z<sub>c</sub> = 10, one panel each; they are a second run file here, fig_density_profiles_gen_lower.</li>
</ol></section>
"#;

#[cfg(test)]
mod tests {
    use super::ERRATA;

    const BLESS: &str = "DELTAC_BLESS=1 cargo test -p deltac-runs errata";

    /// docs/errata.md: the index's section "Where we differ from the paper" as a page of its
    /// own (markdown shows its HTML as it is).
    fn errata_page() -> String {
        let list = ERRATA
            .strip_prefix(r#"<section id="errata"><h2>Where we differ from the paper</h2>"#)
            .and_then(|s| s.strip_suffix("</section>\n"))
            .expect("ERRATA is one section with its heading");
        format!(
            "# Where we differ from the paper\n\n<!-- generated from crates/runs/src/reproduce.rs \
             (ERRATA, the last section of `deltac reproduce`'s index.html); regenerate with \
             {BLESS} -->\n\nThe paper's errata and the places where deltac departs from it, each \
             with the run file or test that shows it.\n{list}"
        )
    }

    #[test]
    fn the_errata_page_is_the_index_section() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/errata.md");
        let want = errata_page();
        if std::env::var("DELTAC_BLESS").as_deref() == Ok("1") {
            std::fs::write(path, &want).expect("docs/errata.md written");
            return;
        }
        let have = std::fs::read_to_string(path).unwrap_or_default();
        assert!(have == want, "docs/errata.md is not ERRATA's; run {BLESS}");
    }
}
