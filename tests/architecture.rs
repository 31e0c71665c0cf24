//! The import graph between the crate's top-level modules must be acyclic: data flows scenario ->
//! models -> trajectories -> comparison -> report, and each folder imports only from the steps
//! before it. This test reads `src/` (every `crate::<module>` path outside comments) and fails
//! naming a cycle. Print the graph with:
//!
//!     cargo test --test architecture -- --nocapture
//!
//! and another tree's (an older commit checked out with `git worktree add`) with
//! `JANUS_SRC=<its src/> cargo test --test architecture imports -- --nocapture`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Top-level module -> the top-level modules it names through `crate::...`.
type Graph = BTreeMap<String, BTreeSet<String>>;

fn top_level_module(src: &Path, file: &Path) -> String {
    let relative = file.strip_prefix(src).unwrap();
    let first = relative.components().next().unwrap().as_os_str().to_string_lossy().into_owned();
    first.trim_end_matches(".rs").to_string()
}

/// The first path segment after each `crate::` in code (not comments), including every entry of
/// a `crate::{a::x, b}` group.
fn crate_references(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in code.lines() {
        let line = line.trim_start();
        if line.starts_with("//") {
            continue;
        }
        let line = line.split("//").next().unwrap_or("");
        let mut rest = line;
        while let Some(at) = rest.find("crate::") {
            rest = &rest[at + "crate::".len()..];
            if let Some(group) = rest.strip_prefix('{') {
                let end = group.find('}').unwrap_or(group.len());
                for entry in group[..end].split(',') {
                    out.push(identifier(entry.trim()));
                }
            } else {
                out.push(identifier(rest));
            }
        }
    }
    out.retain(|m| !m.is_empty() && m != "self");
    out
}

fn identifier(s: &str) -> String {
    s.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect()
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

fn import_graph(src: &Path) -> Graph {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut graph = Graph::new();
    for file in files {
        let from = top_level_module(src, &file);
        if from == "lib" || from == "main" {
            continue;
        }
        let code = std::fs::read_to_string(&file).unwrap();
        let edges = graph.entry(from.clone()).or_default();
        for to in crate_references(&code) {
            if to != from {
                edges.insert(to);
            }
        }
    }
    graph
}

/// A cycle as a list of modules (first = last), if there is one.
fn find_cycle(graph: &Graph) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &Graph,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(start) = path.iter().position(|n| n == node) {
            let mut cycle = path[start..].to_vec();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(cycle) = visit(next, graph, path, done) {
                return Some(cycle);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    graph.keys().find_map(|node| visit(node, graph, &mut Vec::new(), &mut done))
}

#[test]
fn the_reference_scanner_reads_groups_and_skips_comments() {
    let code = "use crate::{a::x, b};\n// use crate::c;\nlet y = crate::d::f(); // crate::e\n";
    assert_eq!(crate_references(code), ["a", "b", "d"]);
    let mut graph = Graph::new();
    graph.entry("a".into()).or_default().insert("b".into());
    graph.entry("b".into()).or_default().insert("a".into());
    assert_eq!(find_cycle(&graph), Some(vec!["a".into(), "b".into(), "a".into()]));
}

#[test]
fn imports_between_top_level_modules_flow_one_way() {
    let src = std::env::var_os("JANUS_SRC")
        .map_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), Into::into);
    let graph = import_graph(&src);
    for (from, to) in &graph {
        let to: Vec<&str> = to.iter().map(String::as_str).collect();
        println!("{from} -> {}", if to.is_empty() { "(nothing)".into() } else { to.join(", ") });
    }
    if let Some(cycle) = find_cycle(&graph) {
        panic!("the import graph has a cycle: {}", cycle.join(" -> "));
    }
}

/// The leaf vocabulary (regime, outcome, model id, check) imports nothing of the crate.
#[test]
fn the_leaf_types_import_nothing_of_the_crate() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let graph = import_graph(&src);
    let leaf = graph.get("outcome").expect("src/outcome exists");
    assert!(leaf.is_empty(), "src/outcome imports {leaf:?}");
}

/// The engine-neutral rig layer (`src/rig/`: the contract, the wear hook, cycle jumping, the
/// runner, the self-checks) imports no engine's folder and names no engine crate; each engine's
/// crates are named in its own folder only (rapier's in `src/rapier_model/`, avian's and bevy's in
/// `src/avian_model/`, mujoco-rs's in `src/mujoco_model/`).
#[test]
fn the_rig_layer_is_engine_neutral_and_each_engine_crate_is_named_in_its_folder_only() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let graph = import_graph(&src);
    let rig = graph.get("rig").expect("src/rig exists");
    // The crates by their paths (`rapier3d::`, `use avian3d::...`), not the models' descriptions
    // that mention them.
    let engines: [(&str, &[&str]); 3] = [
        ("rapier_model", &["rapier3d::", "rapier3d_f64", "use rapier3d "]),
        ("avian_model", &["avian3d::", "use bevy::", "bevy::"]),
        ("mujoco_model", &["mujoco_rs::"]),
    ];
    for (folder, _) in engines {
        assert!(!rig.contains(folder), "src/rig imports {rig:?}");
    }
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    for file in files {
        let code: String = std::fs::read_to_string(&file)
            .unwrap()
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        for (folder, paths) in engines {
            if paths.iter().any(|path| code.contains(path)) {
                assert_eq!(
                    top_level_module(&src, &file),
                    folder,
                    "{} names {folder}'s engine",
                    file.display()
                );
            }
        }
    }
}
