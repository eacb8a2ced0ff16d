//! The authoring page in a real browser: Debian's Chromium, headless, its WebGL2 on
//! SwiftShader. The page draws every shipped scene from phongc's GLSL ES 3.00, bound by
//! the manifest's names alone, and has the server judge its pixels against the CPU
//! reference (`phongc_render::neighbourhood_comparison`, `Bound::SAME_IMAGE`); these
//! tests read the page's verdict out of its DOM.
//!
//! Without Chromium this fails with the package to install; it never skips.

use phongc_tests::{repo_root, serve, tool};
use std::net::SocketAddr;
use std::path::Path;

/// The page at `query` once its scripts have settled, as Chromium's DOM serializes it.
fn page_dom(address: SocketAddr, query: &str) -> String {
    let profile = tempfile::tempdir().expect("a temporary directory");
    let output = tool("chromium", "chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--no-first-run",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            &format!("--user-data-dir={}", profile.path().display()),
            // Virtual time: the page's fetches and draws finish before the DOM is read,
            // however slow the machine.
            "--virtual-time-budget=30000",
            "--dump-dom",
            &format!("http://{address}/{query}"),
        ])
        .output()
        .expect("chromium runs");
    assert!(
        output.status.success(),
        "chromium: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn unescape(html: &str) -> String {
    html.replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

/// The verdict the page wrote for its WebGL2 image (`data-result` of `#verdict`).
fn verdict(dom: &str) -> serde_json::Value {
    let start = dom
        .find(r#"<output id="verdict""#)
        .unwrap_or_else(|| panic!("no verdict in the page: {dom}"));
    let tag = &dom[start..start + dom[start..].find('>').unwrap()];
    let at = tag.find("data-result=\"").unwrap_or_else(|| {
        panic!(
            "the page drew no verdict: {}",
            &dom[start..start + 600.min(dom.len() - start)]
        )
    });
    let value = &tag[at + 13..];
    let value = &value[..value.find('"').unwrap()];
    serde_json::from_str(&unescape(value)).expect("the verdict is JSON")
}

/// Every scene of every `.phong` file under `dir`, as (file relative to `dir`, scene).
fn scenes_under(dir: &Path) -> Vec<(String, String)> {
    let files = phongc::phong_files(&[dir.to_path_buf()]).expect("the shipped programs");
    let mut scenes = Vec::new();
    for file in files {
        let compilation =
            phongc::compile(phongc::load_sources(std::slice::from_ref(&file)).unwrap());
        let relative = file
            .strip_prefix(dir)
            .unwrap()
            .to_string_lossy()
            .into_owned();
        for scene in compilation
            .program()
            .map(|p| p.scenes.clone())
            .unwrap_or_default()
        {
            scenes.push((relative.clone(), scene.name.clone()));
        }
    }
    scenes
}

#[test]
fn webgl2_draws_every_shipped_scene_as_the_cpu_reference_does() {
    let shaders = repo_root().join("shaders");
    let address = serve(&shaders);
    let scenes = scenes_under(&shaders);
    assert!(scenes.len() >= 15, "{scenes:?}");
    let mut failures = Vec::new();
    for (file, scene) in &scenes {
        let dom = page_dom(address, &format!("?file={file}&scene={scene}&size=256"));
        let v = verdict(&dom);
        println!(
            "{scene:<16} compared {:>6} of {:>6}  worst {} level(s) (pixel for pixel {})",
            v["compared"], v["covered"], v["max_levels"], v["max_levels_direct"]
        );
        assert_eq!(v["scene"], scene.as_str(), "{dom}");
        if let Some(error) = v.get("error") {
            failures.push(format!("{scene}: {error}"));
        } else if !v["failures"].as_array().unwrap().is_empty() {
            failures.push(format!("{scene}: {}", v["failures"]));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The witness can fail: the flat sphere drawn as WebGL2 draws a mesh given as is (each
/// triangle's last vertex for `flat` varyings) is far from the reference, as the issue
/// that asked for `provoking_vertex` measured.
#[test]
fn webgl2_ignoring_the_provoking_vertex_is_caught() {
    let shaders = repo_root().join("shaders");
    let address = serve(&shaders);
    let query = "?file=examples/flat.phong&scene=flat_demo&size=256";
    let honoured = verdict(&page_dom(address, query));
    assert_eq!(honoured["failures"], serde_json::json!([]));
    let ignored = verdict(&page_dom(address, &format!("{query}&provoking=ignore")));
    let share = ignored["share_over_one"].as_f64().unwrap();
    assert!(
        share > 0.5 && ignored["max_levels"].as_u64().unwrap() > 50,
        "{ignored}"
    );
}
/// The page in Chromium (headless): it loads, opens the first program file, and shows
/// that file's diagnostic as the terminal prints it, fetched and drawn by its own script.
#[test]
fn the_page_shows_a_files_diagnostics_in_a_real_browser() {
    let dir = tempfile::tempdir().unwrap();
    let text = "scene s {\n    camera { eye = (0, 0, 3); target = (0, 0, 0); fov = 45 }\n    \
        light sun { direction = (-1, -1, -1); color = rgb(1, 1, 1) }\n    \
        object ball { mesh = sphere(24, 12); material = jade; model = phogn }\n}\n";
    std::fs::write(dir.path().join("a.phong"), text).unwrap();
    let address = serve(dir.path());
    let dom = page_dom(address, "");
    assert!(
        dom.contains("error[E0016]: unknown option `phogn`"),
        "the page's report: {dom}"
    );
    assert!(dom.contains("did you mean `phong`?"), "{dom}");
    assert!(dom.contains(r#"<li class="open">a.phong</li>"#), "{dom}");
}
