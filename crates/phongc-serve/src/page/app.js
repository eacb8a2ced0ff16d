// The authoring page: edits go to the server unsaved (POST /api/check) as the user
// types; the server answers with the diagnostics, every generated file and the scenes,
// then the CPU reference's image. Saving sends the version the file was read at, so a
// file changed elsewhere (another tab, an editor) is never overwritten silently.
"use strict";

const $ = (id) => document.getElementById(id);
const state = { path: null, version: null, text: "", dirty: false, versions: {}, outputs: [], seq: 0 };

async function api(method, url, body) {
  const response = await fetch(url, {
    method,
    headers: body === undefined ? {} : { "content-type": "application/json" },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  return response;
}

function edits() {
  return state.path && state.dirty && state.path.endsWith(".phong") ? { [state.path]: $("editor").value } : {};
}

async function listFiles() {
  const response = await api("GET", "/api/files");
  const { files } = await response.json();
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
  $("path").textContent = path;
  $("save").disabled = !(path.endsWith(".phong") || path.endsWith(".mtl"));
  $("conflict").hidden = true;
  await listFiles();
  refresh();
}

let timer = null;
function edited() {
  state.dirty = $("editor").value !== state.text;
  $("status").textContent = state.dirty ? "unsaved" : "saved";
  clearTimeout(timer);
  timer = setTimeout(refresh, 120);
}

async function refresh() {
  const seq = ++state.seq;
  const started = performance.now();
  const response = await api("POST", "/api/check", { edits: edits() });
  const body = await response.json();
  if (seq !== state.seq) return; // a newer edit is on its way
  if (!response.ok) { $("report").textContent = body.error; return; }
  $("report").textContent = body.report || "no diagnostics";
  $("report").className = body.diagnostics.some((d) => d.severity === "error") ? "errors" : "";
  state.outputs = body.outputs;
  const output = $("output");
  const chosen = output.value;
  output.replaceChildren(...body.outputs.map((o) => new Option(o.name, o.name)));
  if (body.outputs.some((o) => o.name === chosen)) output.value = chosen;
  showOutput();
  const scene = $("scene");
  const current = scene.value;
  scene.replaceChildren(...body.scenes.map((s) => new Option(s, s)));
  if (body.scenes.includes(state.wantedScene)) { scene.value = state.wantedScene; state.wantedScene = null; }
  else if (body.scenes.includes(current)) scene.value = current;
  await drawReference(seq);
  await drawWebgl(seq);
  $("status").textContent = (state.dirty ? "unsaved" : "saved") + ` · ${Math.round(performance.now() - started)} ms`;
}

function showOutput() {
  const chosen = state.outputs.find((o) => o.name === $("output").value);
  $("code").textContent = chosen ? chosen.text : "";
}

async function drawReference(seq) {
  const scene = $("scene").value;
  const image = $("reference");
  if (!scene) { image.removeAttribute("src"); return; }
  const size = Number($("size").value);
  const response = await api("POST", "/api/reference", { edits: edits(), scene, width: size, height: size });
  if (seq !== state.seq || !response.ok) return;
  const blob = await response.blob();
  if (image.src) URL.revokeObjectURL(image.src);
  image.src = URL.createObjectURL(blob);
  image.style.width = image.style.height = size + "px";
}

// The scene in WebGL2, then its pixels judged against the CPU reference by the server.
async function drawWebgl(seq) {
  const scene = $("scene").value;
  const verdict = $("verdict");
  if (!scene) { verdict.textContent = ""; return; }
  const size = Number($("size").value);
  const request = { edits: edits(), scene, width: size, height: size };
  const response = await api("POST", "/api/draw", request);
  const list = await response.json();
  if (seq !== state.seq) return;
  if (!response.ok) { verdict.textContent = list.error; return; }
  let pixels;
  try {
    pixels = drawScene($("webgl"), list, { honourProvokingVertex: $("provoking").checked });
  } catch (e) {
    verdict.className = "fails";
    verdict.textContent = "WebGL2: " + e.message;
    verdict.dataset.result = JSON.stringify({ scene, error: e.message });
    return;
  }
  $("webgl").style.width = $("webgl").style.height = size + "px";
  const judged = await api("POST", "/api/compare", { ...request, pixels: toBase64(pixels) });
  const agreement = await judged.json();
  if (seq !== state.seq) return;
  if (!judged.ok) { verdict.textContent = agreement.error; return; }
  $("heatmap").src = "data:image/png;base64," + agreement.heatmap;
  $("heatmap").style.width = $("heatmap").style.height = size + "px";
  const passes = agreement.failures.length === 0;
  verdict.className = passes ? "" : "fails";
  verdict.textContent = `WebGL2 vs CPU reference: ${agreement.compared} of ${agreement.covered} covered pixels compared, ` +
    `worst ${agreement.max_levels} level(s), ${(100 * agreement.share_over_one).toFixed(3)}% over 1 level: ` +
    (passes ? "within" : "OUTSIDE") + ` the bound (${agreement.bound})` + (passes ? "" : ": " + agreement.failures.join("; "));
  const { heatmap, ...result } = agreement;
  verdict.dataset.result = JSON.stringify({ scene, ...result });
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

$("editor").addEventListener("input", edited);
$("save").onclick = () => save(state.version);
$("overwrite").onclick = () => save(state.conflictCurrent ?? null);
$("reload").onclick = () => open(state.path);
$("output").onchange = showOutput;
const redraw = async () => { const seq = ++state.seq; await drawReference(seq); await drawWebgl(seq); };
$("scene").onchange = redraw;
$("size").onchange = redraw;
$("provoking").onchange = redraw;

// `?file=a.phong&scene=s&size=256` opens that file and shows that scene.
(async () => {
  const query = new URLSearchParams(location.search);
  if (query.get("size")) $("size").value = query.get("size");
  if (query.get("provoking") === "ignore") $("provoking").checked = false;
  if (query.get("scene")) state.wantedScene = query.get("scene");
  const files = await listFiles();
  const first = files.includes(query.get("file")) ? query.get("file") : files.find((f) => f.endsWith(".phong"));
  if (first) await open(first); else refresh();
  poll();
})();
