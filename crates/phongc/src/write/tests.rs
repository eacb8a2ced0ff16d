//! docs/language.md's "What a generated shader expects" output directory, file by file.

use super::*;
use crate::OutputFile;

/// Writes `files` into `dir` the way [`crate::Compilation::build_into`] does: staged,
/// checked, moved into place with `manifest.json` last, the previous build's stale files
/// removed; on any error `dir` is left as it was.
fn write_outputs(dir: &Path, files: &[crate::OutputFile]) -> Result<(), Error> {
    let mut staged = crate::staging::StagedBuild::begin(dir, false)?;
    for file in files {
        staged.stage(&file.name, &file.bytes)?;
    }
    staged.commit().map(drop)
}

fn file(name: &str, bytes: &str) -> OutputFile {
    OutputFile {
        name: name.into(),
        bytes: bytes.as_bytes().to_vec(),
    }
}

/// A manifest listing `files` with their hashes, as a build writes it.
fn manifest(files: &[&OutputFile]) -> OutputFile {
    let records: Vec<String> = files
        .iter()
        .map(|f| {
            format!(
                r#"{{"name": "{}", "sha256": "{}"}}"#,
                f.name,
                crate::staging::sha256_hex(&f.bytes)
            )
        })
        .collect();
    file(
        "manifest.json",
        &format!(r#"{{"shaders": [{{"files": [{}]}}]}}"#, records.join(", ")),
    )
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_rebuild_removes_what_the_last_build_wrote_and_this_one_does_not_and_nothing_else() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (file("a.wgsl", "a1"), file("b.wgsl", "b1"));
    write_outputs(dir.path(), &[a.clone(), b.clone(), manifest(&[&a, &b])]).unwrap();
    std::fs::write(dir.path().join("notes.txt"), "mine").unwrap();
    let a2 = file("a.wgsl", "a2");
    write_outputs(dir.path(), &[a2.clone(), manifest(&[&a2])]).unwrap();
    assert_eq!(names(dir.path()), ["a.wgsl", "manifest.json", "notes.txt"]);
    assert_eq!(std::fs::read(dir.path().join("a.wgsl")).unwrap(), b"a2");
}

#[test]
fn a_listed_file_the_user_changed_is_theirs_and_stays() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (file("a.wgsl", "a1"), file("b.wgsl", "b1"));
    write_outputs(dir.path(), &[a.clone(), b.clone(), manifest(&[&a, &b])]).unwrap();
    std::fs::write(dir.path().join("b.wgsl"), "edited").unwrap();
    write_outputs(dir.path(), &[a.clone(), manifest(&[&a])]).unwrap();
    assert_eq!(std::fs::read(dir.path().join("b.wgsl")).unwrap(), b"edited");
}

#[test]
fn a_manifest_never_removes_a_path_outside_the_directory() {
    let outer = tempfile::tempdir().unwrap();
    let dir = outer.path().join("out");
    let victim = outer.path().join("victim.txt");
    std::fs::write(&victim, "keep").unwrap();
    std::fs::create_dir(&dir).unwrap();
    let sha = crate::staging::sha256_hex(b"keep");
    let hostile = format!(
        r#"{{"shaders": [{{"files": [{{"name": "../victim.txt", "sha256": "{sha}"}}]}}]}}"#
    );
    std::fs::write(dir.join("manifest.json"), hostile).unwrap();
    write_outputs(&dir, &[file("a.wgsl", "a"), file("manifest.json", "{}")]).unwrap();
    assert_eq!(std::fs::read(&victim).unwrap(), b"keep");
}

#[test]
fn a_failed_build_leaves_the_directory_exactly_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (file("a.wgsl", "a1"), file("b.wgsl", "b1"));
    write_outputs(dir.path(), &[a.clone(), b.clone(), manifest(&[&a, &b])]).unwrap();
    let before: Vec<(String, Vec<u8>)> = names(dir.path())
        .into_iter()
        .map(|n| {
            let bytes = std::fs::read(dir.path().join(&n)).unwrap();
            (n, bytes)
        })
        .collect();
    // A directory where c.wgsl should go: found when destinations are checked, after
    // everything was staged, before anything moved.
    std::fs::create_dir(dir.path().join("c.wgsl")).unwrap();
    let (a2, c) = (file("a.wgsl", "a2"), file("c.wgsl", "c"));
    let error = write_outputs(dir.path(), &[a2.clone(), c.clone(), manifest(&[&a2, &c])]);
    assert!(matches!(error, Err(Error::InTheWay { .. })), "{error:?}");
    let mut after: Vec<(String, Vec<u8>)> = Vec::new();
    for n in names(dir.path()) {
        if n == "c.wgsl" {
            continue;
        }
        let bytes = std::fs::read(dir.path().join(&n)).unwrap();
        after.push((n, bytes));
    }
    assert_eq!(
        before, after,
        "no staging directory or temporary file is left either"
    );
}

#[test]
fn a_name_the_file_system_refuses_fails_the_build_before_anything_moves() {
    let outer = tempfile::tempdir().unwrap();
    let dir = outer.path().join("new");
    let long = format!("{}.wgsl", "n".repeat(300));
    assert!(write_outputs(&dir, &[file("a.wgsl", "a"), file(&long, "x")]).is_err());
    // The directory did not exist before the build, and does not after it.
    assert!(!dir.exists());
}

/// The issue's case: build two shaders to every target, then one of them, changed, to
/// WGSL only: nothing of the first build is left but what the second wrote, and the
/// manifest lists exactly the directory's files.
#[test]
fn a_narrower_rebuild_leaves_only_its_own_files() {
    let dir = tempfile::tempdir().unwrap();
    let first = crate::compile_str(
        "p1.phong",
        "shader a { material = ruby; model = phong; lights = [point] }\n\
         shader b { material = gold; model = phong; lights = [point] }",
    );
    first
        .build_into(dir.path(), &crate::BuildOptions::new(crate::Targets::ALL))
        .unwrap();
    assert_eq!(names(dir.path()).len(), 1 + 2 * 6);
    let second = crate::compile_str(
        "p2.phong",
        "shader a { material = jade; model = phong; lights = [point] }",
    );
    let wgsl_only = crate::BuildOptions::new(crate::Targets::only(&[crate::Target::Wgsl]));
    let report = second.build_into(dir.path(), &wgsl_only).unwrap();
    assert_eq!(report.written, 2);
    assert_eq!(report.removed.len(), 1 + 2 * 6 - 2);
    assert_eq!(names(dir.path()), ["a.wgsl", "manifest.json"]);
    let wgsl = std::fs::read_to_string(dir.path().join("a.wgsl")).unwrap();
    let expected = second.shaders().unwrap()[0].wgsl().unwrap();
    assert_eq!(wgsl, expected, "a.wgsl has jade, not ruby");
}

/// The manifest, written entry by entry, is one JSON document with every shader, and
/// with none.
#[test]
fn the_streamed_manifest_is_valid_json_with_every_entry() {
    for text in [
        "shader a { material = ruby; model = phong; lights = [point] }\n\
         shader b { material = gold; model = gouraud; lights = [point] }\n\
         shader c { material = jade; model = unlit }",
        "",
    ] {
        let compilation = crate::compile_str("m.phong", text);
        let shaders = compilation.shaders().unwrap();
        let options = crate::BuildOptions::new(crate::Targets::ALL).glsl(crate::GlslVersion::V330);
        let files = compilation.build_outputs(&options).unwrap();
        let manifest = files.last().unwrap();
        assert_eq!(manifest.name, "manifest.json");
        let text = String::from_utf8(manifest.bytes.clone()).unwrap();
        let value: serde_json::Value = serde_json::from_str(&text).expect(&text);
        let entries = value["shaders"].as_array().unwrap();
        assert_eq!(entries.len(), shaders.len());
        for (entry, shader) in entries.iter().zip(&shaders) {
            assert_eq!(entry["name"], shader.name());
        }
        assert!(text.ends_with("}\n"));
    }
}

/// docs/language.md, "The command line": scene objects whose shaders are the same as an earlier shader's (a `shader`
/// block's or an object's) share its files, which each object's manifest record lists,
/// naming the shader that wrote them. A rebuild without the objects removes their files.
#[test]
fn objects_of_one_variant_share_one_set_of_files() {
    let dir = tempfile::tempdir().unwrap();
    let text = "shader solo { material = ruby; model = phong; lights = [directional] }\n\
        scene s { light sun { direction = (0, 0, -1) }\n\
        object a { mesh = cube; material = ruby }\n\
        object b { mesh = plane; material = ruby }\n\
        object c { mesh = cube; material = gold } }";
    let compilation = crate::compile_str("s.phong", text);
    let wgsl = crate::BuildOptions::new(crate::Targets::only(&[crate::Target::Wgsl]));
    let report = compilation.build_into(dir.path(), &wgsl).unwrap();
    assert_eq!((report.shaders, report.variants), (4, 2));
    // solo (whose variant the ruby objects share), s.c, and the manifest.
    assert_eq!(
        names(dir.path()),
        ["manifest.json", "s.c.wgsl", "solo.wgsl"]
    );
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("manifest.json")).unwrap()).unwrap();
    let entry = |name: &str| {
        manifest["shaders"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["name"] == name)
            .unwrap()
            .clone()
    };
    let (solo, a, b) = (entry("solo"), entry("s.a"), entry("s.b"));
    assert_eq!(
        (&a["files_of"], &b["files_of"]),
        (&"solo".into(), &"solo".into())
    );
    assert_eq!((&a["files"], &b["files"]), (&solo["files"], &solo["files"]));
    assert!(solo.get("files_of").is_none() && entry("s.c").get("files_of").is_none());
    let report = crate::compile_str(
        "t.phong",
        "shader solo { material = ruby; model = phong; lights = [directional] }",
    )
    .build_into(dir.path(), &wgsl)
    .unwrap();
    assert_eq!(report.removed, ["s.c.wgsl"]);
    assert_eq!(names(dir.path()), ["manifest.json", "solo.wgsl"]);
}
