//! `docs/errors.md` documents every diagnostic code, and each entry's example triggers it.

use phongc::Code;
use phongc_tests::repo_root;

/// (code, example) for every `## CODE: …` section: the first ```phong block after it.
fn entries() -> Vec<(String, String)> {
    let text = std::fs::read_to_string(repo_root().join("docs/errors.md")).expect("docs/errors.md");
    let mut entries = Vec::new();
    for section in text.split("\n## ").skip(1) {
        let code = section.split(':').next().unwrap_or("").trim().to_string();
        let example = section
            .split("```phong\n")
            .nth(1)
            .and_then(|rest| rest.split("\n```").next())
            .unwrap_or_else(|| panic!("{code} has no ```phong example"));
        entries.push((code, example.to_string()));
    }
    entries
}

#[test]
fn every_code_is_documented_once_in_order() {
    let documented: Vec<String> = entries().into_iter().map(|(c, _)| c).collect();
    let all: Vec<&str> = Code::ALL.iter().map(|c| c.as_str()).collect();
    assert_eq!(documented, all);
}

#[test]
fn every_example_triggers_its_code() {
    for (code, example) in entries() {
        let compilation = phongc::compile_str("example.phong", &example);
        let codes: Vec<&str> = compilation
            .diagnostics
            .iter()
            .map(|d| d.code.as_str())
            .collect();
        assert!(
            codes.contains(&code.as_str()),
            "the example for {code} gives {codes:?}:\n{example}"
        );
    }
}
