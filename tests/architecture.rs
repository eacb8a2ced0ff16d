//! ARCHITECTURE.md's "must not depend on" column, checked against `cargo metadata`.
//!
//! For each `crates/…` row, the crate (with its default features, and again with them off
//! where the cell says "with its `F` feature off") must not reach a named crate through
//! normal dependencies, each taken with the features it is declared with. Dev- and
//! build-dependencies are not linked into the crate and do not count. `(directly)` after
//! a name forbids only a direct dependency.

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};

/// One workspace package as its Cargo.toml declares it.
struct Package {
    features: BTreeMap<String, Vec<String>>,
    /// (name, optional, default features, features) of each normal dependency.
    dependencies: Vec<(String, bool, bool, Vec<String>)>,
}

/// `cargo metadata` of the workspace, offline, with `options`.
fn metadata(options: &[&str]) -> Value {
    let output = std::process::Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--offline"])
        .args(options)
        .arg("--manifest-path")
        .arg(phongc_tests::repo_root().join("Cargo.toml"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("metadata is JSON")
}

fn workspace() -> BTreeMap<String, Package> {
    let metadata = metadata(&["--no-deps"]);
    let strings = |v: &Value| -> Vec<String> {
        v.as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|s| s.as_str().map(str::to_string))
                    .collect()
            })
            .unwrap_or_default()
    };
    metadata["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .map(|p| {
            let features = p["features"]
                .as_object()
                .map(|f| f.iter().map(|(k, v)| (k.clone(), strings(v))).collect())
                .unwrap_or_default();
            let dependencies = p["dependencies"]
                .as_array()
                .expect("dependencies")
                .iter()
                .filter(|d| d["kind"].is_null())
                .map(|d| {
                    (
                        d["name"].as_str().expect("a name").to_string(),
                        d["optional"].as_bool().unwrap_or(false),
                        d["uses_default_features"].as_bool().unwrap_or(true),
                        strings(&d["features"]),
                    )
                })
                .collect();
            (
                p["name"].as_str().expect("a name").to_string(),
                Package {
                    features,
                    dependencies,
                },
            )
        })
        .collect()
}

/// What the features `requested` enable in `package`'s dependencies: dependency name →
/// the features it gets on top of its declared ones (present: the dependency is on).
fn activate(package: &Package, requested: &BTreeSet<String>) -> BTreeMap<String, BTreeSet<String>> {
    let mut active = BTreeSet::new();
    let mut enabled: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut work: Vec<String> = requested.iter().cloned().collect();
    while let Some(feature) = work.pop() {
        if let Some(dep) = feature.strip_prefix("dep:") {
            enabled.entry(dep.to_string()).or_default();
            continue;
        }
        if let Some((dep, f)) = feature.split_once('/') {
            let weak = dep.ends_with('?');
            let dep = dep.trim_end_matches('?').to_string();
            if !weak {
                work.push(dep.clone());
            }
            enabled.entry(dep).or_default().insert(f.to_string());
            continue;
        }
        if !active.insert(feature.clone()) {
            continue;
        }
        match package.features.get(&feature) {
            Some(implied) => work.extend(implied.iter().cloned()),
            // An optional dependency's implicit feature.
            None => {
                enabled.entry(feature).or_default();
            }
        }
    }
    enabled
}

/// Every crate `root` reaches with `features`: (direct, all), through workspace crates.
fn reaches(
    packages: &BTreeMap<String, Package>,
    root: &str,
    features: BTreeSet<String>,
) -> (BTreeSet<String>, BTreeSet<String>) {
    let mut seen: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut direct = BTreeSet::new();
    let mut work = vec![(root.to_string(), features, true)];
    while let Some((name, features, is_root)) = work.pop() {
        let Some(package) = packages.get(&name) else {
            continue;
        };
        let enabled = activate(package, &features);
        for (dep, optional, defaults, declared) in &package.dependencies {
            let extra = enabled.get(dep);
            if *optional && extra.is_none() {
                continue;
            }
            if is_root {
                direct.insert(dep.clone());
            }
            let mut wanted: BTreeSet<String> = declared.iter().cloned().collect();
            if *defaults {
                wanted.insert("default".into());
            }
            wanted.extend(extra.into_iter().flatten().cloned());
            let known = seen.entry(dep.clone()).or_default();
            if !wanted.is_subset(known) {
                known.extend(wanted.iter().cloned());
                work.push((dep.clone(), known.clone(), false));
            }
        }
    }
    (direct, seen.into_keys().collect())
}

/// (crate, forbidden with defaults: (name, directly), feature turned off and what it forbids).
type Row = (String, Vec<(String, bool)>, Option<(String, Vec<String>)>);

fn backticked(text: &str) -> Vec<(String, bool)> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(start) = rest.find('`') {
        let Some(len) = rest[start + 1..].find('`') else {
            break;
        };
        let name = rest[start + 1..start + 1 + len].to_string();
        rest = &rest[start + len + 2..];
        let directly = rest.trim_start().starts_with("(directly");
        out.push((name, directly));
    }
    out
}

fn rows() -> Vec<Row> {
    let text = std::fs::read_to_string(phongc_tests::repo_root().join("ARCHITECTURE.md"))
        .expect("ARCHITECTURE.md");
    text.lines()
        .filter(|l| l.starts_with("| `crates/"))
        .map(|line| {
            let cells: Vec<&str> = line.split('|').collect();
            let name = cells[1]
                .trim()
                .trim_matches('`')
                .trim_start_matches("crates/")
                .to_string();
            let column = cells[cells.len() - 2];
            let (by_default, off) = match column.split_once("with its `") {
                Some((before, after)) => {
                    let (feature, names) = after.split_once('`').expect("a feature name");
                    let names = backticked(names).into_iter().map(|(n, _)| n).collect();
                    (before, Some((feature.to_string(), names)))
                }
                None => (column, None),
            };
            (name, backticked(by_default), off)
        })
        .collect()
}

fn violations(
    packages: &BTreeMap<String, Package>,
    krate: &str,
    features: BTreeSet<String>,
    forbidden: &[(String, bool)],
) -> Vec<String> {
    let (direct, all) = reaches(packages, krate, features);
    let mut found = Vec::new();
    for (name, directly) in forbidden {
        let names: Vec<&String> = if name == "phongc-*" {
            packages
                .keys()
                .filter(|k| k.starts_with("phongc") && *k != krate)
                .collect()
        } else {
            vec![name]
        };
        for n in names {
            let hit = if *directly {
                direct.contains(n)
            } else {
                all.contains(n)
            };
            if hit {
                found.push(format!(
                    "{krate} depends on {n}{}",
                    if *directly { " directly" } else { "" }
                ));
            }
        }
    }
    found
}

#[test]
fn no_crate_depends_on_what_architecture_md_forbids() {
    let packages = workspace();
    let rows = rows();
    assert!(rows.len() >= 15, "only {} rows read", rows.len());
    let mut problems = Vec::new();
    for (krate, forbidden, off) in &rows {
        assert!(
            packages.contains_key(krate),
            "ARCHITECTURE.md names `{krate}`, no such crate"
        );
        let defaults = BTreeSet::from(["default".to_string()]);
        problems.extend(violations(&packages, krate, defaults, forbidden));
        if let Some((feature, names)) = off {
            assert!(
                packages[krate].features.contains_key(feature),
                "{krate} has no feature `{feature}`"
            );
            let forbidden: Vec<(String, bool)> = names.iter().map(|n| (n.clone(), false)).collect();
            problems.extend(
                violations(&packages, krate, BTreeSet::new(), &forbidden)
                    .into_iter()
                    .map(|p| format!("{p} (with `{feature}` off)")),
            );
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_checker_sees_through_features_and_optional_dependencies() {
    let packages = workspace();
    // The facade reaches the reference only through its `auto` feature.
    let (_, with) = reaches(&packages, "phongc", BTreeSet::from(["default".to_string()]));
    let (_, without) = reaches(&packages, "phongc", BTreeSet::new());
    assert!(with.contains("phongc-reference"));
    assert!(!without.contains("phongc-reference"));
    // And the CLI, which asks for it, does reach it: the check is not vacuous.
    let (_, cli) = reaches(
        &packages,
        "phongc-cli",
        BTreeSet::from(["default".to_string()]),
    );
    assert!(cli.contains("phongc-reference") && cli.contains("wgpu"));
}

/// The rust-version the workspace declares (`[workspace.package]`), as (major, minor).
fn declared_msrv() -> (u32, u32) {
    let manifest = std::fs::read_to_string(phongc_tests::repo_root().join("Cargo.toml"))
        .expect("the workspace manifest reads");
    let line = manifest
        .lines()
        .find(|l| l.trim_start().starts_with("rust-version"))
        .expect("the workspace declares a rust-version");
    version(line.split('"').nth(1).expect("a quoted version"))
}

fn version(text: &str) -> (u32, u32) {
    let mut parts = text.split('.').map(|p| p.parse::<u32>().expect("a number"));
    (parts.next().unwrap_or(0), parts.next().unwrap_or(0))
}

/// The MSRV is checked in three parts: here, that no crate in the build (dependencies
/// included, for this platform) declares a newer rust-version and that every workspace
/// crate inherits the workspace's; by clippy's `incompatible_msrv` lint (denied in CI),
/// that no standard-library API newer than it is called; and by the language features
/// the code uses (let-chains, stable in 1.88, set the floor). There is one toolchain on
/// the build machines, so the MSRV is not compiled with.
#[test]
fn no_dependency_needs_a_newer_rust_than_the_declared_msrv() {
    let msrv = declared_msrv();
    assert!(
        msrv >= (1, 88),
        "let-chains need Rust 1.88, declared {msrv:?}"
    );
    // The platform filter keeps cargo from asking for crates that only other platforms
    // build (offline, they were never downloaded).
    let metadata = metadata(&["--filter-platform", "x86_64-unknown-linux-gnu"]);
    let packages = metadata["packages"].as_array().expect("packages");
    assert!(packages.len() > 100, "the whole build graph is listed");
    for p in packages {
        let name = p["name"].as_str().unwrap_or("?");
        let Some(needed) = p["rust_version"].as_str() else {
            continue;
        };
        if name.starts_with("phongc") {
            assert_eq!(
                version(needed),
                msrv,
                "{name} inherits the workspace's rust-version"
            );
        } else {
            assert!(
                version(needed) <= msrv,
                "{name} {} needs Rust {needed}, above the declared {msrv:?}",
                p["version"]
            );
        }
    }
}

/// The top-level modules of a crate's `src/` and the source text of each (its files and
/// those of its submodules), test code left out: `tests.rs` files, `tests/` folders and
/// what follows a `#[cfg(test)]` line.
fn crate_modules(src: &std::path::Path) -> BTreeMap<String, String> {
    fn walk(dir: &std::path::Path, files: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "tests") {
                    walk(&path, files);
                }
            } else if path.extension().is_some_and(|e| e == "rs")
                && path.file_name().is_some_and(|n| n != "tests.rs")
            {
                files.push(path);
            }
        }
    }
    let mut files = Vec::new();
    walk(src, &mut files);
    let mut modules: BTreeMap<String, String> = BTreeMap::new();
    for file in files {
        let relative = file.strip_prefix(src).unwrap();
        let first = relative
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let module = first.trim_end_matches(".rs").to_string();
        if module == "lib" || module == "main" {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        let mut code = String::new();
        let mut lines = text.lines().peekable();
        while let Some(line) = lines.next() {
            let line = line.trim_start();
            // A test module ends what counts (they come last, by rustfmt's convention).
            if line.starts_with("#[cfg(")
                && line.contains("test")
                && lines
                    .peek()
                    .is_some_and(|next| next.trim_start().starts_with("mod tests"))
            {
                break;
            }
            // Comments (doc links included) are no dependency.
            if !line.starts_with("//") {
                code.push_str(line);
                code.push('\n');
            }
        }
        modules.entry(module).or_default().push_str(&code);
    }
    modules
}

/// Which of `modules` the code of `text` names through `crate::`, directly or through a
/// name the crate root re-exports from one (`use crate::{Error, OutputFile}`).
fn named_modules(
    text: &str,
    modules: &BTreeMap<String, String>,
    reexports: &BTreeMap<String, String>,
) -> BTreeSet<String> {
    let mut named = BTreeSet::new();
    for (i, _) in text.match_indices("crate::") {
        let rest = &text[i + "crate::".len()..];
        let names: Vec<&str> = if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            group[..end].split(',').map(|n| n.trim()).collect()
        } else {
            vec![rest]
        };
        for name in names {
            let ident: String = name
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if modules.contains_key(&ident) {
                named.insert(ident);
            } else if let Some(module) = reexports.get(&ident) {
                named.insert(module.clone());
            }
        }
    }
    named
}

/// The names the crate root (`lib.rs`) re-exports from its own modules, with the module.
fn root_reexports(
    src: &std::path::Path,
    modules: &BTreeMap<String, String>,
) -> BTreeMap<String, String> {
    let text = std::fs::read_to_string(src.join("lib.rs")).unwrap_or_default();
    let mut reexports = BTreeMap::new();
    for statement in text.split(';') {
        let Some(path) = statement.trim().strip_prefix("pub use ") else {
            continue;
        };
        let Some((module, names)) = path.split_once("::") else {
            continue;
        };
        if !modules.contains_key(module.trim()) {
            continue;
        }
        for name in names
            .trim_matches(|c| c == '{' || c == '}' || char::is_whitespace(c))
            .split(',')
        {
            let name = name
                .trim()
                .rsplit("::")
                .next()
                .unwrap_or_default()
                .to_string();
            if !name.is_empty() {
                reexports.insert(name, module.trim().to_string());
            }
        }
    }
    reexports
}

/// The cycles among a crate's top-level modules, each as the modules on it.
fn module_cycles(src: &std::path::Path) -> Vec<Vec<String>> {
    let modules = crate_modules(src);
    let reexports = root_reexports(src, &modules);
    let edges: BTreeMap<&String, BTreeSet<String>> = modules
        .iter()
        .map(|(m, text)| {
            let mut named = named_modules(text, &modules, &reexports);
            named.remove(m);
            (m, named)
        })
        .collect();
    // A module is on a cycle when it reaches itself; report each cycle once, by its
    // smallest member.
    let reaches = |from: &String| -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<String> = edges[from].iter().cloned().collect();
        while let Some(m) = stack.pop() {
            if seen.insert(m.clone()) {
                stack.extend(edges[&m].iter().cloned());
            }
        }
        seen
    };
    let mut cycles: Vec<Vec<String>> = Vec::new();
    for m in modules.keys() {
        let from_m = reaches(m);
        if !from_m.contains(m) {
            continue;
        }
        let mut cycle: Vec<String> = from_m
            .iter()
            .filter(|other| reaches(other).contains(m))
            .cloned()
            .collect();
        cycle.sort();
        if !cycles.contains(&cycle) {
            cycles.push(cycle);
        }
    }
    cycles
}

/// No two modules of a crate depend on each other, directly or around a longer circle:
/// within a crate, too, data flows one way.
#[test]
fn no_crate_has_a_cycle_among_its_modules() {
    let crates = phongc_tests::repo_root().join("crates");
    let mut problems = Vec::new();
    let mut checked = 0;
    for entry in std::fs::read_dir(&crates).unwrap().flatten() {
        let src = entry.path().join("src");
        if src.is_dir() {
            checked += 1;
            for cycle in module_cycles(&src) {
                problems.push(format!(
                    "{}: {}",
                    entry.file_name().to_string_lossy(),
                    cycle.join(" ↔ ")
                ));
            }
        }
    }
    assert!(checked >= 15, "only {checked} crates read");
    assert!(
        problems.is_empty(),
        "module cycles:\n{}",
        problems.join("\n")
    );
}

/// The cycle check finds a cycle through a re-exported name, and none where the
/// dependency runs one way.
#[test]
fn the_cycle_check_sees_cycles_through_reexports() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path();
    std::fs::write(
        src.join("lib.rs"),
        "mod a;\nmod b;\nmod c;\npub use b::{Thing, Other};\n",
    )
    .unwrap();
    std::fs::write(src.join("a.rs"), "use crate::{Thing, c};\n").unwrap();
    std::fs::write(src.join("b.rs"), "pub struct Thing;\npub struct Other;\n").unwrap();
    std::fs::write(
        src.join("c.rs"),
        "fn f() {}\n#[cfg(test)]\nmod tests { use crate::a; }\n",
    )
    .unwrap();
    assert!(module_cycles(src).is_empty());
    std::fs::write(
        src.join("b.rs"),
        "pub struct Thing;\nfn f() { crate::a::g() }\n",
    )
    .unwrap();
    assert_eq!(module_cycles(src), [vec!["a".to_string(), "b".to_string()]]);
}

#[path = "architecture/names.rs"]
mod names;
