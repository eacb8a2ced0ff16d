//! `phongc lsp` driven by a scripted client over standard input and output, with the
//! protocol's own framing: diagnostics across files as the user types, hover, definition,
//! references, symbols, completion, rename and colours; then a client that sends
//! malformed messages, positions past the end and bytes that are not UTF-8, which the
//! server answers with errors without exiting.

use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

const PHONGC: &str = env!("CARGO_BIN_EXE_phongc");

struct Client {
    child: Child,
    /// `None` once the test has closed it.
    stdin: Option<ChildStdin>,
    messages: mpsc::Receiver<Value>,
    next_id: i64,
}

/// A failed test must not leave its server behind (one blocked on a read would keep the
/// test's output pipe open).
impl Drop for Client {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn frame(body: &[u8]) -> Vec<u8> {
    let mut bytes = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    bytes.extend_from_slice(body);
    bytes
}

impl Client {
    fn start() -> Client {
        let mut child = Command::new(PHONGC)
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .expect("phongc lsp starts");
        let stdin = child.stdin.take().unwrap();
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        let (tx, messages) = mpsc::channel();
        std::thread::spawn(move || {
            loop {
                let mut length = None;
                loop {
                    let mut line = String::new();
                    if stdout.read_line(&mut line).unwrap_or(0) == 0 {
                        return;
                    }
                    let line = line.trim_end();
                    if line.is_empty() {
                        break;
                    }
                    if let Some(n) = line.strip_prefix("Content-Length: ") {
                        length = n.parse::<usize>().ok();
                    }
                }
                let mut body = vec![0; length.expect("the server frames with Content-Length")];
                stdout.read_exact(&mut body).unwrap();
                let _ = tx.send(serde_json::from_slice(&body).expect("the server sends JSON"));
            }
        });
        Client {
            child,
            stdin: Some(stdin),
            messages,
            next_id: 0,
        }
    }

    fn raw(&mut self, bytes: &[u8]) {
        let stdin = self.stdin.as_mut().expect("standard input is open");
        stdin.write_all(bytes).unwrap();
        stdin.flush().unwrap();
    }

    fn notify(&mut self, method: &str, params: Value) {
        let message = json!({ "jsonrpc": "2.0", "method": method, "params": params });
        self.raw(&frame(message.to_string().as_bytes()));
    }

    fn next(&mut self) -> Value {
        self.messages
            .recv_timeout(Duration::from_secs(60))
            .expect("the server answers")
    }

    /// The answer to a request with `params`: its `result`, or its `error`.
    fn request(&mut self, method: &str, params: Value) -> Result<Value, Value> {
        self.next_id += 1;
        let id = self.next_id;
        let message = json!({ "jsonrpc": "2.0", "id": id, "method": method, "params": params });
        self.raw(&frame(message.to_string().as_bytes()));
        self.answer(json!(id))
    }

    fn answer(&mut self, id: Value) -> Result<Value, Value> {
        loop {
            let message = self.next();
            if message["id"] == id && message.get("method").is_none() {
                return match message.get("error") {
                    Some(error) => Err(error.clone()),
                    None => Ok(message["result"].clone()),
                };
            }
        }
    }

    /// The next diagnostics published for `uri`.
    fn diagnostics(&mut self, uri: &str) -> Vec<Value> {
        loop {
            let message = self.next();
            if message["method"] == "textDocument/publishDiagnostics"
                && message["params"]["uri"] == uri
            {
                return message["params"]["diagnostics"].as_array().unwrap().clone();
            }
        }
    }
}

fn uri(path: &std::path::Path) -> String {
    format!("file://{}", path.display())
}

fn at(uri: &str, line: u32, character: u32) -> Value {
    json!({ "textDocument": { "uri": uri }, "position": { "line": line, "character": character } })
}

const A: &str = "material shiny : ruby { shininess = 90 }\n";
const B: &str = "scene s {\n\
    camera { eye = (0, 0, 3); target = (0, 0, 0); fov = 45 }\n\
    light sun { direction = (-1, -1, -1); color = rgb(1, 0.5, 0.25) }\n\
    object ball { mesh = \"tri.obj\"; material = shiny; model = phogn }\n\
}\n";

fn workspace() -> (tempfile::TempDir, String, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.phong"), A).unwrap();
    std::fs::write(dir.path().join("b.phong"), B).unwrap();
    std::fs::write(
        dir.path().join("tri.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let (a, b) = (
        uri(&dir.path().join("a.phong")),
        uri(&dir.path().join("b.phong")),
    );
    (dir, a, b)
}

fn start(dir: &std::path::Path) -> Client {
    let mut client = Client::start();
    let init = client
        .request(
            "initialize",
            json!({ "processId": null, "rootUri": uri(dir), "capabilities": {} }),
        )
        .unwrap();
    assert_eq!(init["capabilities"]["hoverProvider"], true);
    assert_eq!(init["capabilities"]["textDocumentSync"]["change"], 1);
    client.notify("initialized", json!({}));
    client
}

#[test]
fn an_editor_gets_diagnostics_hover_definitions_and_completion_across_files() {
    let (dir, a, b) = workspace();
    let mut client = start(dir.path());
    client.notify(
        "textDocument/didOpen",
        json!({ "textDocument": { "uri": b, "languageId": "phong", "version": 1, "text": B } }),
    );
    // The typo, at its span (line 3, `phogn`), with its code and help.
    let diagnostics = client.diagnostics(&b);
    assert_eq!(diagnostics.len(), 1, "{diagnostics:?}");
    let d = &diagnostics[0];
    let line = B.lines().nth(3).unwrap();
    let column = line.find("phogn").unwrap() as u64;
    assert_eq!(d["code"], "E0016");
    assert_eq!(
        d["range"]["start"],
        json!({ "line": 3, "character": column })
    );
    assert_eq!(
        d["range"]["end"],
        json!({ "line": 3, "character": column + 5 })
    );
    assert!(
        d["message"]
            .as_str()
            .unwrap()
            .contains("did you mean `phong`?"),
        "{d}"
    );

    // Typing the fix clears it; a material of the other file misspelt is found there.
    let fixed = B.replace("phogn", "phong");
    let change = |client: &mut Client, version: i64, text: &str| {
        client.notify(
            "textDocument/didChange",
            json!({ "textDocument": { "uri": b, "version": version }, "contentChanges": [{ "text": text }] }),
        );
    };
    change(&mut client, 2, &fixed);
    assert_eq!(client.diagnostics(&b), Vec::<Value>::new());
    change(
        &mut client,
        3,
        &fixed.replace("material = shiny", "material = shinny"),
    );
    let diagnostics = client.diagnostics(&b);
    assert!(
        diagnostics[0]["message"]
            .as_str()
            .unwrap()
            .contains("shiny"),
        "{diagnostics:?}"
    );
    change(&mut client, 4, &fixed);
    assert_eq!(client.diagnostics(&b), Vec::<Value>::new());

    let object_line = 3;
    let shiny = fixed.lines().nth(3).unwrap().find("shiny").unwrap() as u32;
    // Hover: the resolved coefficients, and where each comes from.
    let hover = client
        .request("textDocument/hover", at(&b, object_line, shiny + 2))
        .unwrap();
    let text = hover["contents"]["value"].as_str().unwrap();
    assert!(text.contains("**material shiny** : ruby"), "{text}");
    assert!(text.contains("| n | 90 | `shiny` |"), "{text}");
    assert!(
        text.contains("| kd | rgb(0.61424, 0.04136, 0.04136) | `ruby` (built-in) |"),
        "{text}"
    );
    // On an object: its variant, what it keeps and prunes.
    let ball = fixed.lines().nth(3).unwrap().find("ball").unwrap() as u32;
    let hover = client
        .request("textDocument/hover", at(&b, object_line, ball))
        .unwrap();
    let text = hover["contents"]["value"].as_str().unwrap();
    assert!(
        text.contains("model phong") && text.contains("prunes: emissive"),
        "{text}"
    );
    // On the mesh: its triangles and bounds.
    let mesh = fixed.lines().nth(3).unwrap().find("tri.obj").unwrap() as u32;
    let hover = client
        .request("textDocument/hover", at(&b, object_line, mesh))
        .unwrap();
    let text = hover["contents"]["value"].as_str().unwrap();
    assert!(text.contains("1 triangles, 3 vertices"), "{text}");

    // Definition and references across files.
    let definition = client
        .request("textDocument/definition", at(&b, object_line, shiny))
        .unwrap();
    assert_eq!(definition[0]["uri"], a.as_str());
    assert_eq!(
        definition[0]["range"]["start"],
        json!({ "line": 0, "character": 9 })
    );
    let file = client
        .request("textDocument/definition", at(&b, object_line, mesh + 1))
        .unwrap();
    assert!(
        file[0]["uri"].as_str().unwrap().ends_with("/tri.obj"),
        "{file}"
    );
    let mut refs = at(&b, object_line, shiny);
    refs["context"] = json!({ "includeDeclaration": true });
    let references = client.request("textDocument/references", refs).unwrap();
    assert_eq!(references.as_array().unwrap().len(), 2, "{references}");
    let mut refs = at(&b, object_line, mesh + 1);
    refs["context"] = json!({ "includeDeclaration": true });
    let uses = client.request("textDocument/references", refs).unwrap();
    assert_eq!(uses.as_array().unwrap().len(), 1, "{uses}");

    // Symbols.
    let symbols = client
        .request(
            "textDocument/documentSymbol",
            json!({ "textDocument": { "uri": b } }),
        )
        .unwrap();
    assert_eq!(symbols[0]["name"], "s");
    let children: Vec<_> = symbols[0]["children"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].clone())
        .collect();
    assert_eq!(children, [json!("camera"), json!("sun"), json!("ball")]);
    let found = client
        .request("workspace/symbol", json!({ "query": "SHI" }))
        .unwrap();
    assert_eq!(found[0]["name"], "shiny");

    // Completion: values after `model =`, materials after `material =`, properties in a block.
    let labels = |items: Value| -> Vec<String> {
        items
            .as_array()
            .unwrap()
            .iter()
            .map(|i| i["label"].as_str().unwrap().to_string())
            .collect()
    };
    let model = fixed.lines().nth(3).unwrap().find("model = ").unwrap() as u32 + 8;
    let items = labels(
        client
            .request("textDocument/completion", at(&b, object_line, model))
            .unwrap(),
    );
    assert!(
        items.contains(&"phong".to_string()) && items.contains(&"auto".to_string()),
        "{items:?}"
    );
    let items = labels(
        client
            .request("textDocument/completion", at(&b, object_line, shiny))
            .unwrap(),
    );
    assert!(
        items.contains(&"shiny".to_string()) && items.contains(&"ruby".to_string()),
        "{items:?}"
    );
    let items = labels(
        client
            .request("textDocument/completion", at(&b, object_line, 18))
            .unwrap(),
    );
    assert!(
        items.contains(&"mesh".to_string()) && items.contains(&"two_sided".to_string()),
        "{items:?}"
    );
    let items = labels(
        client
            .request("textDocument/completion", at(&b, object_line, mesh + 1))
            .unwrap(),
    );
    assert_eq!(items, ["tri.obj"]);

    // Colours.
    let colours = client
        .request(
            "textDocument/documentColor",
            json!({ "textDocument": { "uri": b } }),
        )
        .unwrap();
    assert_eq!(
        colours[0]["color"],
        json!({ "red": 1.0, "green": 0.5, "blue": 0.25, "alpha": 1.0 })
    );
    let presented = client
        .request(
            "textDocument/colorPresentation",
            json!({ "textDocument": { "uri": b }, "color": { "red": 0.2, "green": 0.4, "blue": 0.6, "alpha": 1 },
                    "range": colours[0]["range"] }),
        )
        .unwrap();
    assert_eq!(presented[0]["label"], "rgb(0.2, 0.4, 0.6)");

    // Rename: the definition and every use, in both files; a built-in one is refused.
    let mut rename = at(&b, object_line, shiny);
    rename["newName"] = json!("glossy");
    let edit = client.request("textDocument/rename", rename).unwrap();
    assert_eq!(edit["changes"][a.as_str()][0]["newText"], "glossy");
    assert_eq!(edit["changes"][b.as_str()][0]["newText"], "glossy");
    let ruby = A.find("ruby").unwrap() as u32;
    let mut rename = at(&a, 0, ruby);
    rename["newName"] = json!("garnet");
    assert!(client.request("textDocument/rename", rename).is_err());

    assert_eq!(client.request("shutdown", Value::Null), Ok(Value::Null));
    client.notify("exit", Value::Null);
    let status = client.child.wait().unwrap();
    assert!(status.success(), "{status}");
}

#[test]
fn a_malformed_client_gets_errors_and_the_server_goes_on() {
    let (dir, _a, b) = workspace();
    let mut client = start(dir.path());
    // Not JSON; not UTF-8; a bare number; no method; an id that is an object.
    client.raw(&frame(b"{this is not json"));
    let error = client.answer(Value::Null).unwrap_err();
    assert_eq!(error["code"], -32700);
    client.raw(&frame(
        b"{\"jsonrpc\":\"2.0\",\"id\":99,\"method\":\"x\xff\xfe\"}",
    ));
    assert_eq!(client.answer(Value::Null).unwrap_err()["code"], -32700);
    client.raw(&frame(b"42"));
    assert_eq!(client.answer(Value::Null).unwrap_err()["code"], -32600);
    client.raw(&frame(b"{\"jsonrpc\":\"2.0\",\"id\":7}"));
    assert_eq!(client.answer(json!(7)).unwrap_err()["code"], -32600);
    client.raw(&frame(
        b"{\"jsonrpc\":\"2.0\",\"id\":{\"a\":1},\"method\":\"textDocument/hover\"}",
    ));
    assert_eq!(client.answer(Value::Null).unwrap_err()["code"], -32600);
    // Headers without a length, a length that is not a number, then a good message.
    client.raw(b"Content-Type: nothing\r\n\r\n");
    assert_eq!(client.answer(Value::Null).unwrap_err()["code"], -32700);
    client.raw(b"Content-Length: lots\r\n\r\n");
    assert_eq!(client.answer(Value::Null).unwrap_err()["code"], -32700);
    // Unknown methods and wrong parameters.
    assert_eq!(
        client.request("phongc/secret", json!({})).unwrap_err()["code"],
        -32601
    );
    assert_eq!(
        client
            .request("textDocument/hover", json!({ "nope": 1 }))
            .unwrap_err()["code"],
        -32602
    );
    // A notification with parameters missing is dropped.
    client.notify(
        "textDocument/didOpen",
        json!({ "textDocument": { "uri": b } }),
    );
    client.notify("textDocument/didChange", json!({ "contentChanges": "no" }));
    // Positions past the end of a line and of the file, a file that is not open or not a
    // file, lone surrogates in the text: answers, not crashes.
    client.notify(
        "textDocument/didOpen",
        json!({ "textDocument": { "uri": b, "languageId": "phong", "version": 1, "text": B } }),
    );
    for (line, character) in [(3, 10_000), (10_000, 0), (u32::MAX, u32::MAX)] {
        let answer = client.request("textDocument/hover", at(&b, line, character));
        assert!(answer.is_ok(), "{answer:?}");
        let answer = client.request("textDocument/completion", at(&b, line, character));
        assert!(answer.is_ok(), "{answer:?}");
    }
    assert_eq!(
        client.request("textDocument/hover", at("file:///nowhere/x.phong", 0, 0)),
        Ok(Value::Null)
    );
    assert_eq!(
        client.request("textDocument/hover", at("untitled:1", 0, 0)),
        Ok(Value::Null)
    );
    client.raw(&frame(
        br#"{"jsonrpc":"2.0","method":"textDocument/didChange","params":{"textDocument":{"uri":"x"},"contentChanges":[{"text":"\ud800"}]}}"#,
    ));
    assert_eq!(client.answer(Value::Null).unwrap_err()["code"], -32700);
    // Still serving: a hover on the object's material.
    let shiny = B.lines().nth(3).unwrap().find("shiny").unwrap() as u32;
    let hover = client
        .request("textDocument/hover", at(&b, 3, shiny))
        .unwrap();
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("material shiny")
    );
    // `exit` without `shutdown`: status 1, as the protocol says.
    client.notify("exit", Value::Null);
    let status = client.child.wait().unwrap();
    assert_eq!(status.code(), Some(1));
}

#[test]
fn requests_before_initialize_are_refused_and_the_end_of_input_ends_the_server() {
    let mut client = Client::start();
    assert_eq!(
        client.request("textDocument/hover", json!({})).unwrap_err()["code"],
        -32002
    );
    drop(client.stdin.take());
    let status = client.child.wait().unwrap();
    assert_eq!(status.code(), Some(1));
}

/// Hover on a Gouraud object with a colour map says that the map is applied per fragment,
/// and which part of the colour it multiplies.
#[test]
fn hover_says_where_a_per_vertex_shader_applies_its_map() {
    let (dir, _, _) = workspace();
    let bands =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/scenes/bands.png");
    std::fs::copy(&bands, dir.path().join("bands.png")).unwrap();
    let text = "material banded { diffuse = texture(\"bands.png\") }\n\
                scene t { light sun { direction = (0, 0, -1) }\n\
                object bead { mesh = \"tri.obj\"; material = banded; model = gouraud } }\n";
    let c = dir.path().join("c.phong");
    std::fs::write(&c, text).unwrap();
    let c = uri(&c);
    let mut client = start(dir.path());
    client.notify(
        "textDocument/didOpen",
        json!({ "textDocument": { "uri": c, "languageId": "phong", "version": 1, "text": text } }),
    );
    let line = 2;
    let bead = text.lines().nth(2).unwrap().find("bead").unwrap() as u32;
    let hover = client
        .request("textDocument/hover", at(&c, line, bead))
        .unwrap();
    let shown = hover["contents"]["value"].as_str().unwrap();
    assert!(
        shown.contains("model gouraud")
            && shown.contains("maps applied per fragment: diffuse_texture_part"),
        "{shown}"
    );
}

/// A document the editor opens outside the workspace folder is checked with the program,
/// from the editor's text, but the mesh it names beside it is refused (E0021) and not
/// opened: it is a FIFO, which would block the server (and time this test out) if read.
#[test]
fn a_document_opened_outside_the_workspace_reads_nothing_outside_it() {
    let (dir, a, _) = workspace();
    let outside = tempfile::tempdir().unwrap();
    let fifo = outside.path().join("secret.obj");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(made.success(), "mkfifo {}", fifo.display());
    let text = "scene far {\n\
                camera { eye = (0, 0, 3); target = (0, 0, 0); fov = 45 }\n\
                object o { mesh = \"secret.obj\"; material = shiny } }\n";
    let stray = uri(&outside.path().join("stray.phong"));
    let mut client = start(dir.path());
    client.notify(
        "textDocument/didOpen",
        json!({ "textDocument": { "uri": stray, "languageId": "phong", "version": 1, "text": text } }),
    );
    let diagnostics = client.diagnostics(&stray);
    assert_eq!(diagnostics.len(), 1, "{diagnostics:?}");
    let d = &diagnostics[0];
    assert_eq!(d["code"], "E0021", "{d}");
    let message = d["message"].as_str().unwrap();
    assert!(
        message.contains("outside the workspace folders"),
        "{message}"
    );
    let column = text.lines().nth(2).unwrap().find("\"secret.obj\"").unwrap() as u64;
    assert_eq!(
        d["range"]["start"],
        json!({ "line": 2, "character": column })
    );
    // It resolved `shiny` from the workspace's a.phong, and the server goes on.
    let hover = client.request("textDocument/hover", at(&a, 0, 10)).unwrap();
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("shiny")
    );
}
