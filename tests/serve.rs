//! `phongc serve` (docs/language.md, "The authoring page"): the authoring page's server, driven over real HTTP on
//! 127.0.0.1 as a browser would, and the page itself in a real browser (Debian's
//! Chromium, headless).
//!
//! What must hold: nothing outside the served directory is read or written, whatever the
//! request or the program names; a malformed request is a 4xx, and the server goes on;
//! two saves from one version lose nothing silently; an unsaved edit is checked (its
//! diagnostics located) and drawn without touching the file.

use phongc_serve::Root;
use phongc_tests::{Server, serve as start};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::Path;

/// An answer: its status, headers (names in lower case) and body.
struct Answer {
    status: u16,
    headers: Vec<(String, String)>,
    body: Vec<u8>,
}

impl Answer {
    fn header(&self, name: &str) -> Option<&str> {
        let found = self.headers.iter().find(|(n, _)| n == name);
        found.map(|(_, v)| v.as_str())
    }
}

/// One HTTP/1.1 request to `address` with exactly `headers` (and the body's length) and
/// `body`, as any client may send it: a browser, a script, or a page that rebound its
/// name to 127.0.0.1.
fn exchange(
    address: SocketAddr,
    method: &str,
    target: &str,
    headers: &[(&str, String)],
    body: &[u8],
) -> Answer {
    let mut stream = TcpStream::connect(address).expect("connects");
    let mut head = format!("{method} {target} HTTP/1.1\r\nConnection: close\r\n");
    for (name, value) in headers {
        head.push_str(&format!("{name}: {value}\r\n"));
    }
    head.push_str(&format!(
        "Content-Type: application/json\r\nContent-Length: {}\r\n\r\n",
        body.len()
    ));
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
    let mut lines = head.split("\r\n");
    let status = lines
        .next()
        .and_then(|l| l.split(' ').nth(1))
        .and_then(|s| s.parse().ok())
        .expect("a status");
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(n, v)| (n.trim().to_ascii_lowercase(), v.trim().to_string()))
        .collect();
    let mut body = response[split + 4..].to_vec();
    if headers
        .iter()
        .any(|(n, v)| n == "transfer-encoding" && v.eq_ignore_ascii_case("chunked"))
    {
        body = dechunk(&body);
    }
    Answer {
        status,
        headers,
        body,
    }
}

/// The headers the page sends: its server's own Host, and the run's secret.
fn own(server: &Server) -> Vec<(&'static str, String)> {
    vec![
        ("Host", server.address().to_string()),
        ("X-Phongc-Token", server.token().to_string()),
    ]
}

/// One request as the page sends it, with `body` (JSON where given); the status and the
/// body.
fn request(server: &Server, method: &str, target: &str, body: Option<&[u8]>) -> (u16, Vec<u8>) {
    let answer = exchange(
        server.address(),
        method,
        target,
        &own(server),
        body.unwrap_or_default(),
    );
    (answer.status, answer.body)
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

fn post(server: &Server, target: &str, value: serde_json::Value) -> (u16, Vec<u8>) {
    request(server, "POST", target, Some(value.to_string().as_bytes()))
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
    let server = start(&root);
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
        let (status, body) = request(&server, "GET", &format!("/api/file?path={path}"), None);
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
            &server,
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
    let (status, body) = request(&server, "GET", "/api/files", None);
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
        &server,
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
    assert_eq!(request(&server, "GET", "/api/files", None).0, 200);
}

#[test]
fn malformed_requests_are_refused_and_the_server_goes_on() {
    let (_outer, root) = served();
    let server = start(&root);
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
        // A pixel outside the image, and a scene the program does not have.
        ("POST", "/api/probe", serde_json::json!({ "scene": "s", "width": 8, "height": 8, "x": 8, "y": 0 }).to_string().into_bytes(), 422),
        ("POST", "/api/probe", serde_json::json!({ "scene": "none", "width": 8, "height": 8, "x": 0, "y": 0 }).to_string().into_bytes(), 422),
        ("GET", "/api/file", Vec::new(), 400),
        ("GET", "/api/file?path=missing.phong", Vec::new(), 404),
        ("DELETE", "/api/file?path=a.phong", Vec::new(), 405),
        ("GET", "/api/nothing", Vec::new(), 404),
    ] {
        let (status, answer) = request(&server, method, target, Some(&body));
        assert_eq!(
            status,
            expected,
            "{method} {target}: {}",
            String::from_utf8_lossy(&answer)
        );
    }
    // Not HTTP at all.
    let mut stream = TcpStream::connect(server.address()).unwrap();
    stream.write_all(b"\x00\xffGARBAGE\r\n\r\n").unwrap();
    let mut sink = Vec::new();
    let _ = stream.read_to_end(&mut sink);
    assert_eq!(request(&server, "GET", "/api/files", None).0, 200);
    assert_eq!(
        std::fs::read_to_string(root.join("a.phong")).unwrap(),
        SCENE,
        "a refused request changes no file"
    );
}

#[test]
fn two_saves_from_one_version_lose_nothing_silently() {
    let (_outer, root) = served();
    let server = start(&root);
    let (status, body) = request(&server, "GET", "/api/file?path=a.phong", None);
    assert_eq!(status, 200);
    let read = json(&body);
    assert_eq!(read["text"], SCENE);
    let base = read["version"].as_str().unwrap().to_string();
    assert_eq!(base, phongc_serve::files::version(SCENE.as_bytes()));
    let save = |text: &str, base: Option<&str>| {
        let body = serde_json::json!({ "path": "a.phong", "text": text, "base": base });
        request(
            &server,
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
            &server,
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
            &server,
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
    let server = start(&root);
    // An error typed into the page: located at its span, as the terminal prints it.
    let typo = SCENE.replace("model = phong", "model = phogn");
    let (status, body) = post(
        &server,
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
    let (status, body) = post(&server, "/api/check", serde_json::json!({}));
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
            &server,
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
        &server,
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
    let options = phongc_serve::ServeOptions {
        port: 0,
        ..Default::default()
    };
    assert!(phongc_serve::serve(file.path(), &options, |_| {}).is_err());
    assert!(Root::new(Path::new("/no/such/directory")).is_err());
}

/// A request that must be refused: why, its headers, the request (method, target,
/// body) and the refusal expected.
type Case<'a> = (
    &'a str,
    Vec<(&'a str, String)>,
    &'a (&'a str, &'a str, Vec<u8>),
    &'a str,
);

/// DNS rebinding, simulated: a page that re-points its own name at 127.0.0.1 reaches the
/// loopback socket with its own name as `Host`. Such requests, writes from another
/// origin, and API calls without the run's secret (or with another) are each refused
/// with a 403 that says why, and nothing is read or written.
#[test]
fn foreign_hosts_foreign_origins_and_missing_or_wrong_secrets_are_refused() {
    let (_outer, root) = served();
    let server = start(&root);
    let port = server.address().port();
    let token = ("X-Phongc-Token", server.token().to_string());
    let save = serde_json::json!({ "path": "x.phong", "text": "// written\n", "base": null })
        .to_string()
        .into_bytes();
    let edit = serde_json::json!({ "edits": { "a.phong": "material m {}" } })
        .to_string()
        .into_bytes();
    let read = ("GET", "/api/file?path=a.phong", Vec::new());
    let write = ("PUT", "/api/file", save.clone());
    let check = ("POST", "/api/check", edit.clone());
    let draw = (
        "POST",
        "/api/reference",
        serde_json::json!({ "scene": "s", "width": 8, "height": 8 })
            .to_string()
            .into_bytes(),
    );
    let page = ("GET", "/", Vec::new());
    let host = |h: &str| ("Host", h.to_string());
    let origin = |o: &str| ("Origin", o.to_string());
    let wrong = ("X-Phongc-Token", "0".repeat(server.token().len()));
    let cases: Vec<Case<'_>> = vec![
        // Rebinding: every request, the page's own files included.
        (
            "rebinding",
            vec![host(&format!("evil.example:{port}")), token.clone()],
            &read,
            "host",
        ),
        (
            "rebinding",
            vec![host(&format!("evil.example:{port}")), token.clone()],
            &write,
            "host",
        ),
        (
            "rebinding",
            vec![host(&format!("evil.example:{port}")), token.clone()],
            &check,
            "host",
        ),
        (
            "rebinding",
            vec![host(&format!("evil.example:{port}"))],
            &page,
            "host",
        ),
        (
            "another port",
            vec![host("127.0.0.1:1"), token.clone()],
            &read,
            "host",
        ),
        ("no Host", vec![token.clone()], &read, "host"),
        // Cross-site writes, with the secret (a page cannot know it, but even so).
        (
            "foreign origin",
            vec![
                host(&format!("127.0.0.1:{port}")),
                token.clone(),
                origin("http://evil.example"),
            ],
            &write,
            "origin",
        ),
        (
            "foreign origin",
            vec![
                host(&format!("127.0.0.1:{port}")),
                token.clone(),
                origin("http://evil.example"),
            ],
            &check,
            "origin",
        ),
        (
            "foreign origin",
            vec![
                host(&format!("127.0.0.1:{port}")),
                token.clone(),
                origin("null"),
            ],
            &draw,
            "origin",
        ),
        (
            "another port's origin",
            vec![
                host(&format!("localhost:{port}")),
                token.clone(),
                origin("http://localhost:1"),
            ],
            &write,
            "origin",
        ),
        // The secret.
        (
            "no secret",
            vec![host(&format!("127.0.0.1:{port}"))],
            &read,
            "token_missing",
        ),
        (
            "no secret",
            vec![host(&format!("127.0.0.1:{port}"))],
            &write,
            "token_missing",
        ),
        (
            "no secret",
            vec![host(&format!("127.0.0.1:{port}"))],
            &check,
            "token_missing",
        ),
        (
            "wrong secret",
            vec![host(&format!("127.0.0.1:{port}")), wrong.clone()],
            &read,
            "token_wrong",
        ),
        (
            "wrong secret",
            vec![host(&format!("127.0.0.1:{port}")), wrong.clone()],
            &write,
            "token_wrong",
        ),
        (
            "wrong secret",
            vec![host(&format!("127.0.0.1:{port}")), wrong.clone()],
            &draw,
            "token_wrong",
        ),
    ];
    for (why, headers, (method, target, body), refused) in &cases {
        let answer = exchange(server.address(), method, target, headers, body);
        let text = String::from_utf8_lossy(&answer.body);
        assert_eq!(answer.status, 403, "{why}: {method} {target}: {text}");
        let reply = json(&answer.body);
        assert_eq!(reply["refused"], *refused, "{why}: {method} {target}");
        assert!(
            !text.contains("material paint"),
            "{why}: {method} {target} read the file"
        );
        assert!(
            !root.join("x.phong").exists(),
            "{why}: {method} {target} wrote"
        );
    }
    // A rebinding page is not told the secret by the page it loads either: the page
    // carries no secret of its own.
    let index = exchange(
        server.address(),
        "GET",
        "/",
        &[host(&format!("127.0.0.1:{port}"))],
        &[],
    );
    assert_eq!(index.status, 200);
    assert!(!String::from_utf8_lossy(&index.body).contains(server.token()));
    // The page's own requests pass, by each loopback name, with or without its Origin.
    for name in ["127.0.0.1", "localhost", "[::1]"] {
        let headers = vec![
            host(&format!("{name}:{port}")),
            token.clone(),
            origin(&format!("http://{name}:{port}")),
        ];
        let answer = exchange(server.address(), "POST", "/api/check", &headers, &edit);
        assert_eq!(answer.status, 200, "{name}");
    }
    assert_eq!(
        request(&server, "GET", "/api/file?path=a.phong", None).0,
        200
    );
    let (status, _) = request(&server, "PUT", "/api/file", Some(&save));
    assert_eq!(status, 200);
    assert_eq!(
        std::fs::read_to_string(root.join("x.phong")).unwrap(),
        "// written\n"
    );
}

/// `--no-token`, for scripts: the API answers without the secret, and Host and Origin
/// are still checked.
#[test]
fn without_a_token_host_and_origin_are_still_checked() {
    let (_outer, root) = served();
    let server = phongc_tests::serve_with(
        &root,
        phongc_serve::ServeOptions {
            port: 0,
            token: false,
            ..Default::default()
        },
    );
    assert!(server.0.token.is_none());
    let port = server.address().port();
    let own = [("Host", format!("127.0.0.1:{port}"))];
    assert_eq!(
        exchange(server.address(), "GET", "/api/files", &own, &[]).status,
        200
    );
    let foreign = [("Host", format!("evil.example:{port}"))];
    assert_eq!(
        exchange(server.address(), "GET", "/api/files", &foreign, &[]).status,
        403
    );
    let cross = [
        ("Host", format!("127.0.0.1:{port}")),
        ("Origin", "http://evil.example".to_string()),
    ];
    let body = serde_json::json!({ "path": "x.phong", "text": "x", "base": null }).to_string();
    assert_eq!(
        exchange(
            server.address(),
            "PUT",
            "/api/file",
            &cross,
            body.as_bytes()
        )
        .status,
        403
    );
    assert!(!root.join("x.phong").exists());
}

/// The same page's later edit makes its earlier work stale: work still waiting for its
/// turn is dropped (409, `superseded`), not done, and the latest is done.
#[test]
fn an_edit_that_supersedes_waiting_work_from_the_same_page_drops_it() {
    let (_outer, root) = served();
    let server = phongc_tests::serve_with(
        &root,
        phongc_serve::ServeOptions {
            port: 0,
            capacity: phongc_serve::Capacity {
                running: 1,
                waiting: 8,
            },
            ..Default::default()
        },
    );
    let send = |page: &str, sequence: u64, side: u32| {
        let server = server.clone();
        let page = page.to_string();
        std::thread::spawn(move || {
            let mut headers = own(&server);
            headers.push(("X-Phongc-Page", page));
            headers.push(("X-Phongc-Seq", sequence.to_string()));
            let body = serde_json::json!({ "scene": "s", "width": side, "height": side });
            let answer = exchange(
                server.address(),
                "POST",
                "/api/reference",
                &headers,
                body.to_string().as_bytes(),
            );
            (answer.status, json_or_png(&answer.body))
        })
    };
    // The largest image keeps the one worker busy while the rest arrive and wait.
    let busy = send("other", 1, 1024);
    std::thread::sleep(std::time::Duration::from_millis(100));
    let stale: Vec<_> = (1..=3).map(|n| send("page", n, 64)).collect();
    std::thread::sleep(std::time::Duration::from_millis(100));
    let latest = send("page", 4, 64);
    for answer in stale {
        let (status, reply) = answer.join().unwrap();
        assert_eq!(status, 409, "{reply}");
        assert_eq!(reply["superseded"], true);
    }
    assert_eq!(latest.join().unwrap().0, 200);
    assert_eq!(busy.join().unwrap().0, 200);
}

/// A PNG is not JSON: a placeholder where the answer is an image.
fn json_or_png(body: &[u8]) -> serde_json::Value {
    serde_json::from_slice(body).unwrap_or(serde_json::Value::Null)
}

/// The resident memory of process `pid`: now and at its peak (VmRSS, VmHWM), in bytes.
fn resident(pid: u32) -> (u64, u64) {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).expect("/proc");
    let field = |name: &str| {
        let line = status
            .lines()
            .find(|l| l.starts_with(name))
            .unwrap_or_else(|| panic!("{name} in /proc/{pid}/status"));
        let kib: u64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
        kib * 1024
    };
    (field("VmRSS:"), field("VmHWM:"))
}

/// 200 requests at once, drawing, rendering and judging the largest image the page may
/// ask for: each is answered 200 or 503 (with `Retry-After`), all within a bounded time,
/// the server's peak memory stays within the bound below, and it answers a normal
/// request right after.
///
/// The bound, from what the server does: at most `running` requests work at once (one
/// per core), each using at most what one request alone uses (`one`, measured first in
/// the same process); `waiting` more hold only their connection. A worker thread's
/// allocator arena may keep the peak of the request it finished while another runs, so
/// the finished ones may add up to `running` × `one` again. Connections cost at most 1 MiB
/// each (hyper's buffers), here 200. So: idle + 2 × running × one + 200 MiB.
#[test]
fn two_hundred_concurrent_images_are_answered_in_bounded_time_and_memory() {
    let (_outer, root) = served();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_phongc-test-serve"))
        .arg(&root)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("the test server starts");
    let mut line = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(child.stdout.take().unwrap()),
        &mut line,
    )
    .expect("it prints its address");
    let url = line.trim();
    let (address, token) = url
        .strip_prefix("http://")
        .and_then(|rest| rest.split_once("/?token="))
        .unwrap_or_else(|| panic!("an address with a secret: {url}"));
    let address: SocketAddr = address.parse().unwrap();
    let headers = vec![
        ("Host", address.to_string()),
        ("X-Phongc-Token", token.to_string()),
    ];
    let ask = |route: &str, side: u32| {
        let body = serde_json::json!({ "scene": "s", "width": side, "height": side });
        exchange(
            address,
            "POST",
            route,
            &headers,
            body.to_string().as_bytes(),
        )
    };
    let pid = child.id();
    assert_eq!(ask("/api/reference", 8).status, 200);
    let (idle, _) = resident(pid);
    let started = std::time::Instant::now();
    for route in ["/api/draw", "/api/reference", "/api/compare"] {
        assert_eq!(ask(route, 1024).status, 200, "{route}");
    }
    let alone = started.elapsed() / 3;
    let (_, peak_alone) = resident(pid);
    let one = peak_alone.saturating_sub(idle);

    let capacity = phongc_serve::Capacity::of_this_machine();
    let started = std::time::Instant::now();
    let answers: Vec<Answer> = std::thread::scope(|scope| {
        let threads: Vec<_> = (0..200)
            .map(|i| {
                let ask = &ask;
                let route = ["/api/draw", "/api/reference", "/api/compare"][i % 3];
                scope.spawn(move || ask(route, 1024))
            })
            .collect();
        threads.into_iter().map(|t| t.join().unwrap()).collect()
    });
    let took = started.elapsed();
    let (_, peak) = resident(pid);
    let mut served = 0;
    for answer in &answers {
        match answer.status {
            200 => served += 1,
            503 => assert_eq!(answer.header("retry-after"), Some("1")),
            other => panic!("{other}: {}", String::from_utf8_lossy(&answer.body)),
        }
    }
    assert!(served >= capacity.running, "{served} served");
    // Everything admitted is done in turns of `running`, each as long as one alone, with
    // the machine's other work (this test's threads) beside it: four times that.
    let admitted = (capacity.running + capacity.waiting) as u32;
    let turns = admitted.div_ceil(capacity.running as u32);
    let time_bound = alone * turns * 4 + std::time::Duration::from_secs(5);
    assert!(took <= time_bound, "{took:?} > {time_bound:?}");
    let mib = 1 << 20;
    let bound = idle + 2 * capacity.running as u64 * one + 200 * mib;
    eprintln!(
        "idle {} MiB, one request {} MiB, peak under 200 at once {} MiB (bound {} MiB), \
         {served} served, in {took:?}",
        idle / mib,
        one / mib,
        peak / mib,
        bound / mib
    );
    assert!(
        peak <= bound,
        "peak {} MiB > bound {} MiB",
        peak / mib,
        bound / mib
    );
    assert_eq!(ask("/api/reference", 64).status, 200);
    let _ = child.kill();
    let _ = child.wait();
}

/// `/api/probe` explains a pixel of the reference's image (what the page shows on a
/// click): the ball at the centre, lit by `sun`, and no surface in a corner.
#[test]
fn the_probe_explains_a_pixel_and_names_its_lights() {
    let (_outer, root) = served();
    let server = start(&root);
    let ask = |x: u32, y: u32| {
        let (status, body) = post(
            &server,
            "/api/probe",
            serde_json::json!({ "scene": "s", "width": 32, "height": 32, "x": x, "y": y }),
        );
        assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
        json(&body)
    };
    let centre = ask(16, 16);
    assert_eq!(centre["lights"], serde_json::json!(["sun"]));
    let surface = &centre["probe"]["surface"];
    assert_eq!(surface["object"], "ball");
    let evaluation = &surface["evaluated"]["Pixel"]["evaluation"];
    assert_eq!(evaluation["lights"][0]["light"], 0);
    assert_eq!(evaluation["color"], centre["probe"]["color"]);
    // Baked lights: no list. With the ball's lights at run time, the host's cluster list.
    assert!(centre["list"].is_null());
    let dynamic = SCENE.replace("model = phong", "model = phong; lights = dynamic");
    let (status, body) = post(
        &server,
        "/api/probe",
        serde_json::json!({ "scene": "s", "width": 32, "height": 32, "x": 16, "y": 16,
            "edits": { "a.phong": dynamic } }),
    );
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    let list = &json(&body)["list"]["list"];
    assert_eq!(list["visited"], serde_json::json!([0]), "{list}");
    assert_eq!(list["cluster"].as_array().map(Vec::len), Some(3), "{list}");
    assert!(ask(0, 0)["probe"]["surface"].is_null());
    let (status, body) = post(
        &server,
        "/api/probe",
        serde_json::json!({ "scene": "s", "width": 32, "height": 32, "x": 32, "y": 0 }),
    );
    assert_eq!(status, 422);
    assert!(
        json(&body)["error"]
            .as_str()
            .unwrap()
            .contains("outside the 32×32 image")
    );
}
