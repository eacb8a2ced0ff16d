//! The authoring page in a real browser: Debian's Chromium, headless, its WebGL2 on
//! SwiftShader. The page draws every shipped scene from phongc's GLSL ES 3.00, bound by
//! the manifest's names alone, and has the server judge its pixels against the CPU
//! reference (`phongc_render::neighbourhood_comparison`, `Bound::SAME_IMAGE`); these
//! tests read the page's verdict out of its DOM.
//!
//! Without Chromium this fails with the package to install; it never skips.

use phongc_tests::{Server, repo_root, serve, tool};
use std::path::Path;

/// The page at `query` once its scripts have settled, as Chromium's DOM serializes it.
fn page_dom(server: &Server, query: &str) -> String {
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
            &server.page(query),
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
        let Some(program) = compilation.program() else {
            continue;
        };
        for scene in &program.scenes {
            scenes.push((relative.clone(), scene.name.clone()));
        }
        // A `shader` block whose coefficients are a uniform: its preview.
        for shader in program
            .declared_shaders
            .iter()
            .filter(|s| s.material.is_none())
        {
            scenes.push((relative.clone(), format!("shader:{}", shader.name)));
        }
    }
    scenes
}

/// The witness can fail: the flat sphere drawn as WebGL2 draws a mesh given as is (each
/// triangle's last vertex for `flat` varyings) is far from the reference, as the issue
/// that asked for `provoking_vertex` measured.
#[test]
fn webgl2_ignoring_the_provoking_vertex_is_caught() {
    let shaders = repo_root().join("shaders");
    let server = serve(&shaders);
    let query = "file=examples/flat.phong&scene=flat_demo&size=256";
    let honoured = verdict(&page_dom(&server, query));
    assert_eq!(honoured["failures"], serde_json::json!([]));
    let ignored = verdict(&page_dom(&server, &format!("{query}&provoking=ignore")));
    let share = ignored["share_over_one"].as_f64().unwrap();
    assert!(
        share > 0.5 && ignored["max_levels"].as_u64().unwrap() > 50,
        "{ignored}"
    );
}
/// A scene whose one object names the model `phogn`: E0016 at a known span.
const MISSPELLED_MODEL: &str = "scene s {\n    camera { eye = (0, 0, 3); target = (0, 0, 0); fov = 45 }\n    \
    light sun { direction = (-1, -1, -1); color = rgb(1, 1, 1) }\n    \
    object ball { mesh = sphere(24, 12); material = jade; model = phogn }\n}\n";

/// The page in Chromium (headless): it loads, opens the first program file, and shows
/// that file's diagnostic as the terminal prints it, fetched and drawn by its own script.
#[test]
fn the_page_shows_a_files_diagnostics_in_a_real_browser() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.phong"), MISSPELLED_MODEL).unwrap();
    let server = serve(dir.path());
    let dom = page_dom(&server, "");
    assert!(
        dom.contains("error[E0016]: unknown option `phogn`"),
        "the page's report: {dom}"
    );
    assert!(dom.contains("did you mean `phong`?"), "{dom}");
    assert!(dom.contains(r#"<li class="open">a.phong</li>"#), "{dom}");
    // The code pane: the span underlined in the text, its message as its title, the
    // tokens coloured, a number per line (five, and the empty one after the last newline).
    assert!(
        dom.contains(
            r#"<span class="error" data-code="E0016" title="error[E0016]: unknown option `phogn`"#
        ),
        "{dom}"
    );
    assert!(
        dom.contains(r#"<span class="word">phogn</span></span>"#),
        "{dom}"
    );
    assert!(
        dom.contains(r#"<span class="keyword">scene</span>"#),
        "{dom}"
    );
    assert!(
        dom.contains(
            r#"<pre id="gutter" aria-hidden="true">1
2
3
4
5
6
</pre>"#
        ),
        "{dom}"
    );
}

/// The message of a diagnostic shows where the pointer is over its underlined span: the
/// layer under the text lines up with the text the textarea holds.
#[test]
fn hovering_a_diagnostics_span_shows_its_message() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.phong"), MISSPELLED_MODEL).unwrap();
    let server = serve(dir.path());
    let mut page = Browser::open(&server.page(""));
    page.until("document.querySelector('#highlight .error')");
    let hover = |page: &mut Browser, target: &str| {
        page.eval(&format!(
            "(() => {{ const b = {target}.getBoundingClientRect(); \
               document.getElementById('editor').dispatchEvent(new MouseEvent('mousemove', \
                 {{ clientX: b.left + b.width / 2, clientY: b.top + b.height / 2, bubbles: true }})); \
               return document.getElementById('editor').title; }})()"
        ))
    };
    let over = hover(&mut page, "document.querySelector('#highlight .error')");
    assert_eq!(
        over.as_str(),
        Some("error[E0016]: unknown option `phogn` (help: did you mean `phong`?)"),
        "{over}"
    );
    let elsewhere = hover(&mut page, "document.querySelector('#highlight .keyword')");
    assert_eq!(elsewhere.as_str(), Some(""), "{elsewhere}");
}

/// Chromium driven over the DevTools protocol on a pipe (`--remote-debugging-pipe`: the
/// browser reads NUL-terminated JSON commands on fd 3 and answers on fd 4), so that a
/// test can type and move controls as a person would, in real time.
struct Browser {
    child: std::process::Child,
    commands: std::fs::File,
    answers: std::io::BufReader<std::fs::File>,
    next_id: u64,
    session: String,
    _profile: tempfile::TempDir,
}

impl Browser {
    fn open(url: &str) -> Browser {
        use std::os::fd::FromRawFd;
        use std::os::unix::process::CommandExt;
        let mut to_browser = [0; 2];
        let mut from_browser = [0; 2];
        // SAFETY: pipe2 writes two fds into each array.
        unsafe {
            assert_eq!(libc::pipe2(to_browser.as_mut_ptr(), libc::O_CLOEXEC), 0);
            assert_eq!(libc::pipe2(from_browser.as_mut_ptr(), libc::O_CLOEXEC), 0);
        }
        let (child_reads, child_writes) = (to_browser[0], from_browser[1]);
        let profile = tempfile::tempdir().unwrap();
        let mut command = tool("chromium", "chromium");
        command.args([
            "--headless",
            "--no-sandbox",
            "--no-first-run",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--remote-debugging-pipe",
            // WebGPU on SwiftShader (Dawn's Vulkan backend): the page draws with it too.
            "--enable-unsafe-webgpu",
            &format!("--user-data-dir={}", profile.path().display()),
            url,
        ]);
        command.stderr(std::process::Stdio::null());
        // SAFETY: only async-signal-safe calls (dup2) between fork and exec.
        unsafe {
            command.pre_exec(move || {
                if libc::dup2(child_reads, 3) < 0 || libc::dup2(child_writes, 4) < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = command.spawn().expect("chromium starts");
        // SAFETY: the parent's ends, owned from here on; the child's ends are closed here.
        let (commands, answers) = unsafe {
            libc::close(child_reads);
            libc::close(child_writes);
            (
                std::fs::File::from_raw_fd(to_browser[1]),
                std::fs::File::from_raw_fd(from_browser[0]),
            )
        };
        let mut browser = Browser {
            child,
            commands,
            answers: std::io::BufReader::new(answers),
            next_id: 0,
            session: String::new(),
            _profile: profile,
        };
        let targets = browser.call("Target.getTargets", serde_json::json!({}));
        let page = targets["targetInfos"]
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["type"] == "page")
            .expect("a page")["targetId"]
            .clone();
        let attached = browser.call(
            "Target.attachToTarget",
            serde_json::json!({ "targetId": page, "flatten": true }),
        );
        browser.session = attached["sessionId"].as_str().unwrap().to_string();
        browser
    }

    fn call(&mut self, method: &str, params: serde_json::Value) -> serde_json::Value {
        self.try_call(method, params)
            .unwrap_or_else(|e| panic!("{method}: {e}"))
    }

    fn try_call(
        &mut self,
        method: &str,
        params: serde_json::Value,
    ) -> Result<serde_json::Value, serde_json::Value> {
        use std::io::{BufRead, Write};
        self.next_id += 1;
        let mut message =
            serde_json::json!({ "id": self.next_id, "method": method, "params": params });
        if !self.session.is_empty() {
            message["sessionId"] = serde_json::json!(self.session);
        }
        let mut bytes = message.to_string().into_bytes();
        bytes.push(0);
        self.commands
            .write_all(&bytes)
            .expect("the browser reads commands");
        loop {
            let mut answer = Vec::new();
            let read = self
                .answers
                .read_until(0, &mut answer)
                .expect("the browser answers");
            assert!(read > 0, "the browser closed its pipe");
            answer.pop();
            let answer: serde_json::Value = serde_json::from_slice(&answer).unwrap();
            if answer["id"] == self.next_id {
                return match answer.get("error") {
                    Some(error) => Err(error.clone()),
                    None => Ok(answer["result"].clone()),
                };
            }
        }
    }

    /// Evaluates `script` (an expression, awaited if a promise) in the page.
    fn eval(&mut self, script: &str) -> serde_json::Value {
        let params = serde_json::json!({ "expression": script, "awaitPromise": true, "returnByValue": true });
        // The page may still be navigating from the blank one the browser opens with.
        let mut tries = 0;
        let result = loop {
            match self.try_call("Runtime.evaluate", params.clone()) {
                Ok(result) => break result,
                Err(e) if tries < 100 && e.to_string().contains("context") => {
                    tries += 1;
                    std::thread::sleep(std::time::Duration::from_millis(100));
                }
                Err(e) => panic!("{script}: {e}"),
            }
        };
        assert!(
            result.get("exceptionDetails").is_none(),
            "{script}: {}",
            result["exceptionDetails"]
        );
        result["result"]["value"].clone()
    }

    /// Waits (up to 60 s of real time) until `condition` holds in the page; the seconds it took.
    fn until(&mut self, condition: &str) -> f64 {
        let script = format!(
            "new Promise((done, fail) => {{ const start = performance.now(); \
               const t = setInterval(() => {{ let ok = false; try {{ ok = ({condition}); }} catch (e) {{}} \
                 if (ok) {{ clearInterval(t); done((performance.now() - start) / 1000); }} \
                 else if (performance.now() - start > 60000) {{ clearInterval(t); fail(new Error('timed out: ' + {condition:?})); }} }}, 5); }})"
        );
        self.eval(&script).as_f64().unwrap()
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Typing an error shows its diagnostic; a colour control and a slider change the
/// WebGL2 image, which stays the reference's; nothing is written until Save.
#[test]
fn typing_and_controls_change_what_the_page_shows() {
    let dir = tempfile::tempdir().unwrap();
    let text = "material paint : white_plastic { diffuse = rgb(0.8, 0.2, 0.1); shininess = 20 }\n\
        scene s {\n    camera { eye = (0, 0, 3); target = (0, 0, 0); fov = 45 }\n    \
        light sun { direction = (-1, -1, -1); color = rgb(1, 1, 1) }\n    \
        object ball { mesh = sphere(24, 12); material = paint; model = phong }\n}\n";
    std::fs::write(dir.path().join("a.phong"), text).unwrap();
    let server = serve(dir.path());
    let mut page = Browser::open(&server.page("size=128"));
    let verdict_passes = "document.getElementById('verdict').dataset.result && \
        JSON.parse(document.getElementById('verdict').dataset.result).failures.length === 0";
    page.until(verdict_passes);
    let image = |page: &mut Browser| page.eval("document.getElementById('webgl').toDataURL()");
    let first = image(&mut page);

    // Typing: the editor's text replaced as an input event would, then its diagnostic.
    let typed = text.replace("model = phong", "model = phogn");
    page.eval(&format!(
        "(() => {{ const e = document.getElementById('editor'); e.value = {typed:?}; \
           e.dispatchEvent(new Event('input')); }})()"
    ));
    let latency = page.until("document.getElementById('report').textContent.includes('E0016')");
    let report = page.eval("document.getElementById('report').textContent");
    let report = report.as_str().unwrap();
    assert!(
        report.contains("error[E0016]: unknown option `phogn`"),
        "{report}"
    );
    assert!(report.contains("a.phong:5:"), "{report}");
    println!("typed error to its diagnostic: {:.0} ms", 1e3 * latency);
    let frames =
        |page: &mut Browser| page.eval("document.getElementById('verdict').dataset.frames");
    let drawn = frames(&mut page);
    page.eval(&format!(
        "(() => {{ const e = document.getElementById('editor'); e.value = {text:?}; \
           e.dispatchEvent(new Event('input')); }})()"
    ));
    page.until("document.getElementById('report').textContent === 'no diagnostics'");
    // The restored text's own frame: until it is drawn, a frame counted after the control
    // below could be this one, of the old colour.
    page.until(&format!(
        "Number(document.getElementById('verdict').dataset.frames) > {} && ({verdict_passes})",
        drawn.as_str().unwrap()
    ));

    // The diffuse colour's picker: the text changes at its span, the image follows.
    page.until("document.querySelector('[data-control=\"material paint/diffuse\"]')");
    let before = frames(&mut page);
    page.eval(
        "(() => { const i = document.querySelector('[data-control=\"material paint/diffuse\"]'); \
           i.value = '#1acc33'; i.dispatchEvent(new Event('input')); })()",
    );
    let latency = page.until(&format!(
        "Number(document.getElementById('verdict').dataset.frames) > {} && ({verdict_passes})",
        before.as_str().unwrap()
    ));
    println!(
        "colour control to the judged WebGL2 image: {:.0} ms",
        1e3 * latency
    );
    let edited = page.eval("document.getElementById('editor').value");
    assert!(
        edited
            .as_str()
            .unwrap()
            .contains("diffuse = rgb(0.102, 0.8, 0.2)"),
        "{edited}"
    );
    let second = image(&mut page);
    assert_ne!(first, second, "the WebGL2 image changed");

    // The shininess slider.
    let before = page.eval("document.getElementById('verdict').dataset.frames");
    page.eval(
        "(() => { const i = document.querySelector('[data-control=\"material paint/shininess\"]'); \
           i.value = '90'; i.dispatchEvent(new Event('input')); })()",
    );
    page.until(&format!(
        "Number(document.getElementById('verdict').dataset.frames) > {} && ({verdict_passes})",
        before.as_str().unwrap()
    ));
    assert!(
        page.eval("document.getElementById('editor').value")
            .as_str()
            .unwrap()
            .contains("shininess = 90")
    );
    assert_ne!(image(&mut page), second);

    // Nothing is on disk until Save, which writes the edited text.
    assert_eq!(
        std::fs::read_to_string(dir.path().join("a.phong")).unwrap(),
        text
    );
    page.eval("document.getElementById('save').click()");
    page.until("document.getElementById('status').textContent.startsWith('saved')");
    let saved = std::fs::read_to_string(dir.path().join("a.phong")).unwrap();
    assert!(
        saved.contains("rgb(0.102, 0.8, 0.2)") && saved.contains("shininess = 90"),
        "{saved}"
    );

    // An edit on disk (an editor saving by rename) shows too.
    let broken = saved.replace("model = phong", "model = gourad");
    phongc::write_atomically(&dir.path().join("a.phong"), broken.as_bytes()).unwrap();
    // The open file, with no unsaved edits, is reloaded, and its diagnostic shown.
    let latency = page.until(&format!(
        "document.getElementById('editor').value === {broken:?} && \
         document.getElementById('report').textContent.includes('gourad')"
    ));
    println!(
        "an edit on disk to the page showing it: {:.0} ms",
        1e3 * latency
    );
}

/// A uniform-material shader's preview: its coefficients come from the page's controls
/// into the material uniform (the program's text is not touched), and the WebGL2 image,
/// drawn by the shader itself, stays the reference's as they change.
#[test]
fn a_uniform_materials_coefficients_are_set_at_run_time() {
    let shaders = repo_root().join("shaders");
    let server = serve(&shaders);
    let mut page = Browser::open(
        &server.page("file=examples/shaders.phong&scene=shader:any_gouraud&size=128"),
    );
    let passes = "document.getElementById('verdict').dataset.result && \
        JSON.parse(document.getElementById('verdict').dataset.result).failures.length === 0";
    page.until(passes);
    page.until("document.querySelector('[data-control=\"uniform/diffuse\"]')");
    let text = page.eval("document.getElementById('editor').value");
    let image = |page: &mut Browser| page.eval("document.getElementById('webgl').toDataURL()");
    let first = image(&mut page);
    for (control, value) in [("uniform/diffuse", "#20c040"), ("uniform/shininess", "100")] {
        let frames = page.eval("document.getElementById('verdict').dataset.frames");
        page.eval(&format!(
            "(() => {{ const i = document.querySelector('[data-control=\"{control}\"]'); \
               i.value = '{value}'; i.dispatchEvent(new Event('input')); }})()"
        ));
        page.until(&format!(
            "Number(document.getElementById('verdict').dataset.frames) > {} && ({passes})",
            frames.as_str().unwrap()
        ));
    }
    assert_ne!(
        image(&mut page),
        first,
        "the coefficients reached the shader"
    );
    assert_eq!(page.eval("document.getElementById('editor').value"), text);
    let verdict = page.eval("document.getElementById('verdict').dataset.result");
    assert!(
        verdict.as_str().unwrap().contains("shader:any_gouraud"),
        "{verdict}"
    );
}

/// WebGPU (Dawn and Tint on SwiftShader): every shipped scene from phongc's WGSL, bound
/// by the manifest's binding numbers, judged as WebGL2's image is.
/// One page, every shipped scene chosen in turn: each draw gives two verdicts, WebGL2's and
/// WebGPU's, each against the CPU reference (one browser session for both witnesses: a
/// browser started per scene cost a minute of the test command).
#[test]
fn webgl2_and_webgpu_draw_every_shipped_scene_as_the_cpu_reference_does() {
    let shaders = repo_root().join("shaders");
    let server = serve(&shaders);
    let scenes = scenes_under(&shaders);
    assert!(scenes.len() >= 15, "{scenes:?}");
    assert!(
        scenes.iter().any(|(_, s)| s.starts_with("shader:")),
        "{scenes:?}"
    );
    let (file, first) = &scenes[0];
    let mut page = Browser::open(&server.page(&format!("file={file}&scene={first}&size=256")));
    let witnesses = [
        ("WebGL2", "document.getElementById('verdict')"),
        ("WebGPU", "document.getElementById('verdict-webgpu')"),
    ];
    let (_, webgpu) = witnesses[1];
    page.until(&format!(
        "{webgpu}.dataset.result || {webgpu}.textContent.includes('no WebGPU')"
    ));
    let text = page.eval(&format!("{webgpu}.textContent"));
    assert!(
        !text.as_str().unwrap().contains("no WebGPU"),
        "Chromium offers no WebGPU adapter here (it runs on SwiftShader with --enable-unsafe-webgpu)"
    );
    let frames = |page: &mut Browser, verdict: &str| {
        page.eval(&format!("Number({verdict}.dataset.frames || 0)"))
            .as_f64()
            .unwrap()
    };
    let mut failures = Vec::new();
    for (i, (_, scene)) in scenes.iter().enumerate() {
        let drawn = |verdict: &str, before: f64| {
            format!(
                "Number({verdict}.dataset.frames || 0) > {before} && JSON.parse({verdict}.dataset.result).scene === {scene:?}"
            )
        };
        if i > 0 {
            let before = witnesses.map(|(_, verdict)| frames(&mut page, verdict));
            page.eval(&format!(
                "(() => {{ const s = document.getElementById('scene'); s.value = {scene:?}; \
                   s.dispatchEvent(new Event('change')); }})()"
            ));
            for ((_, verdict), before) in witnesses.iter().zip(before) {
                page.until(&drawn(verdict, before));
            }
        } else {
            for (_, verdict) in &witnesses {
                page.until(&drawn(verdict, 0.0));
            }
        }
        for (witness, verdict) in &witnesses {
            let v: serde_json::Value = serde_json::from_str(
                page.eval(&format!("{verdict}.dataset.result"))
                    .as_str()
                    .unwrap(),
            )
            .unwrap();
            println!(
                "{witness} {scene:<20} compared {:>6} of {:>6}  worst {} level(s) (pixel for pixel {})",
                v["compared"], v["covered"], v["max_levels"], v["max_levels_direct"]
            );
            if let Some(error) = v.get("error") {
                failures.push(format!("{witness} {scene}: {error}"));
            } else if !v["failures"].as_array().unwrap().is_empty() {
                failures.push(format!("{witness} {scene}: {}", v["failures"]));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// docs/language.md, "Why is this pixel this colour?": a scripted click on the reference's
/// image shows the probe of that pixel, whose object and levels are the CPU reference's
/// there (its whole render's, made here).
#[test]
fn a_click_on_an_image_explains_that_pixel() {
    let shaders = repo_root().join("shaders");
    let server = serve(&shaders);
    let (file, scene_name, size) = ("scenes/stage.phong", "stage", 256u32);
    let mut page =
        Browser::open(&server.page(&format!("file={file}&scene={scene_name}&size={size}")));
    page.until("document.getElementById('verdict').dataset.result");
    let compilation = phongc::compile(phongc::load_sources(&[shaders.join(file)]).unwrap());
    let scene = compilation
        .program()
        .unwrap()
        .scene(scene_name)
        .unwrap()
        .clone();
    let frame = phongc_reference::render(&scene, size, size).unwrap();
    let levels = phongc_render::frame_rgba8(&frame).data;
    // A covered pixel and a background one.
    let covered = (0..size * size)
        .find(|&p| p % size > 20 && frame.object[p as usize] != phongc_reference::BACKGROUND)
        .unwrap();
    for p in [covered, 0] {
        let (x, y) = (p % size, p / size);
        page.eval(&format!(
            "(() => {{ const i = document.getElementById('reference'); const b = i.getBoundingClientRect(); \
               delete document.getElementById('probe').dataset.result; \
               i.dispatchEvent(new MouseEvent('click', {{ clientX: b.left + ({x} + 0.5) * b.width / {size}, \
                 clientY: b.top + ({y} + 0.5) * b.height / {size}, bubbles: true }})); }})()"
        ));
        page.until("document.getElementById('probe').dataset.result");
        let shown: serde_json::Value = serde_json::from_str(
            page.eval("document.getElementById('probe').dataset.result")
                .as_str()
                .unwrap(),
        )
        .unwrap();
        assert_eq!(
            (shown["x"].as_u64(), shown["y"].as_u64()),
            (Some(x.into()), Some(y.into()))
        );
        let object = frame.object[p as usize];
        let expected = (object != phongc_reference::BACKGROUND)
            .then(|| scene.objects[object as usize].name.clone());
        assert_eq!(
            shown["object"].as_str().map(str::to_string),
            expected,
            "{shown}"
        );
        let at = 4 * p as usize;
        let want: Vec<u64> = levels[at..at + 3].iter().map(|&c| c.into()).collect();
        let got: Vec<u64> = shown["levels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert_eq!(got, want, "({x}, {y})");
        let text = page.eval("document.getElementById('probe').textContent");
        assert!(
            text.as_str()
                .unwrap()
                .contains(&format!("pixel ({x}, {y})")),
            "{text}"
        );
    }
}

/// A probed pixel of an object whose lights are dynamic names the host's list there (what
/// it visits, what it leaves out and the bound), and one of a per-vertex object under a
/// texture its modulated parts, as `phongc explain` does.
#[test]
fn a_probe_shows_the_list_dynamic_lights_visit_and_the_parts_of_a_modulated_pixel() {
    let shaders = repo_root().join("shaders");
    let server = serve(&shaders);
    let (x, y) = (64, 90);
    let mut page = Browser::open(&server.page(&format!(
        "file=scenes/lanterns.phong&scene=lanterns&size=128&probe={x},{y}"
    )));
    page.until("document.getElementById('probe').dataset.result");
    let text = page.eval("document.getElementById('probe').textContent");
    let text = text.as_str().unwrap();
    let compilation =
        phongc::compile(phongc::load_sources(&[shaders.join("scenes/lanterns.phong")]).unwrap());
    let scene = compilation
        .program()
        .unwrap()
        .scene("lanterns")
        .unwrap()
        .clone();
    let probe = phongc_reference::probe(&scene, (128, 128), (x, y)).unwrap();
    let list =
        phongc_render::probed_lights(&scene, &probe).expect("the floor's lights are dynamic");
    let expected = format!(
        "visits {} of {} ({}",
        list.list.visited.len(),
        scene.lights.len(),
        scene.lights[list.list.visited[0] as usize].name
    );
    assert!(text.contains("lights at run time, cluster ("), "{text}");
    assert!(text.contains(&expected), "{expected} not in {text}");
    // A Gouraud bead under a colour texture: its parts, each times its texel.
    let mut page = Browser::open(
        &server.page("file=scenes/textured.phong&scene=textured&size=256&probe=170,100"),
    );
    page.until("document.getElementById('probe').dataset.result");
    let text = page.eval("document.getElementById('probe').textContent");
    let text = text.as_str().unwrap();
    for part in [
        "object bead",
        "the untextured coefficients, lit per vertex",
        "the coefficients of",
        "the pixel: the parts summed, clamped",
    ] {
        assert!(text.contains(part), "{part} not in {text}");
    }
}

/// The term buttons show the reference's image term by term: the four images, read back
/// in the browser, add up to the full image at every pixel where nothing is clamped,
/// within their quantization (each term and the image are rounded to a level: 2.5 levels).
#[test]
fn the_term_buttons_show_terms_that_add_up_to_the_image() {
    let shaders = repo_root().join("shaders");
    let server = serve(&shaders);
    let mut page = Browser::open(&server.page("file=scenes/stage.phong&scene=stage&size=128"));
    page.until("document.getElementById('verdict').dataset.result");
    let pixels = |page: &mut Browser, term: &str| -> Vec<u8> {
        page.eval(&format!(
            "document.querySelector('#terms button[data-term={term}]').click()"
        ));
        page.until(&format!(
            "document.getElementById('reference').dataset.term === '{term}' && document.getElementById('reference').complete"
        ));
        let values = page.eval(
            "(() => { const i = document.getElementById('reference'); const c = document.createElement('canvas'); \
               c.width = i.naturalWidth; c.height = i.naturalHeight; const g = c.getContext('2d'); g.drawImage(i, 0, 0); \
               return Array.from(g.getImageData(0, 0, c.width, c.height).data); })()",
        );
        values
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap() as u8)
            .collect()
    };
    let terms: Vec<Vec<u8>> = ["emissive", "ambient", "diffuse", "specular"]
        .iter()
        .map(|t| pixels(&mut page, t))
        .collect();
    let all = pixels(&mut page, "all");
    assert_eq!(all.len(), 128 * 128 * 4);
    let (mut compared, mut lit) = (0, 0);
    for p in 0..128 * 128 {
        for c in 0..3 {
            let sum: u32 = terms.iter().map(|t| u32::from(t[4 * p + c])).sum();
            if sum >= 250 {
                continue;
            }
            let full = u32::from(all[4 * p + c]);
            assert!(
                sum.abs_diff(full) <= 2,
                "pixel {p} channel {c}: terms {sum}, image {full}"
            );
            compared += 1;
            lit += usize::from(terms[2][4 * p + c] > 0);
        }
    }
    assert!(
        compared > 20_000 && lit > 10_000,
        "{compared} compared, {lit} lit"
    );
}
