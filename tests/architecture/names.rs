//! What ARCHITECTURE.md names exists: every path, every item, every bound in its table.
//!
//! As rust-analyzer's tidy tests do for its docs: a renamed file or item fails here, so
//! the map cannot drift from the house. A bare file name (`lighting.rs`) resolves against
//! the crates named in its own paragraph or table row and under its `###` heading.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Backticked words that name an idea, not a file of this repository.
const NOT_PATHS: &[&str] = &[
    ".phong",                       // the language's file extension
    "build.rs",                     // a user's build script
    "OUT_DIR/phongc_data",          // a folder cargo makes in a user's build
    "front/ → IR → valid/ → back/", // naga's layout, the model for ours
];

fn architecture_md() -> String {
    std::fs::read_to_string(phongc_tests::repo_root().join("ARCHITECTURE.md"))
        .expect("ARCHITECTURE.md is readable")
}

fn ticks(text: &str) -> Vec<&str> {
    text.split('`').skip(1).step_by(2).collect()
}

fn looks_like_path(word: &str) -> bool {
    const EXTENSIONS: &[&str] = &[
        ".rs", ".md", ".toml", ".sh", ".py", ".js", ".html", ".phong",
    ];
    !word.contains(' ')
        && !word.contains('<')
        && !word.contains("::")
        && (word.ends_with('/')
            || word.starts_with("crates/")
            || word.starts_with("tests/")
            || EXTENSIONS.iter().any(|e| word.ends_with(e)))
}

/// The crate folders (`crates/phongc-x`) a piece of text names, by path or by name.
fn crates_named(text: &str) -> BTreeSet<String> {
    let root = phongc_tests::repo_root().join("crates");
    let mut found = BTreeSet::new();
    for word in text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-')) {
        if word.starts_with("phongc") && root.join(word).is_dir() {
            found.insert(word.to_string());
        }
    }
    found
}

/// The blocks a reader takes as one context: table rows alone, paragraphs whole; each
/// with the crates of the heading it is under.
fn blocks(text: &str) -> Vec<(String, BTreeSet<String>)> {
    let mut out = Vec::new();
    let mut heading = BTreeSet::new();
    let mut paragraph = String::new();
    let flush = |out: &mut Vec<_>, paragraph: &mut String, heading: &BTreeSet<String>| {
        if !paragraph.is_empty() {
            out.push((std::mem::take(paragraph), heading.clone()));
        }
    };
    for line in text.lines() {
        if line.starts_with('#') {
            flush(&mut out, &mut paragraph, &heading);
            heading = crates_named(line);
        } else if line.starts_with('|') {
            flush(&mut out, &mut paragraph, &heading);
            out.push((line.to_string(), heading.clone()));
        } else if line.trim().is_empty() {
            flush(&mut out, &mut paragraph, &heading);
        } else {
            paragraph.push_str(line);
            paragraph.push('\n');
        }
    }
    flush(&mut out, &mut paragraph, &heading);
    out
}

fn resolve(word: &str, crates: &BTreeSet<String>) -> Option<PathBuf> {
    let root = phongc_tests::repo_root();
    let word = word.trim_end_matches('/');
    [root.join(word), root.join("crates").join(word)]
        .into_iter()
        .chain(crates.iter().flat_map(|c| {
            let dir = root.join("crates").join(c);
            [dir.join(word), dir.join("src").join(word)]
        }))
        .find(|p| p.exists())
}

/// Every `.rs` file under `dir` (or `dir` itself).
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    if dir.is_file() {
        return vec![dir.to_path_buf()];
    }
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() && !path.ends_with("target") {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    out
}

fn mentions(files: &[PathBuf], word: &str) -> bool {
    files.iter().any(|f| {
        std::fs::read_to_string(f).is_ok_and(|text| {
            text.match_indices(word).any(|(at, _)| {
                let before = text[..at].chars().next_back();
                let after = text[at + word.len()..].chars().next();
                let ident = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
                !ident(before) && !ident(after)
            })
        })
    })
}

/// Whether `files` declare `name`: an item, a field, a variant or a method (a `use` does not).
fn declares(files: &[PathBuf], name: &str) -> bool {
    const KEYWORDS: &[&str] = &[
        "fn", "struct", "enum", "trait", "type", "const", "static", "mod",
    ];
    let ends_name = |rest: &str| !rest.starts_with(|c: char| c.is_alphanumeric() || c == '_');
    files.iter().any(|f| {
        std::fs::read_to_string(f).is_ok_and(|text| {
            let mut in_use = false;
            text.lines().any(|line| {
                let line = line.trim_start();
                let line = line
                    .strip_prefix("pub(crate) ")
                    .or_else(|| line.strip_prefix("pub "))
                    .unwrap_or(line);
                // A `use` list names items declared elsewhere.
                in_use |= line.starts_with("use ");
                if in_use {
                    in_use = !line.contains(';');
                    return false;
                }
                let item = KEYWORDS.iter().any(|k| {
                    line.strip_prefix(k)
                        .and_then(|r| r.strip_prefix(' '))
                        .and_then(|r| r.strip_prefix(name))
                        .is_some_and(ends_name)
                });
                let member = line.strip_prefix(name).is_some_and(|rest| {
                    let rest = rest.trim_start();
                    rest.is_empty() || rest.starts_with([':', '(', '{', ','])
                });
                item || member
            })
        })
    })
}

/// An identifier (`Type::member`, `function`): what "`item` in `path`" names.
fn looks_like_identifier(word: &str) -> bool {
    word.split("::")
        .all(|s| !s.is_empty() && s.chars().all(|c| c.is_alphanumeric() || c == '_'))
        && word.starts_with(|c: char| c.is_alphabetic())
}

/// `Type::member` or a CamelCase name: an item the code map points at.
fn looks_like_item(word: &str) -> bool {
    let segments: Vec<&str> = word.split("::").collect();
    segments
        .iter()
        .all(|s| !s.is_empty() && s.chars().all(|c| c.is_alphanumeric() || c == '_'))
        && segments[0].starts_with(|c: char| c.is_ascii_uppercase())
        && segments[0].chars().any(|c| c.is_ascii_lowercase())
}

#[test]
fn every_path_architecture_md_names_exists() {
    let mut missing = Vec::new();
    for (block, heading) in blocks(&architecture_md()) {
        let mut crates = crates_named(&block);
        crates.extend(heading);
        for word in ticks(&block) {
            if looks_like_path(word)
                && !NOT_PATHS.contains(&word)
                && resolve(word, &crates).is_none()
            {
                missing.push(format!("`{word}` (looked in the root and {crates:?})"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md names paths that do not exist:\n{}",
        missing.join("\n")
    );
}

#[test]
fn every_item_architecture_md_names_is_where_it_says() {
    let root = phongc_tests::repo_root();
    let mut everything = rust_files(&root.join("crates"));
    everything.extend(rust_files(&root.join("tests")));
    let mut missing = Vec::new();
    for (block, heading) in blocks(&architecture_md()) {
        let mut crates = crates_named(&block);
        crates.extend(heading);
        // "`item` in `path`": the item's last segment is declared in that file; any
        // other CamelCase item is somewhere in the crates.
        let pieces: Vec<&str> = block.split('`').collect();
        for (i, word) in pieces.iter().enumerate().skip(1).step_by(2) {
            let last = word.rsplit("::").next().unwrap_or(word);
            let place = pieces
                .get(i + 1)
                .filter(|between| between.trim() == "in")
                .and_then(|_| pieces.get(i + 2))
                .filter(|path| looks_like_path(path));
            if !(looks_like_item(word) || (place.is_some() && looks_like_identifier(word))) {
                continue;
            }
            let files = match place {
                Some(path) => match resolve(path, &crates) {
                    Some(found) => rust_files(&found),
                    None => continue, // the path test reports it
                },
                None => everything.clone(),
            };
            let first = word.split("::").next().unwrap_or(word);
            let found = match place {
                Some(_) => declares(&files, last),
                None => mentions(&files, last),
            };
            if !found || !mentions(&everything, first) {
                missing.push(match place {
                    Some(path) => format!("`{word}` in `{path}`"),
                    None => format!("`{word}`"),
                });
            }
        }
    }
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md names items that are not where it says:\n{}",
        missing.join("\n")
    );
}

#[test]
fn every_input_bound_is_declared_where_the_table_says() {
    let text = architecture_md();
    let table = text
        .split("### Input bounds")
        .nth(1)
        .and_then(|rest| rest.split("\n\n").nth(2))
        .expect("ARCHITECTURE.md has the table of input bounds");
    let root = phongc_tests::repo_root();
    let mut rows = 0;
    for line in table.lines().skip(2) {
        let cells: Vec<&str> = line.split('|').collect();
        assert!(cells.len() >= 4, "a row of three cells: {line}");
        let path = ticks(cells[3])
            .first()
            .copied()
            .expect("a file in the third cell");
        let source = std::fs::read_to_string(root.join(path))
            .unwrap_or_else(|e| panic!("{path}, named for {}: {e}", cells[1].trim()));
        for name in ticks(cells[2]) {
            assert!(
                source.contains(&format!("const {name}:")),
                "`{name}` is not declared in `{path}`"
            );
            rows += 1;
        }
    }
    assert!(
        rows >= 20,
        "the table lists {rows} bounds; it lists every bound"
    );
}

/// The checks above can fail: a name that is nowhere is reported.
#[test]
fn the_name_checks_see_a_missing_file_and_a_misplaced_item() {
    let crates: BTreeSet<String> = ["phongc-reference".to_string()].into();
    assert!(resolve("lighting.rs", &crates).is_some());
    assert!(resolve("lighting_gone.rs", &crates).is_none());
    assert!(resolve("crates/phongc-plan/src/key.rs", &BTreeSet::new()).is_some());
    let lib = rust_files(&phongc_tests::repo_root().join("crates/phongc-plan/src/lib.rs"));
    assert!(declares(&lib, "Dynamic") && !declares(&lib, "DynamicLights"));
    assert!(!mentions(&lib, "NoSuchItemAnywhere"));
    assert!(looks_like_item("Visibility::InOrderFrom") && !looks_like_item("lib.rs"));
}
