// The authoring page: edits go to the server unsaved (POST /api/check) as the user
// types; the server answers with the diagnostics, every generated file and the scenes,
// then the CPU reference's image. Saving sends the version the file was read at, so a
// file changed elsewhere (another tab, an editor) is never overwritten silently.
"use strict";

const $ = (id) => document.getElementById(id);
const PREVIEW = "shader:";
const state = { coefficients: { emissive: [0, 0, 0], ambient: [0.1, 0.1, 0.1], diffuse: [0.6, 0.4, 0.3], specular: [0.5, 0.5, 0.5], shininess: 32 }, path: null, version: null, text: "", dirty: false, versions: {}, outputs: [], seq: 0, others: {}, controls: [] };

// The secret this run of `phongc serve` printed with the page's address: the API
// refuses requests without it, so no other page on this machine can drive the server.
const TOKEN = new URLSearchParams(location.search).get("token");
// This page's name for itself: a request that carries it and a larger `seq` tells the
// server that this page's earlier work, still waiting, need not be done.
const PAGE = Array.from(crypto.getRandomValues(new Uint8Array(8)), (b) => b.toString(16).padStart(2, "0")).join("");

async function api(method, url, body, seq) {
  const headers = {};
  if (body !== undefined) headers["content-type"] = "application/json";
  if (TOKEN) headers["x-phongc-token"] = TOKEN;
  if (seq !== undefined) Object.assign(headers, { "x-phongc-page": PAGE, "x-phongc-seq": String(seq) });
  const ask = () => fetch(url, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  let response = await ask();
  // Busy with other pages' work: wait as the server says, a few times, before giving up.
  for (let tries = 0; response.status === 503 && tries < 8; tries++) {
    const seconds = Number(response.headers.get("retry-after")) || 1;
    await new Promise((done) => setTimeout(done, 1000 * seconds));
    if (seq !== undefined && seq !== state.seq) break; // superseded meanwhile
    response = await ask();
  }
  return response;
}

// The unsaved files: the open one, and others a control has changed.
function edits() {
  const all = { ...state.others };
  if (state.path && state.dirty && state.path.endsWith(".phong")) all[state.path] = $("editor").value;
  return all;
}

async function listFiles() {
  const response = await api("GET", "/api/files");
  const body = await response.json();
  if (!response.ok) { $("status").textContent = body.error; return []; }
  const { files } = body;
  const list = $("files");
  list.replaceChildren(...files.map((file) => {
    const item = document.createElement("li");
    item.textContent = file;
    item.className = file === state.path ? "open" : "";
    item.onclick = () => open(file);
    return item;
  }));
  return files;
}

async function open(path) {
  const response = await api("GET", "/api/file?path=" + encodeURIComponent(path));
  const body = await response.json();
  if (!response.ok) { $("status").textContent = body.error; return; }
  Object.assign(state, { path, version: body.version, text: body.text, dirty: false });
  $("editor").value = body.text;
  $("editor").disabled = false;
  state.diagnostics = [];
  paint();
  $("path").textContent = path;
  $("save").disabled = !(path.endsWith(".phong") || path.endsWith(".mtl"));
  $("conflict").hidden = true;
  await listFiles();
  refresh();
}

let timer = null;
function edited() {
  paint();
  state.dirty = $("editor").value !== state.text;
  $("status").textContent = state.dirty ? "unsaved" : "saved";
  clearTimeout(timer);
  timer = setTimeout(refresh, 120);
}

async function refresh() {
  const seq = ++state.seq;
  const started = performance.now();
  const asked = $("scene").value || state.wantedScene || null;
  const response = await api("POST", "/api/check", { edits: edits(), scene: asked }, seq);
  const body = await response.json();
  if (seq !== state.seq) return; // a newer edit is on its way
  if (!response.ok) { $("report").textContent = body.error; return; }
  $("report").textContent = body.report || "no diagnostics";
  // Diagnostics of the open file are underlined at their spans (of the text they were
  // made from: a newer edit is on its way otherwise).
  state.diagnostics = body.diagnostics.filter((d) => d.file === state.path);
  paint();
  $("report").className = body.diagnostics.some((d) => d.severity === "error") ? "errors" : "";
  state.outputs = body.outputs;
  // Two files side by side: by default one shader's WGSL and its GLSL fragment stage.
  const names = body.outputs.map((o) => o.name);
  const first = names.find((n) => n.endsWith(".wgsl"));
  const defaults = [first, first && names.find((n) => n === first.replace(/\.wgsl$/, ".frag"))];
  ["output", "output2"].forEach((id, k) => {
    const select = $(id);
    const chosen = select.value;
    select.replaceChildren(...names.map((n) => new Option(n, n)));
    if (names.includes(chosen)) select.value = chosen;
    else if (defaults[k]) select.value = defaults[k];
  });
  showOutput();
  const scene = $("scene");
  const current = scene.value;
  scene.replaceChildren(
    ...body.scenes.map((s) => new Option(s, s)),
    ...body.previews.map((s) => new Option(`shader ${s} (uniform material)`, PREVIEW + s)),
  );
  const offered = [...scene.options].map((o) => o.value);
  if (offered.includes(state.wantedScene)) { scene.value = state.wantedScene; state.wantedScene = null; }
  else if (offered.includes(current)) scene.value = current;
  // The controls came for the scene asked for: ask again for the one now shown.
  if (scene.value && scene.value !== asked) return refresh();
  showControls(scene.value.startsWith(PREVIEW) ? uniformControls() : body.controls);
  await drawAll(seq);
  $("status").textContent = (state.dirty ? "unsaved" : "saved") + ` · ${Math.round(performance.now() - started)} ms`;
}

function showOutput() {
  for (const [select, code] of [["output", "code"], ["output2", "code2"]]) {
    const chosen = state.outputs.find((o) => o.name === $(select).value);
    $(code).textContent = chosen ? chosen.text : "";
  }
}

// What to draw: a scene, or a uniform-material shader's preview with the controls'
// coefficients.
function target(size) {
  const chosen = $("scene").value;
  const request = { edits: edits(), width: size, height: size };
  if (chosen.startsWith(PREVIEW)) {
    request.preview = { shader: chosen.slice(PREVIEW.length), coefficients: state.coefficients };
  } else {
    request.scene = chosen;
  }
  return request;
}

// The scene in WebGL2, and in WebGPU where the browser has it; then one request renders
// the CPU reference and judges both images against it.
async function drawAll(seq) {
  const scene = $("scene").value;
  if (!scene) { $("reference").removeAttribute("src"); $("verdict").textContent = ""; return; }
  const size = Number($("size").value);
  const request = target(size);
  const response = await api("POST", "/api/draw", request, seq);
  const list = await response.json();
  if (seq !== state.seq) return;
  if (!response.ok) { $("verdict").textContent = list.error; return; }
  const images = {};
  const failed = (verdict, witness, e) => {
    verdict.className = "fails";
    verdict.textContent = `${witness}: ${e.message}`;
    verdict.dataset.result = JSON.stringify({ scene, error: e.message });
  };
  try {
    state.drawn = { size, webgl2: drawScene($("webgl"), list, { honourProvokingVertex: $("provoking").checked }) };
    images.webgl2 = toBase64(state.drawn.webgl2);
    $("webgl").style.width = $("webgl").style.height = size + "px";
  } catch (e) {
    failed($("verdict"), "WebGL2", e);
  }
  try {
    const pixels = await drawSceneWebGPU(list);
    if (seq !== state.seq) return;
    if (pixels) {
      const canvas = $("webgpu");
      canvas.width = list.width;
      canvas.height = list.height;
      canvas.getContext("2d").putImageData(new ImageData(new Uint8ClampedArray(pixels.buffer), list.width, list.height), 0, 0);
      canvas.style.width = canvas.style.height = list.width + "px";
      images.webgpu = toBase64(pixels);
      if (state.drawn) state.drawn.webgpu = pixels;
    } else {
      $("verdict-webgpu").textContent = "this browser offers no WebGPU";
    }
  } catch (e) {
    failed($("verdict-webgpu"), "WebGPU", e);
  }
  const judged = await api("POST", "/api/compare", { ...request, images }, seq);
  const body = await judged.json();
  if (seq !== state.seq) return;
  if (!judged.ok) { $("verdict").textContent = body.error; return; }
  state.referenceImage = "data:image/png;base64," + body.reference;
  state.terms = null;
  showTerm("all");
  $("reference").style.width = $("reference").style.height = size + "px";
  const witnesses = { webgl2: ["WebGL2", $("verdict"), $("heatmap")], webgpu: ["WebGPU", $("verdict-webgpu"), $("heatmap-webgpu")] };
  for (const [name, agreement] of Object.entries(body.agreements)) {
    const [witness, verdict, heatmap] = witnesses[name];
    showVerdict(scene, size, agreement, witness, verdict, heatmap);
  }
  // `?probe=x,y`: that pixel explained once the scene is drawn (a link to a question).
  if (state.wantedProbe) {
    const [x, y] = state.wantedProbe;
    state.wantedProbe = null;
    await probeAt($("reference"), size, x, y);
  }
}

function showVerdict(scene, size, agreement, witness, verdict, heatmap) {
  heatmap.src = "data:image/png;base64," + agreement.heatmap;
  heatmap.style.width = heatmap.style.height = size + "px";
  const passes = agreement.failures.length === 0;
  verdict.className = passes ? "" : "fails";
  verdict.textContent = `${witness} vs CPU reference: ${agreement.compared} of ${agreement.covered} covered pixels compared, ` +
    `worst ${agreement.max_levels} level(s), ${(100 * agreement.share_over_one).toFixed(3)}% over 1 level: ` +
    (passes ? "within" : "OUTSIDE") + ` the bound (${agreement.bound})` + (passes ? "" : ": " + agreement.failures.join("; "));
  const { heatmap: _, ...result } = agreement;
  verdict.dataset.result = JSON.stringify({ scene, ...result });
  // How many images have been drawn and judged: what a test waits on.
  verdict.dataset.frames = Number(verdict.dataset.frames || 0) + 1;
}

// Controls: each edits the program's text at its value's span (unsaved, like typing).
const number = (x) => String(Number(x.toFixed(4)));
const written = (kind, values) =>
  kind === "color" ? `rgb(${values.map(number).join(", ")})` : kind === "point" ? `(${values.map(number).join(", ")})` : number(values[0]);
const hex = (values) => "#" + values.map((v) => Math.round(v * 255).toString(16).padStart(2, "0")).join("");

async function textOf(file) {
  if (file === state.path) return $("editor").value;
  if (state.others[file] !== undefined) return state.others[file];
  const response = await api("GET", "/api/file?path=" + encodeURIComponent(file));
  return (await response.json()).text;
}

async function setControl(control, values) {
  if (control.uniform) {
    state.coefficients[control.property] = control.kind === "number" ? values[0] : values;
    control.values = values;
    clearTimeout(timer);
    timer = setTimeout(redraw, 60);
    return;
  }
  const text = await textOf(control.file);
  const replacement = written(control.kind, values);
  const changed = text.slice(0, control.start) + replacement + text.slice(control.end);
  const delta = replacement.length - (control.end - control.start);
  for (const other of state.controls) {
    if (other !== control && other.file === control.file && other.start >= control.end) {
      other.start += delta;
      other.end += delta;
    }
  }
  control.end = control.start + replacement.length;
  control.values = values;
  if (control.file === state.path) {
    $("editor").value = changed;
  } else {
    state.others[control.file] = changed;
  }
  edited();
}

function range(control) {
  const v = control.values[0];
  if (control.property === "fov") return [1, 170, 0.5];
  if (control.property === "alpha") return [0, 1, 0.01];
  if (control.property === "shininess") return [0, Math.max(128, 2 * v), 0.5];
  return [Math.min(0, 2 * v), Math.max(1, 2 * v), 0.01];
}

// A uniform-material shader's coefficients: the values a host writes into its material
// uniform at run time, not text of the program.
function uniformControls() {
  const c = state.coefficients;
  const colour = (property) => ({ owner: "uniform", property, kind: "color", values: c[property], uniform: true });
  return [
    colour("ambient"), colour("diffuse"), colour("specular"), colour("emissive"),
    { owner: "uniform", property: "shininess", kind: "number", values: [c.shininess], uniform: true },
  ];
}

function showControls(controls) {
  // While a control is being dragged its own element stays: only rebuild on a new set.
  const key = JSON.stringify(controls.map((c) => [c.file, c.owner, c.property, c.kind]));
  if (key === state.controlsKey) {
    controls.forEach((c, i) => Object.assign(state.controls[i], { start: c.start, end: c.end, values: c.values }));
    return;
  }
  state.controlsKey = key;
  state.controls = controls;
  const box = $("controls");
  box.replaceChildren();
  for (const control of controls) {
    const label = document.createElement("label");
    label.textContent = `${control.owner} · ${control.property}`;
    const cell = document.createElement("span");
    const name = `${control.owner}/${control.property}`;
    if (control.kind === "color" && control.values.every((v) => v >= 0 && v <= 1)) {
      const input = Object.assign(document.createElement("input"), { type: "color", value: hex(control.values) });
      input.dataset.control = name;
      input.oninput = () => {
        const v = [1, 3, 5].map((i) => parseInt(input.value.slice(i, i + 2), 16) / 255);
        setControl(control, v);
      };
      cell.append(input);
    } else if (control.kind === "number") {
      const [min, max, step] = range(control);
      const input = Object.assign(document.createElement("input"), { type: "range", min, max, step, value: control.values[0] });
      input.dataset.control = name;
      input.oninput = () => setControl(control, [Number(input.value)]);
      cell.append(input);
    } else {
      control.values.forEach((value, k) => {
        const input = Object.assign(document.createElement("input"), { type: "number", step: 0.1, value });
        input.dataset.control = `${name}/${k}`;
        input.oninput = () => {
          const values = [...control.values];
          values[k] = Number(input.value);
          setControl(control, values);
        };
        cell.append(input);
      });
    }
    box.append(label, cell);
  }
}

async function save(base) {
  const text = $("editor").value;
  const response = await api("PUT", "/api/file", { path: state.path, text, base });
  const body = await response.json();
  if (response.status === 409) {
    $("conflict").hidden = false;
    state.conflictCurrent = body.current;
    $("status").textContent = body.error;
    return;
  }
  if (!response.ok) { $("status").textContent = body.error; return; }
  Object.assign(state, { version: body.version, text, dirty: false });
  state.versions[state.path] = body.version;
  $("conflict").hidden = true;
  $("status").textContent = "saved";
  refresh();
}

// Files changed on disk (by an editor, or the other tab) show here within a poll.
async function poll() {
  try {
    const response = await api("GET", "/api/versions");
    if (!response.ok) return;
    const { versions } = await response.json();
    const changed = JSON.stringify(versions) !== JSON.stringify(state.versions);
    state.versions = versions;
    if (changed) {
      if (state.path && versions[state.path] && versions[state.path] !== state.version) {
        if (state.dirty) { $("conflict").hidden = false; state.conflictCurrent = versions[state.path]; }
        else await open(state.path);
      }
      await listFiles();
      refresh();
    }
  } finally {
    setTimeout(poll, 400);
  }
}

// The code pane: line numbers, the language's tokens coloured, each diagnostic of the
// open file underlined at its span (its message on hover), in a layer under the
// transparent textarea that is edited, scrolled with it.
const KEYWORDS = new Set([
  // blocks (docs/language.md, "A tour of the language")
  "material", "shader", "scene", "light", "object", "camera",
  // values
  "flat", "gouraud", "phong", "blinn", "unlit", "auto", "baked", "dynamic", "reflect", "halfway",
  "exact", "squaring", "schlick", "local", "infinite", "linear", "srgb", "repeat", "clamp",
  "true", "false", "rgb", "texture", "sphere", "torus", "cube", "plane", "mtl",
]);
const TOKENS = /(\/\/[^\n]*)|("(?:[^"\\\n]|\\.)*"?)|(\b\d+(?:\.\d*)?(?:[eE][-+]?\d+)?\b|\.\d+)|([A-Za-z_][A-Za-z0-9_]*)/g;
const escape = (t) => t.replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;");

// UTF-16 offsets of the text's UTF-8 byte offsets (diagnostics count bytes).
function utf16Offsets(text) {
  const offsets = [];
  let bytes = 0;
  for (let i = 0; i < text.length; i++) {
    offsets[bytes] = i;
    const c = text.codePointAt(i);
    bytes += c < 0x80 ? 1 : c < 0x800 ? 2 : c < 0x10000 ? 3 : 4;
    if (c >= 0x10000) i++;
  }
  offsets[bytes] = text.length;
  return (b) => offsets[b] ?? text.length;
}

function highlighted(text) {
  let html = "";
  let at = 0;
  for (const m of text.matchAll(TOKENS)) {
    html += escape(text.slice(at, m.index));
    const kind = m[1] ? "comment" : m[2] ? "string" : m[3] ? "number" : KEYWORDS.has(m[4]) ? "keyword" : "word";
    html += `<span class="${kind}">${escape(m[0])}</span>`;
    at = m.index + m[0].length;
  }
  return html + escape(text.slice(at));
}

function paint() {
  const text = $("editor").value;
  const at = utf16Offsets(text);
  const spans = (state.diagnostics ?? [])
    .map((d) => ({ d, start: at(d.start), end: Math.max(at(d.end), at(d.start) + 1) }))
    .sort((a, b) => a.start - b.start);
  let html = "";
  let done = 0;
  for (const { d, start, end } of spans) {
    if (start < done) continue; // overlapping spans: the first is underlined
    const title = escape(`${d.severity}[${d.code}]: ${d.message}` + (d.help ? ` (help: ${d.help})` : "")).replace(/"/g, "&quot;");
    html += highlighted(text.slice(done, start));
    html += `<span class="${d.severity === "error" ? "error" : "warning"}" data-code="${d.code}" title="${title}">${highlighted(text.slice(start, end))}</span>`;
    done = end;
  }
  // A final newline keeps the layer as tall as the textarea's last line.
  $("highlight").innerHTML = html + highlighted(text.slice(done)) + "\n";
  const lines = text.split("\n").length;
  $("gutter").textContent = Array.from({ length: lines }, (_, i) => i + 1).join("\n") + "\n";
  scrolled();
}

function scrolled() {
  $("highlight").scrollTop = $("gutter").scrollTop = $("editor").scrollTop;
  $("highlight").scrollLeft = $("editor").scrollLeft;
}

// The textarea is on top: its title shows the message of a diagnostic under the pointer.
function hovered(event) {
  const editor = $("editor");
  const style = getComputedStyle(editor);
  const line = parseFloat(style.lineHeight);
  const probe = document.createElement("span");
  probe.textContent = "0".repeat(10);
  probe.style.font = style.font;
  document.body.append(probe);
  const column = probe.getBoundingClientRect().width / 10;
  probe.remove();
  const bounds = editor.getBoundingClientRect();
  const row = Math.floor((event.clientY - bounds.top - parseFloat(style.paddingTop) + editor.scrollTop) / line);
  const col = Math.floor((event.clientX - bounds.left - parseFloat(style.paddingLeft) + editor.scrollLeft) / column);
  const lines = editor.value.split("\n");
  let offset = -1;
  if (row >= 0 && row < lines.length && col >= 0 && col <= lines[row].length) {
    offset = lines.slice(0, row).reduce((n, l) => n + l.length + 1, 0) + col;
  }
  const at = utf16Offsets(editor.value);
  const under = (state.diagnostics ?? []).find((d) => offset >= at(d.start) && offset < Math.max(at(d.end), at(d.start) + 1));
  editor.title = under ? `${under.severity}[${under.code}]: ${under.message}` + (under.help ? ` (help: ${under.help})` : "") : "";
}

// docs/language.md, "Why is this pixel this colour?": a click on any of the three images
// asks the CPU reference to explain that pixel, shown beside what WebGL2 and WebGPU drew.
const v3 = (v) => "(" + v.map((c) => c.toFixed(4)).join(", ") + ")";
function describeEvaluation(e, lights) {
  const c = e.coefficients;
  const rows = [
    `  ke ${v3(c.ke)}  ka ${v3(c.ka)}  kd ${v3(c.kd)}  ks ${v3(c.ks)}  n ${c.shininess.toFixed(3)}`,
    ...e.texels.map((t) => `  ${t.coefficient} sampled from ${t.file} at uv (${t.uv.map((u) => u.toFixed(4)).join(", ")}), level of detail ${t.lod.toFixed(3)} (level ${t.level.toFixed(3)}): ${v3(t.value)}`),
    `  N ${v3(c.n)}  V ${v3(c.v)}`,
    `  ke + ka·ambient = ${v3(c.ke.map((k, i) => k + c.scene_ambient[i]))}`,
  ];
  for (const l of e.lights) {
    const name = (lights[l.light] ?? "?").padEnd(12);
    if (l.skipped) { rows.push(`  ${name} ${l.skipped === "PastItsRange" ? "past its range" : "at the point itself"}: adds nothing`); continue; }
    rows.push(`  ${name} d ${l.distance === null ? "-" : l.distance.toFixed(4)}  att ${l.attenuation.toFixed(4)}  window ${l.window.toFixed(4)}  cone ${l.cone.toFixed(4)}  N·L ${l.n_dot_l.toFixed(4)}  cos ${l.cosine.toFixed(4)}  spec ${l.highlight.toFixed(5)}  + ${v3(l.added)}  specular + ${v3(l.specular)}`);
  }
  rows.push(`  first sum ${v3(e.primary)} + specular sum ${v3(e.specular_sum)} → clamped ${v3(e.color)}`);
  return rows.join("\n");
}

// Where and how the equation was evaluated: at the pixel, at the vertices, or per vertex
// in parts each multiplied by a texture's texel.
function describeEvaluated(at, lights) {
  const lines = [];
  const vertices = (list) => list.flatMap((v) => [`evaluated at vertex ${v.vertex} (weight ${v.weight.toFixed(4)})`, describeEvaluation(v.evaluation, lights)]);
  if (at.Pixel) {
    lines.push(`evaluated at the pixel, with the normal ${v3(at.Pixel.normal)}`);
    const m = at.Pixel.mapped;
    if (m) lines.push(`  from ${m.file} at level of detail ${m.lod.toFixed(3)} (level ${m.level.toFixed(3)}): ${m.texel ? `texel ${v3(m.texel)}` : "a height map's slopes"}, m ${v3(m.tangent_space)}`,
      `  T ${v3(m.tangent)}  B ${v3(m.bitangent)}  N ${v3(m.normal)}  m.x·T + m.y·B + m.z·N = ${v3(m.mapped)}`);
    lines.push(describeEvaluation(at.Pixel.evaluation, lights));
  } else if (at.Vertices) {
    lines.push(...vertices(at.Vertices.vertices), "the pixel: the vertices' colours mixed with the weights, each part clamped");
  } else if (at.Modulated) {
    for (const part of at.Modulated.parts) {
      const t = part.texel;
      lines.push(t ? `the coefficients of ${t.file}, lit per vertex, times its texel at uv (${t.uv.map((u) => u.toFixed(4)).join(", ")}), level of detail ${t.lod.toFixed(3)} (level ${t.level.toFixed(3)}): ${v3(t.value)}` : "the untextured coefficients, lit per vertex");
      lines.push(...vertices(part.vertices), `  mixed ${v3(part.mixed)}  × texel = ${v3(part.product)}`);
    }
    lines.push("the pixel: the parts summed, clamped");
  }
  return lines.join("\n");
}

function describeProbe(record, drawn) {
  const { probe, lights } = record;
  const [x, y] = probe.pixel;
  const lines = [`pixel (${x}, ${y})`];
  const s = probe.surface;
  if (!s) lines.push(`background ${v3(probe.color)}`);
  else {
    lines.push(`object ${s.object}, triangle ${s.triangle}, ${s.model}, ${s.back_face ? "back" : "front"} face; weights ${v3(s.weights)}`);
    lines.push(`P ${v3(s.position)}  normal ${v3(s.normal)}  uv (${s.uv.map((c) => c.toFixed(4)).join(", ")})`);
    lines.push(describeEvaluated(s.evaluated, lights));
  }
  if (record.list) {
    const { list, left_out_adds: adds } = record.list;
    const names = (ids) => ids.slice(0, 8).map((i) => lights[i] ?? "?").join(", ") + (ids.length > 8 ? `, … (${ids.length - 8} more)` : "");
    const whose = list.cluster ? `cluster (${list.cluster.join(", ")}) of the ${list.grid.join("×")} grid` : "the object's own list";
    lines.push(`lights at run time, ${whose}: visits ${list.visited.length} of ${lights.length} (${names(list.visited)})`);
    if (list.left_out.length) lines.push(`  leaves out ${list.left_out.length} without a range (${names(list.left_out)}): together at most ${list.bound.toFixed(6)} (budget ${list.budget.toFixed(6)}); the reference: they add ${adds.map((a) => a.toFixed(6)).join(", ")} here`);
  }
  for (const layer of probe.layers) {
    lines.push(`blended over it: ${layer.object}, triangle ${layer.triangle}, ${layer.back_face ? "back" : "front"} face, alpha ${layer.alpha.toFixed(4)}`);
    lines.push(describeEvaluated(layer.evaluated, lights));
    lines.push(`  ${v3(layer.shaded)} · ${layer.alpha.toFixed(4)} + ${v3(layer.over)} · ${(1 - layer.alpha).toFixed(4)} = ${v3(layer.result)}`);
  }
  lines.push(`stored (${probe.output}) ${v3(probe.stored)} = levels ${probe.levels.join(" ")}`);
  for (const [witness, pixels] of [["WebGL2", drawn?.webgl2], ["WebGPU", drawn?.webgpu]]) {
    if (!pixels) continue;
    const at = 4 * (y * probe.size[0] + x);
    const levels = [0, 1, 2].map((i) => pixels[at + i]);
    const off = Math.max(...levels.map((l, i) => Math.abs(l - probe.levels[i])));
    lines.push(`${witness}: levels ${levels.join(" ")}, ${off} level(s) from the reference`);
  }
  return lines.join("\n");
}

async function probePixel(event) {
  const image = event.currentTarget;
  const size = Number($("size").value);
  const bounds = image.getBoundingClientRect();
  const x = Math.min(size - 1, Math.floor(((event.clientX - bounds.left) / bounds.width) * size));
  const y = Math.min(size - 1, Math.floor(((event.clientY - bounds.top) / bounds.height) * size));
  await probeAt(image, size, x, y);
}

async function probeAt(image, size, x, y) {
  const response = await api("POST", "/api/probe", { ...target(size), x, y });
  const record = await response.json();
  if (!response.ok) { $("probe").textContent = record.error; return; }
  $("probe").textContent = describeProbe(record, state.drawn?.size === size ? state.drawn : null);
  drawArrows(image, size, record.probe.surface?.arrows ?? []);
  const s = record.probe.surface;
  $("probe").dataset.result = JSON.stringify({ x, y, object: s ? s.object : null, levels: record.probe.levels });
  await showModels(size, s && !$("scene").value.startsWith(PREVIEW) ? s.object_index : null);
}

// The probed object under flat, Gouraud, Phong and Blinn side by side: the run time
// against error of one object, at a glance.
async function showModels(size, object) {
  const pane = $("models");
  pane.replaceChildren();
  delete pane.dataset.result;
  if (object === null) return;
  const response = await api("POST", "/api/models", { ...target(size), object });
  const views = await response.json();
  if (!response.ok) { pane.textContent = views.error; return; }
  for (const v of views) {
    const figure = document.createElement("figure");
    const image = new Image();
    image.src = "data:image/png;base64," + v.image;
    const caption = document.createElement("figcaption");
    caption.textContent = `${v.model}: ${v.model === "phong" ? "—" : `max ${v.max_levels}, mean ${v.mean_levels.toFixed(2)} levels from phong`}` +
      (v.gpu_ms === null ? "" : `; GPU ${v.gpu_ms.toFixed(1)} ms`);
    figure.append(image, caption);
    pane.append(figure);
  }
  pane.dataset.result = JSON.stringify(views.map(({ image: _, ...v }) => v));
}
// N, V, L and R or H drawn from the probed pixel over the image clicked (an SVG in its
// figure, in the image's pixels).
const ARROW_COLOURS = { N: "#4af", V: "#4d4", L: "#fc3", R: "#f55", H: "#f55" };
function drawArrows(image, size, arrows) {
  for (const old of document.querySelectorAll("svg.arrows")) old.remove();
  const ns = "http://www.w3.org/2000/svg";
  const svg = document.createElementNS(ns, "svg");
  svg.setAttribute("class", "arrows");
  svg.setAttribute("viewBox", `0 0 ${size} ${size}`);
  svg.style.width = image.style.width || image.clientWidth + "px";
  svg.style.height = image.style.height || image.clientHeight + "px";
  for (const a of arrows) {
    if (!a.to) continue;
    const colour = ARROW_COLOURS[a.label[0]] ?? "#fff";
    const line = document.createElementNS(ns, "line");
    for (const [k, v] of [["x1", a.from[0]], ["y1", a.from[1]], ["x2", a.to[0]], ["y2", a.to[1]]]) line.setAttribute(k, v);
    line.setAttribute("stroke", colour);
    line.setAttribute("stroke-width", Math.max(1, size / 256));
    const label = document.createElementNS(ns, "text");
    label.setAttribute("x", a.to[0] + 2);
    label.setAttribute("y", a.to[1]);
    label.setAttribute("fill", colour);
    label.setAttribute("font-size", Math.max(8, size / 24));
    label.textContent = a.label;
    svg.append(line, label);
  }
  image.parentElement.append(svg);
}
for (const id of ["webgl", "reference", "webgpu"]) $(id).addEventListener("click", probePixel);

// The reference's image term by term (emissive, ambient, diffuse, specular: linear, each
// clamped), fetched once per drawing.
async function showTerm(term) {
  for (const b of document.querySelectorAll("#terms button")) b.classList.toggle("on", b.dataset.term === term);
  if (term === "all") { $("reference").src = state.referenceImage ?? ""; $("reference").dataset.term = "all"; return; }
  if (!state.terms) {
    const response = await api("POST", "/api/terms", target(Number($("size").value)));
    const body = await response.json();
    if (!response.ok) { $("verdict").textContent = body.error; return; }
    state.terms = body;
  }
  $("reference").src = "data:image/png;base64," + state.terms[term];
  $("reference").dataset.term = term;
}
for (const b of document.querySelectorAll("#terms button")) b.addEventListener("click", () => showTerm(b.dataset.term));

$("editor").addEventListener("input", edited);
$("editor").addEventListener("scroll", scrolled);
$("editor").addEventListener("mousemove", hovered);
$("save").onclick = () => save(state.version);
$("overwrite").onclick = () => save(state.conflictCurrent ?? null);
$("reload").onclick = () => open(state.path);
$("output").onchange = showOutput;
$("output2").onchange = showOutput;
const redraw = () => drawAll(++state.seq);
$("scene").onchange = refresh;
$("size").onchange = redraw;
$("provoking").onchange = redraw;

// `?file=a.phong&scene=s&size=256` opens that file and shows that scene.
(async () => {
  const query = new URLSearchParams(location.search);
  if (query.get("size")) $("size").value = query.get("size");
  if (query.get("provoking") === "ignore") $("provoking").checked = false;
  if (query.get("scene")) state.wantedScene = query.get("scene");
  const probe = (query.get("probe") ?? "").split(",").map(Number);
  if (probe.length === 2 && probe.every(Number.isInteger)) state.wantedProbe = probe;
  const files = await listFiles();
  const first = files.includes(query.get("file")) ? query.get("file") : files.find((f) => f.endsWith(".phong"));
  if (first) await open(first); else refresh();
  poll();
})();
