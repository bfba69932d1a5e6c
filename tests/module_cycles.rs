//! The modules of every crate form a DAG (issue 22: "no module cycles inside a crate").
//!
//! Read from each crate's own `src/*.rs` (its unit tests, after `#[cfg(test)]`, left out:
//! a test may use any module), so an import added against the layering fails here and
//! names the cycle. A module M depends on N when M's code (comments stripped) names
//! `crate::N` — in a `use crate::N::…`, a grouped `use crate::{N::…, …}` or a qualified path
//! `crate::N::…` — or calls a method that N adds to a type defined elsewhere (an extension
//! `impl Cosmology { … }` such as `age` or `growth`), which needs no import to be called.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A dependency edge with the line of source that makes it (for the failure message).
type Graph = BTreeMap<String, BTreeMap<String, String>>;

/// The code of a file with `//` comments (doc comments included) removed, line by line.
fn strip_comments(text: &str) -> Vec<String> {
    text.lines()
        .map(|line| match line.find("//") {
            Some(at) => line[..at].to_string(),
            None => line.to_string(),
        })
        .collect()
}

/// The leading identifier of `s`.
fn ident(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

/// The modules named right after each `crate::` in `code`: `crate::a::…` gives a,
/// `crate::{a::…, b, c::{…}}` gives a, b and c (the group may span lines).
fn crate_paths(code: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("crate::") {
        // `crate` must be a whole word (not `my_crate::`).
        let before = rest[..at].chars().next_back();
        rest = &rest[at + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let tail = rest.trim_start();
        if let Some(group) = tail.strip_prefix('{') {
            // Top-level items of the brace group.
            let (mut depth, mut item_start) = (0usize, true);
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => item_start = true,
                    c if item_start && (c.is_alphanumeric() || c == '_') => {
                        found.push(ident(&group[i..]).to_string());
                        item_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            found.push(ident(tail).to_string());
        }
    }
    found
}

/// The `pub`/`pub(crate)` method names of each inherent `impl T {` block whose type T the
/// file does not define itself (an extension of a type from another module).
fn extension_methods(code: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("\nimpl ") {
        rest = &rest[at + "\nimpl ".len()..];
        let Some(open) = rest.find('{') else { break };
        let header = &rest[..open];
        let ty = ident(header.trim());
        let defined_here = ["struct ", "enum ", "type "].iter().any(|kw| {
            code.match_indices(&format!("{kw}{ty}")).any(|(i, m)| {
                ident(&code[i + m.len()..]).is_empty() // a whole word, not a longer name
            })
        });
        if header.contains(" for ") || header.contains('<') || defined_here {
            continue;
        }
        // The block's body, to its matching brace.
        let body = &rest[open + 1..];
        let mut depth = 0usize;
        let mut end = body.len();
        for (i, c) in body.char_indices() {
            match c {
                '{' => depth += 1,
                '}' if depth == 0 => {
                    end = i;
                    break;
                }
                '}' => depth -= 1,
                _ => {}
            }
        }
        for line in body[..end].lines() {
            let line = line.trim_start();
            for prefix in ["pub fn ", "pub(crate) fn "] {
                if let Some(sig) = line.strip_prefix(prefix) {
                    names.push(ident(sig).to_string());
                }
            }
        }
    }
    names
}

/// The dependency graph of the modules in `src` (one file per module; `lib.rs`, the root
/// that only declares and re-exports them, is not a module of the graph).
fn module_graph(src: &Path) -> Graph {
    let mut code = BTreeMap::new();
    for entry in std::fs::read_dir(src).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_str().unwrap().to_string();
        if path.extension().is_some_and(|e| e == "rs") && name != "lib" && name != "main" {
            let text = std::fs::read_to_string(&path).unwrap();
            let mut lines = strip_comments(&text);
            if let Some(tests) = lines.iter().position(|l| l.trim() == "#[cfg(test)]") {
                lines.truncate(tests);
            }
            code.insert(name, lines);
        }
    }
    let modules: BTreeSet<String> = code.keys().cloned().collect();
    let mut graph: Graph = modules
        .iter()
        .map(|m| (m.clone(), BTreeMap::new()))
        .collect();
    let mut add = |from: &str, to: &str, why: String| {
        if from != to && modules.contains(to) {
            graph
                .get_mut(from)
                .unwrap()
                .entry(to.to_string())
                .or_insert(why);
        }
    };
    // Imports and qualified paths.
    for (module, lines) in &code {
        let joined = lines.join("\n");
        for target in crate_paths(&joined) {
            let why = lines
                .iter()
                .enumerate()
                .find(|(_, l)| l.contains("crate::") && l.contains(target.as_str()))
                .map_or(format!("crate::{target}"), |(i, l)| {
                    format!("{module}.rs:{}: {}", i + 1, l.trim())
                });
            add(module, &target, why);
        }
    }
    // Calls of methods another module adds to a foreign type.
    for (owner, lines) in &code {
        let joined = format!("\n{}", lines.join("\n"));
        for method in extension_methods(&joined) {
            for (module, lines) in &code {
                if let Some((i, l)) = lines
                    .iter()
                    .enumerate()
                    .find(|(_, l)| l.contains(&format!(".{method}(")))
                {
                    let why = format!(
                        "{module}.rs:{}: {} (method `{method}` defined in {owner}.rs)",
                        i + 1,
                        l.trim()
                    );
                    add(module, owner, why);
                }
            }
        }
    }
    graph
}

/// A cycle of `graph` as a closed walk [m, …, m], if it has one (depth-first search).
fn find_cycle(graph: &Graph) -> Option<Vec<String>> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        OnStack,
        Done,
    }
    fn visit(
        node: &str,
        graph: &Graph,
        mark: &mut BTreeMap<String, Mark>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        mark.insert(node.to_string(), Mark::OnStack);
        stack.push(node.to_string());
        for next in graph.get(node).into_iter().flat_map(|e| e.keys()) {
            match mark.get(next.as_str()).copied().unwrap_or(Mark::New) {
                Mark::OnStack => {
                    let from = stack.iter().position(|m| m == next).unwrap();
                    let mut cycle = stack[from..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                Mark::New => {
                    if let Some(cycle) = visit(next, graph, mark, stack) {
                        return Some(cycle);
                    }
                }
                Mark::Done => {}
            }
        }
        stack.pop();
        mark.insert(node.to_string(), Mark::Done);
        None
    }
    let mut mark = BTreeMap::new();
    for node in graph.keys() {
        if mark.get(node.as_str()).copied().unwrap_or(Mark::New) == Mark::New
            && let Some(cycle) = visit(node, graph, &mut mark, &mut Vec::new())
        {
            return Some(cycle);
        }
    }
    None
}

/// The cycle with the source line behind each of its edges.
fn describe(cycle: &[String], graph: &Graph) -> String {
    let mut text = cycle.join(" -> ");
    for pair in cycle.windows(2) {
        text += &format!(
            "\n  {} -> {}: {}",
            pair[0], pair[1], graph[&pair[0]][&pair[1]]
        );
    }
    text
}

/// The `src` directory of every crate of the workspace.
fn crate_sources() -> Vec<PathBuf> {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates");
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&crates)
        .unwrap()
        .map(|e| e.unwrap().path().join("src"))
        .filter(|src| src.is_dir())
        .collect();
    dirs.sort();
    dirs
}

#[test]
fn no_crate_has_a_module_cycle() {
    let sources = crate_sources();
    assert!(sources.len() >= 10, "the crates: {sources:?}");
    let cycles: Vec<String> = sources
        .iter()
        .filter_map(|src| {
            let graph = module_graph(src);
            let name = src.parent().unwrap().file_name().unwrap().to_string_lossy();
            find_cycle(&graph).map(|c| format!("{name}: {}", describe(&c, &graph)))
        })
        .collect();
    assert!(cycles.is_empty(), "module cycles:\n{}", cycles.join("\n"));
}

#[test]
fn the_reader_sees_the_edges_that_exist() {
    // An empty graph would pass the search: the reader must see real edges, of every kind.
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates");
    let cosmo = module_graph(&crates.join("cosmo/src"));
    for (from, to) in [
        ("orbit", "cosmology"),
        ("seed", "orbit"),
        ("seed", "growth"),
        ("age", "orbit"),
        ("seed", "age"), // `cosmo.age(a_c)`: a method age.rs adds to `Cosmology`
    ] {
        assert!(
            cosmo[from].contains_key(to),
            "expected the edge {from} -> {to}; graph: {cosmo:#?}"
        );
    }
    // the error module depends on no other (deltac's once did, through the halo's error)
    let deltac = module_graph(&crates.join("deltac/src"));
    assert!(deltac["halo"].contains_key("error") && deltac["error"].is_empty());
    // a unit test's imports are not the module's (runs' figures tests use `run`)
    let runs = module_graph(&crates.join("runs/src"));
    assert!(runs["run"].contains_key("figures") && !runs["figures"].contains_key("run"));
}

#[test]
fn the_checker_finds_a_planted_cycle() {
    // The parser on the import forms the crate uses, and the search on a graph with a cycle.
    let code = "use crate::cosmology::{Cosmology, check_scale_factor};\n\
                use crate::{error::CosmoError, orbit::{ShellOrbit, turnaround_radius}, seed};\n\
                let x = crate::growth::cpt_braces(1.0, 0.0); my_crate::age::f();";
    assert_eq!(
        crate_paths(code),
        ["cosmology", "error", "orbit", "seed", "growth"]
    );
    let ext = "\nuse crate::cosmology::Cosmology;\nimpl Cosmology {\n    pub fn age(&self) {}\n    \
               fn private(&self) {}\n}\nimpl ShellOrbit {\n    pub fn seed(&self) {}\n}\n\
               pub struct ShellOrbit;\n";
    assert_eq!(extension_methods(ext), ["age"]);
    let edge = |a: &str, b: &str| (a.to_string(), [(b.to_string(), String::new())].into());
    let graph: Graph = [
        edge("age", "orbit"),
        edge("cosmology", "error"),
        edge("orbit", "seed"),
        edge("seed", "orbit"),
    ]
    .into();
    assert_eq!(
        find_cycle(&graph).unwrap(),
        ["orbit", "seed", "orbit"].map(String::from)
    );
    let dag: Graph = [edge("a", "b"), edge("b", "c"), edge("c", "d")].into();
    assert_eq!(find_cycle(&dag), None);
}
