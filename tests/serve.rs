//! `phongc serve` (SPEC §10): the authoring page's server, driven over real HTTP on
//! 127.0.0.1 as a browser would, and the page itself in a real browser (Debian's
//! Chromium, headless).
//!
//! What must hold: nothing outside the served directory is read or written, whatever the
//! request or the program names; a malformed request is a 4xx, and the server goes on;
//! two saves from one version lose nothing silently; an unsaved edit is checked (its
//! diagnostics located) and drawn without touching the file.

use phongc_serve::Root;
use phongc_tests::serve as start;
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::Path;

/// One HTTP/1.1 request with `body` (JSON where given); the status and the body.
fn request(address: SocketAddr, method: &str, target: &str, body: Option<&[u8]>) -> (u16, Vec<u8>) {
    let mut stream = TcpStream::connect(address).expect("connects");
    let body = body.unwrap_or_default();
    let head = format!(
        "{method} {target} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\
         Content-Type: application/json\r\nContent-Length: {}\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes()).expect("writes");
    // A body over the limit is refused before it is all sent: the write may fail then.
    let _ = stream.write_all(body);
    let mut response = Vec::new();
    stream.read_to_end(&mut response).expect("reads");
    let split = response
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a response head");
    let head = String::from_utf8_lossy(&response[..split]).into_owned();
    let status = head
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("a status");
    let mut body = response[split + 4..].to_vec();
    if head
        .to_ascii_lowercase()
        .contains("transfer-encoding: chunked")
    {
        body = dechunk(&body);
    }
    (status, body)
}

fn dechunk(mut body: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let line = body.windows(2).position(|w| w == b"\r\n").unwrap();
        let size =
            usize::from_str_radix(std::str::from_utf8(&body[..line]).unwrap().trim(), 16).unwrap();
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&body[line + 2..line + 2 + size]);
        body = &body[line + 2 + size + 2..];
    }
}

fn json(body: &[u8]) -> serde_json::Value {
    serde_json::from_slice(body)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(body)))
}

fn post(address: SocketAddr, target: &str, value: serde_json::Value) -> (u16, Vec<u8>) {
    request(address, "POST", target, Some(value.to_string().as_bytes()))
}

const SCENE: &str = "material paint : white_plastic { diffuse = rgb(0.8, 0.2, 0.1) }\n\
    scene s {\n    camera { eye = (0, 0, 3); target = (0, 0, 0); fov = 45 }\n    \
    light sun { direction = (-1, -1, -1); color = rgb(1, 1, 1) }\n    \
    object ball { mesh = sphere(24, 12); material = paint; model = phong }\n}\n";

/// A served directory holding `a.phong` (one scene), and beside it, outside, a secret.
fn served() -> (tempfile::TempDir, std::path::PathBuf) {
    let outer = tempfile::tempdir().expect("a temporary directory");
    let root = outer.path().join("served");
    std::fs::create_dir(&root).unwrap();
    std::fs::write(root.join("a.phong"), SCENE).unwrap();
    std::fs::write(outer.path().join("secret.phong"), "// not to be read\n").unwrap();
    std::fs::write(
        outer.path().join("secret.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    (outer, root)
}

#[test]
fn no_request_reads_or_writes_outside_the_served_directory() {
    let (outer, root) = served();
    std::os::unix::fs::symlink(outer.path().join("secret.phong"), root.join("link.phong")).unwrap();
    std::os::unix::fs::symlink(outer.path(), root.join("up")).unwrap();
    let address = start(&root);
    let secret = "not to be read";
    for path in [
        "../secret.phong",
        "%2e%2e/secret.phong",
        "%2E%2E%2Fsecret.phong",
        "..%2fsecret.phong",
        "%252e%252e%252fsecret.phong",
        "sub/../../secret.phong",
        "./../secret.phong",
        "/etc/passwd",
        "%2Fetc%2Fpasswd",
        "..\\secret.phong",
        "..%5csecret.phong",
        "link.phong",
        "up/secret.phong",
        "a.phong%00.png",
        "",
    ] {
        let (status, body) = request(address, "GET", &format!("/api/file?path={path}"), None);
        assert!(
            (400..500).contains(&status),
            "GET {path}: {status} {}",
            String::from_utf8_lossy(&body)
        );
        assert!(!String::from_utf8_lossy(&body).contains(secret), "{path}");
        // Saving there is refused the same way, and writes nothing.
        let save =
            serde_json::json!({ "path": path.replace("%2f", "/"), "text": "x", "base": null });
        let (status, _) = request(
            address,
            "PUT",
            "/api/file",
            Some(save.to_string().as_bytes()),
        );
        assert!((400..500).contains(&status), "PUT {path}: {status}");
    }
    assert_eq!(
        std::fs::read_to_string(outer.path().join("secret.phong")).unwrap(),
        "// not to be read\n"
    );
    // The listing holds what is inside, and no file reached through a link.
    let (status, body) = request(address, "GET", "/api/files", None);
    assert_eq!(status, 200);
    assert_eq!(json(&body)["files"], serde_json::json!(["a.phong"]));
    // A program (unsaved) that names files outside, directly or through a link, gets a
    // located E0021 for each, and the files are not read.
    let text = format!(
        "{SCENE}scene t {{ object o {{ mesh = \"../secret.obj\"; material = paint }} }}\n\
         scene u {{ object o {{ mesh = \"up/secret.obj\"; material = paint }} }}\n\
         material m {{ diffuse = texture(\"/etc/hostname\") }}\n"
    );
    let (status, body) = post(
        address,
        "/api/check",
        serde_json::json!({ "edits": { "a.phong": text } }),
    );
    assert_eq!(status, 200);
    let checked = json(&body);
    let outside: Vec<_> = checked["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["code"] == "E0021")
        .map(|d| {
            (
                d["line"].as_u64().unwrap(),
                d["message"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    assert_eq!(outside.len(), 3, "{outside:?}");
    for (line, message) in &outside {
        assert!(
            message.contains("outside the served directory"),
            "{message}"
        );
        assert!((7..=9).contains(line), "line {line}");
    }
    // The server still answers.
    assert_eq!(request(address, "GET", "/api/files", None).0, 200);
}

#[test]
fn malformed_requests_are_refused_and_the_server_goes_on() {
    let (_outer, root) = served();
    let address = start(&root);
    let big = vec![b'a'; phongc_serve::MAX_BODY_BYTES + 1];
    let many: serde_json::Map<String, serde_json::Value> = (0..300)
        .map(|i| (format!("f{i}.phong"), serde_json::json!("")))
        .collect();
    for (method, target, body, expected) in [
        ("POST", "/api/check", b"{not json".to_vec(), 400),
        ("POST", "/api/check", b"[1, 2]".to_vec(), 422),
        ("POST", "/api/check", big, 413),
        (
            "POST",
            "/api/check",
            serde_json::json!({ "edits": many })
                .to_string()
                .into_bytes(),
            413,
        ),
        (
            "POST",
            "/api/check",
            serde_json::json!({ "edits": { "x.obj": "" } })
                .to_string()
                .into_bytes(),
            403,
        ),
        (
            "POST",
            "/api/reference",
            serde_json::json!({ "scene": "s", "width": 0, "height": 9 })
                .to_string()
                .into_bytes(),
            422,
        ),
        (
            "POST",
            "/api/reference",
            serde_json::json!({ "scene": "s", "width": 100000, "height": 100000 })
                .to_string()
                .into_bytes(),
            422,
        ),
        (
            "POST",
            "/api/reference",
            serde_json::json!({ "scene": "none", "width": 8, "height": 8 })
                .to_string()
                .into_bytes(),
            422,
        ),
        ("POST", "/api/compare", serde_json::json!({ "scene": "s", "width": 8, "height": 8, "images": { "a": "", "b": "", "c": "", "d": "", "e": "" } }).to_string().into_bytes(), 422),
        ("POST", "/api/compare", serde_json::json!({ "scene": "s", "width": 8, "height": 8, "images": { "webgl2": "AAAA" } }).to_string().into_bytes(), 422),
        ("GET", "/api/file", Vec::new(), 400),
        ("GET", "/api/file?path=missing.phong", Vec::new(), 404),
        ("DELETE", "/api/file?path=a.phong", Vec::new(), 405),
        ("GET", "/api/nothing", Vec::new(), 404),
    ] {
        let (status, answer) = request(address, method, target, Some(&body));
        assert_eq!(
            status,
            expected,
            "{method} {target}: {}",
            String::from_utf8_lossy(&answer)
        );
    }
    // Not HTTP at all.
    let mut stream = TcpStream::connect(address).unwrap();
    stream.write_all(b"\x00\xffGARBAGE\r\n\r\n").unwrap();
    let mut sink = Vec::new();
    let _ = stream.read_to_end(&mut sink);
    assert_eq!(request(address, "GET", "/api/files", None).0, 200);
    assert_eq!(
        std::fs::read_to_string(root.join("a.phong")).unwrap(),
        SCENE,
        "a refused request changes no file"
    );
}

#[test]
fn two_saves_from_one_version_lose_nothing_silently() {
    let (_outer, root) = served();
    let address = start(&root);
    let (status, body) = request(address, "GET", "/api/file?path=a.phong", None);
    assert_eq!(status, 200);
    let read = json(&body);
    assert_eq!(read["text"], SCENE);
    let base = read["version"].as_str().unwrap().to_string();
    assert_eq!(base, phongc_serve::files::version(SCENE.as_bytes()));
    let save = |text: &str, base: Option<&str>| {
        let body = serde_json::json!({ "path": "a.phong", "text": text, "base": base });
        request(
            address,
            "PUT",
            "/api/file",
            Some(body.to_string().as_bytes()),
        )
    };
    // The first tab saves; the second, from the same version, is refused with the
    // version now on disk, and the first tab's text stays.
    let first = format!("{SCENE}// first tab\n");
    let (status, body) = save(&first, Some(&base));
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    let saved = json(&body)["version"].as_str().unwrap().to_string();
    let (status, body) = save(&format!("{SCENE}// second tab\n"), Some(&base));
    assert_eq!(status, 409);
    assert_eq!(json(&body)["current"], saved.as_str());
    assert_eq!(
        std::fs::read_to_string(root.join("a.phong")).unwrap(),
        first
    );
    // Saving from the version on disk replaces it; a new file needs no base, and an
    // existing one is not created over.
    assert_eq!(save("// second tab\n", Some(&saved)).0, 200);
    assert_eq!(
        std::fs::read_to_string(root.join("a.phong")).unwrap(),
        "// second tab\n"
    );
    assert_eq!(save("x", None).0, 409);
    let body = serde_json::json!({ "path": "sub/new.phong", "text": "// new\n", "base": null });
    // A directory that does not exist is not made.
    assert_eq!(
        request(
            address,
            "PUT",
            "/api/file",
            Some(body.to_string().as_bytes())
        )
        .0,
        404
    );
    let body = serde_json::json!({ "path": "new.phong", "text": "// new\n", "base": null });
    assert_eq!(
        request(
            address,
            "PUT",
            "/api/file",
            Some(body.to_string().as_bytes())
        )
        .0,
        200
    );
    assert_eq!(
        std::fs::read_to_string(root.join("new.phong")).unwrap(),
        "// new\n"
    );
    // Nothing but the files themselves is left in the directory (no temporaries).
    let mut names: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["a.phong", "new.phong"]);
}

#[test]
fn an_unsaved_edit_is_checked_and_drawn_without_touching_the_file() {
    let (_outer, root) = served();
    let address = start(&root);
    // An error typed into the page: located at its span, as the terminal prints it.
    let typo = SCENE.replace("model = phong", "model = phogn");
    let (status, body) = post(
        address,
        "/api/check",
        serde_json::json!({ "edits": { "a.phong": typo } }),
    );
    assert_eq!(status, 200);
    let checked = json(&body);
    let d = &checked["diagnostics"][0];
    let at = typo.find("phogn").unwrap();
    assert_eq!(
        (d["code"].as_str(), d["file"].as_str()),
        (Some("E0016"), Some("a.phong"))
    );
    assert_eq!(d["start"].as_u64(), Some(at as u64));
    assert_eq!(d["end"].as_u64(), Some((at + 5) as u64));
    assert_eq!(d["help"], "did you mean `phong`?");
    let report = checked["report"].as_str().unwrap();
    assert!(
        report.contains("error[E0016]") && report.contains("a.phong:5:"),
        "{report}"
    );
    assert_eq!(checked["outputs"], serde_json::json!([]));
    assert_eq!(
        std::fs::read_to_string(root.join("a.phong")).unwrap(),
        SCENE
    );
    // The saved program's outputs are `phongc build`'s, GLSL in WebGL2's dialect.
    let (status, body) = post(address, "/api/check", serde_json::json!({}));
    assert_eq!(status, 200);
    let checked = json(&body);
    let names: Vec<_> = checked["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["name"].as_str().unwrap().to_string())
        .collect();
    for suffix in [".wgsl", ".vert", ".frag", ".spv", ".metal", ".hlsl"] {
        assert!(
            names.iter().any(|n| n.ends_with(suffix)),
            "{suffix} in {names:?}"
        );
    }
    assert_eq!(names.last().map(String::as_str), Some("manifest.json"));
    let vert = checked["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["name"].as_str().unwrap().ends_with(".vert"))
        .unwrap();
    assert!(
        vert["text"]
            .as_str()
            .unwrap()
            .starts_with("#version 300 es")
    );
    let output = |suffix: &str| {
        let all = checked["outputs"].as_array().unwrap();
        let found = all
            .iter()
            .find(|o| o["name"].as_str().unwrap().ends_with(suffix));
        found.unwrap()["text"].as_str().unwrap().to_string()
    };
    let spirv = output(".spv");
    assert!(spirv.starts_with("; SPIR-V"), "{spirv}");
    assert!(spirv.contains("OpEntryPoint Vertex") && spirv.contains("OpEntryPoint Fragment"));
    // The reference image follows the unsaved colour: it is the CPU reference's image of
    // the edited program, and differs from the saved one's.
    let draw = |edits: serde_json::Value| {
        let (status, png) = post(
            address,
            "/api/reference",
            serde_json::json!({ "edits": edits, "scene": "s", "width": 64, "height": 64 }),
        );
        assert_eq!(status, 200, "{}", String::from_utf8_lossy(&png));
        png
    };
    let green = SCENE.replace("rgb(0.8, 0.2, 0.1)", "rgb(0.1, 0.8, 0.2)");
    let saved = draw(serde_json::json!({}));
    let edited = draw(serde_json::json!({ "a.phong": green.clone() }));
    assert_ne!(saved, edited);
    let expected = |text: &str| {
        let scene = phongc_tests::scene_in(&root, text.to_string(), "s");
        let frame = phongc_reference::render(&scene, 64, 64).unwrap();
        phongc_render::frame_rgba8(&frame).to_png().unwrap()
    };
    assert_eq!(saved, expected(SCENE));
    assert_eq!(edited, expected(&green));
    // One request renders the reference once and judges each image the page sends: the
    // reference's own pixels agree to the level, the saved colour's do not.
    use base64::Engine;
    let b64 = base64::engine::general_purpose::STANDARD;
    let pixels = |text: &str| {
        let scene = phongc_tests::scene_in(&root, text.to_string(), "s");
        let frame = phongc_reference::render(&scene, 64, 64).unwrap();
        b64.encode(phongc_render::frame_rgba8(&frame).data)
    };
    let (status, body) = post(
        address,
        "/api/compare",
        serde_json::json!({ "edits": { "a.phong": green.clone() }, "scene": "s", "width": 64, "height": 64,
                            "images": { "same": pixels(&green), "other": pixels(SCENE) } }),
    );
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    let judged = json(&body);
    assert_eq!(judged["reference"], b64.encode(&edited));
    assert_eq!(judged["agreements"]["same"]["max_levels"], 0);
    assert_eq!(
        judged["agreements"]["same"]["failures"],
        serde_json::json!([])
    );
    assert_ne!(
        judged["agreements"]["other"]["failures"],
        serde_json::json!([])
    );
    assert_eq!(
        std::fs::read_to_string(root.join("a.phong")).unwrap(),
        SCENE
    );
}

#[test]
fn a_root_that_is_not_a_directory_is_refused() {
    let file = tempfile::NamedTempFile::new().unwrap();
    assert!(phongc_serve::serve(file.path(), 0, |_| {}).is_err());
    assert!(Root::new(Path::new("/no/such/directory")).is_err());
}
