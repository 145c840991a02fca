//! The defaults have one source, the library: `cloudcurve reconstruct --help`,
//! `cloudcurve pipe --help` and `cloudcurve graph --help` print the library's value of every
//! flag that has one, and the README's flag tables (`| `reconstruct` flag | default | meaning
//! |`, likewise for `pipe` and `graph`) state the same defaults as the help, word for word for
//! those chosen from the cloud.

use super::util::{cloudcurve, stderr, Dir};
use cloudcurve::generate::{Shape2, Shape3};
use cloudcurve::graph::GraphParams;
use cloudcurve::io::ReadOptions;
use cloudcurve::pipe::{PipeParams, DEFAULT_MESH_SEGMENTS};
use cloudcurve::reconstruct::ReconstructParams;
use std::collections::BTreeMap;
use std::path::Path;

/// The library's value of every `reconstruct` flag that has one, as `Display` prints it.
fn reconstruct_library_defaults() -> Vec<(&'static str, String)> {
    let p = ReconstructParams::default();
    vec![
        ("--rho0", p.thin.rho0.to_string()),
        ("--neighbourhood", p.thin.neighbourhood.name().to_string()),
        ("--weight", p.thin.weight.name().to_string()),
        ("--passes", p.thin.max_passes.to_string()),
        ("--min-neighbours", p.thin.min_neighbours.to_string()),
        ("--max-neighbours", p.thin.max_neighbours.to_string()),
        ("--work-points", p.thin.work_points.to_string()),
        ("--degree", p.degree.to_string()),
        ("--samples", p.samples.to_string()),
        ("--seed", p.seed.to_string()),
        ("--outlier-k", p.outliers.k.to_string()),
        ("--outlier-factor", p.outliers.factor.to_string()),
        (
            "--outlier-local-factor",
            p.outliers.local_factor.to_string(),
        ),
        (
            "--max-points",
            ReadOptions::default().max_points.to_string(),
        ),
    ]
}

/// The library's value of every `graph` flag that has one: those it shares with
/// `reconstruct`, and the network's own.
fn graph_library_defaults() -> Vec<(&'static str, String)> {
    let g = GraphParams::default();
    let mut out = reconstruct_library_defaults();
    out.extend([
        ("--max-turn", g.max_turn_degrees.to_string()),
        ("--spur-factor", g.spur_factor.to_string()),
        ("--min-part", g.min_part.to_string()),
    ]);
    out
}

/// The library's value of every `pipe` flag that has one.
fn pipe_library_defaults() -> Vec<(&'static str, String)> {
    vec![
        ("--seed", PipeParams::default().spine.seed.to_string()),
        ("--segments", DEFAULT_MESH_SEGMENTS.to_string()),
        (
            "--max-points",
            ReadOptions::default().max_points.to_string(),
        ),
    ]
}

/// Whitespace collapsed and Markdown code marks dropped.
fn normalise(text: &str) -> String {
    text.replace('`', "")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// Whether two defaults say the same: equal numbers (the README may write `10,000`), or
/// equal text once normalised.
fn same_default(a: &str, b: &str) -> bool {
    let number = |s: &str| normalise(s).replace(',', "").parse::<f64>().ok();
    match (number(a), number(b)) {
        (Some(x), Some(y)) => x == y,
        _ => normalise(a) == normalise(b),
    }
}

/// The help of `cloudcurve ARGS`.
fn help(args: &[&str]) -> String {
    let d = Dir::new("help-defaults");
    let o = cloudcurve(args, d.root());
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    String::from_utf8(o.stdout).unwrap()
}

/// The entries of a help text, each a flag or argument with its description on one line:
/// `--rho0 <RHO0> Correlation threshold … [default: 0.7]`. An entry starts on a line
/// indented by at most six spaces; its description may continue on the lines below.
fn help_entries(help: &str) -> Vec<String> {
    let mut entries: Vec<String> = Vec::new();
    let mut open = false;
    for line in help.lines() {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        if trimmed.is_empty() || indent == 0 {
            open = false;
        } else if indent <= 6 && (trimmed.starts_with('-') || trimmed.starts_with('<')) {
            entries.push(trimmed.to_owned());
            open = true;
        } else if open {
            let last = entries.last_mut().unwrap();
            last.push(' ');
            last.push_str(trimmed);
        }
    }
    entries
        .iter()
        .map(|e| e.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect()
}

/// The long name of the flag an entry describes (`--rho0`), or `None` for an argument.
fn entry_flag(entry: &str) -> Option<&str> {
    entry
        .split([' ', ','])
        .find(|w| w.starts_with("--"))
        .filter(|_| entry.starts_with('-'))
}

/// The flags of a help text with the `[default: …]` their entry shows; `None` for a flag
/// without one.
fn help_defaults(help: &str) -> BTreeMap<String, Option<String>> {
    help_entries(help)
        .iter()
        .filter_map(|entry| {
            let flag = entry_flag(entry)?;
            let default = entry.split_once("[default: ").map(|(_, rest)| {
                let (value, _) = rest.split_once(']').expect("a closed [default: …]");
                value.to_owned()
            });
            Some((flag.to_owned(), default))
        })
        .collect()
}

/// The rows of the README table headed `| `COMMAND` flag | default | meaning |`: every flag
/// of the first cell with the default of the second.
fn readme_defaults(command: &str) -> BTreeMap<String, String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md");
    let readme = std::fs::read_to_string(path).unwrap();
    let header = format!("| `{command}` flag | default | meaning |");
    let (_, table) = readme
        .split_once(&header)
        .unwrap_or_else(|| panic!("README.md has no table headed {header:?}"));
    let mut rows = BTreeMap::new();
    for line in table.lines().skip(2) {
        let Some(row) = line.strip_prefix('|') else {
            break;
        };
        let cells: Vec<&str> = row.split(" | ").map(str::trim).collect();
        assert!(cells.len() >= 3, "README row {line:?}");
        for flag in cells[0].split('`').filter(|w| w.starts_with("--")) {
            rows.insert(flag.to_owned(), cells[1].to_owned());
        }
    }
    assert!(!rows.is_empty(), "README table {header:?} is empty");
    rows
}

/// Checks `cloudcurve COMMAND --help` against the library and the README.
fn check(command: &str, library: &[(&str, String)]) {
    check_sharing(command, library, None);
}

/// [`check`], with the flags `COMMAND` shares with `shared` described in `shared`'s README
/// table (the README gives the shared flags once): a flag missing from `COMMAND`'s table is
/// looked up there.
fn check_sharing(command: &str, library: &[(&str, String)], shared: Option<&str>) {
    let help = help(&[command, "--help"]);
    let shown = help_defaults(&help);
    let own = readme_defaults(command);
    let mut readme = shared.map(readme_defaults).unwrap_or_default();
    readme.extend(own.clone());
    for (flag, value) in library {
        let in_help = shown
            .get(*flag)
            .unwrap_or_else(|| panic!("{command} has no {flag}"));
        assert_eq!(
            in_help.as_deref(),
            Some(value.as_str()),
            "{command} --help: the default of {flag} is not the library's"
        );
        let in_readme = readme
            .get(*flag)
            .unwrap_or_else(|| panic!("README: no row for {command} {flag}"));
        assert!(
            same_default(in_readme, value),
            "README: {command} {flag} defaults to {in_readme:?}, the library to {value:?}"
        );
    }
    // Every default the help shows is the README's (the global --threads is described in
    // the text above the tables), and every flag of the README exists.
    for (flag, default) in &shown {
        let Some(default) = default.as_deref().filter(|_| flag != "--threads") else {
            continue;
        };
        let in_readme = readme
            .get(flag)
            .unwrap_or_else(|| panic!("README: no row for {command} {flag} [default: {default}]"));
        assert!(
            same_default(in_readme, default),
            "{command} {flag}: README says {in_readme:?}, --help says {default:?}"
        );
    }
    for flag in own.keys() {
        assert!(shown.contains_key(flag), "README: {command} has no {flag}");
    }
}

#[test]
fn reconstruct_help_and_readme_show_the_library_defaults() {
    check("reconstruct", &reconstruct_library_defaults());
}

#[test]
fn pipe_help_and_readme_show_the_library_defaults() {
    check("pipe", &pipe_library_defaults());
}

#[test]
fn graph_help_and_readme_show_the_library_defaults() {
    check_sharing("graph", &graph_library_defaults(), Some("reconstruct"));
}

#[test]
fn generate_help_lists_every_shape() {
    let help = help(&["generate", "--help"]);
    let entries = help_entries(&help);
    let shape = entries
        .iter()
        .find(|e| e.starts_with("<SHAPE>"))
        .expect("a SHAPE argument");
    let names = Shape2::ALL
        .map(Shape2::name)
        .into_iter()
        .chain(Shape3::ALL.map(Shape3::name))
        .chain(["pipe"]);
    for name in names {
        let listed = |text: &str| {
            text.split(|c: char| !c.is_ascii_alphanumeric())
                .any(|w| w == name)
        };
        assert!(listed(shape), "<SHAPE> does not list {name}: {shape}");
        let shapes = help.split_once("SHAPES:").expect("a SHAPES section").1;
        assert!(listed(shapes), "SHAPES does not list {name}: {shapes}");
    }
}

/// The input help of `reconstruct`, `pipe` and `graph` names every extension the reader knows, as
/// its own error message lists them.
#[test]
fn input_help_lists_every_extension_the_reader_accepts() {
    let d = Dir::new("extensions");
    let o = cloudcurve(&["reconstruct", "no-extension", "-o", "out.json"], d.root());
    let e = stderr(&o);
    let (_, known) = e.split_once("expected one of ").expect(&e);
    let (known, _) = known.split_once(" (or - for standard input)").expect(&e);
    let known: Vec<&str> = known.split(", ").collect();
    assert!(known.len() >= 6 && known.contains(&".ply"), "{known:?}");
    for command in ["reconstruct", "pipe", "graph"] {
        let help = help(&[command, "--help"]);
        let entries = help_entries(&help);
        let input = entries
            .iter()
            .find(|e| e.starts_with("<INPUT>"))
            .expect("an INPUT argument");
        for ext in &known {
            let listed = input
                .split(['/', ' ', ',', ';', '(', ')'])
                .any(|w| w == *ext);
            assert!(listed, "{command} <INPUT> does not list {ext}: {input}");
        }
        assert!(input.contains("`-`"), "{command} <INPUT>: {input}");
    }
}
