//! `deltac reproduce`: every `fig_*.toml` and `tab_*.toml` in runs/, then one index.html.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::atomic::write_atomic;
use crate::error::CliError;
use crate::resolve;
use crate::run::{self, RunOptions};

/// The repository's runs/ (next to this crate), else ./runs.
pub fn default_runs_dir() -> PathBuf {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../runs");
    if repo.is_dir() {
        repo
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
        .map_err(|e| CliError::output(runs, e))?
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

/// Run every paper run file into `out/<name>/`, copy each figure and table to `out/`, and
/// write `out/index.html`. Failing runs are listed in the index; the command then fails.
/// Without `resume`, each run's earlier point files are removed first.
pub fn reproduce(
    runs: &Path,
    out: &Path,
    only: &[String],
    resume: bool,
    opts: &RunOptions,
) -> Result<(), CliError> {
    let files = run_files(runs, only)?;
    if files.is_empty() {
        return Err(CliError::output(
            runs,
            "no fig_*.toml or tab_*.toml run files",
        ));
    }
    let started = Instant::now();
    let mut entries = Vec::new();
    for file in &files {
        let name = run::stem(file);
        let loaded = resolve::load(file)?;
        let t0 = Instant::now();
        let mut o = opts.clone();
        o.out = Some(out.join(&name));
        let points = out.join(&name).join("points");
        if !resume && points.is_dir() {
            std::fs::remove_dir_all(&points).map_err(|e| CliError::output(&points, e))?;
        }
        let result = run::run(file, &o);
        let seconds = t0.elapsed().as_secs_f64();
        let mut entry = Entry {
            name: name.clone(),
            table: None,
            title: loaded
                .run
                .output
                .title
                .clone()
                .unwrap_or_else(|| name.clone()),
            caption: loaded.run.output.caption.clone().unwrap_or_default(),
            files: Vec::new(),
            points: 0,
            seconds,
            error: None,
        };
        match result {
            Ok(summary) => {
                entry.points = summary.total;
                for f in &summary.figures {
                    let Some(fname) = f.file_name() else { continue };
                    let dest = out.join(fname);
                    let bytes = std::fs::read(f).map_err(|e| CliError::output(f, e))?;
                    write_atomic(&dest, &bytes)?;
                    if dest.extension().is_some_and(|x| x == "csv") {
                        entry.table = Some(String::from_utf8_lossy(&bytes).into_owned());
                    }
                    entry.files.push(PathBuf::from(fname));
                }
                eprintln!(
                    "deltac: {name}: {} point(s) in {seconds:.1} s",
                    summary.total
                );
            }
            Err(e) => {
                eprintln!("deltac: {name}: FAILED: {e}");
                entry.error = Some(e.to_string());
            }
        }
        entries.push(entry);
    }
    let total = started.elapsed().as_secs_f64();
    write_atomic(
        &out.join("index.html"),
        index_html(&entries, total).as_bytes(),
    )?;
    eprintln!(
        "deltac: reproduced {} run files in {total:.1} s -> {}",
        entries.len(),
        out.join("index.html").display()
    );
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
         The two shell-code run files (fig_results_realistic, fig_example) use a reduced resolution \
         (2000 shells, safety factors 10<sup>-3</sup>; the paper: 10<sup>4</sup>, 10<sup>-4</sup>) so that this page is made in under a minute.</p>",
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
        let _ = writeln!(h, "<figure id=\"{}\"><h2>{}</h2>", e.name, escape(&e.title));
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
    h.push_str("</body></html>\n");
    h
}
