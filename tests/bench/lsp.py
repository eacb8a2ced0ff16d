#!/usr/bin/env python3
"""`phongc lsp` on a large library: the time from a keystroke (a didChange of one file
of a workspace holding a 10,000-shader library) to the diagnostics the server publishes,
median over EDITS edits; and the time to answer a hover and a completion then.

Usage: tests/bench/lsp.py [SHADERS] [EDITS]   (needs a release build: cargo build --release)
"""
import json, os, statistics, subprocess, sys, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
phongc = os.environ.get("PHONGC", os.path.join(root, "target/release/phongc"))
shaders = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
edits = int(sys.argv[2]) if len(sys.argv) > 2 else 20
if not os.access(phongc, os.X_OK):
    sys.exit(f"no {phongc}: run cargo build --release first")

work = tempfile.mkdtemp()
materials = ["ruby", "gold", "jade", "pearl", "emerald", "chrome", "brass", "bronze", "copper", "silver"]
models = ["phong", "gouraud", "blinn", "flat"]
with open(os.path.join(work, "library.phong"), "w") as f:
    for i in range(shaders):
        f.write(f"material m{i} : {materials[i % 10]} {{ shininess = {8 + i % 97} }}\n")
        f.write(f"shader s{i} {{ material = m{i}; model = {models[(i // 10) % 4]}; lights = [directional, point] }}\n")
edited = os.path.join(work, "edited.phong")
text = "scene s {\n camera { eye = (0, 0, 3); target = (0, 0, 0); fov = 45 }\n light sun { direction = (-1, -1, -1) }\n object o { mesh = sphere(16, 8); material = m5; model = phong }\n}\n"
with open(edited, "w") as f:
    f.write(text)

server = subprocess.Popen([phongc, "lsp"], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
ids = iter(range(1, 1 << 30))


def send(message):
    body = json.dumps(message).encode()
    server.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
    server.stdin.flush()


def receive():
    length = None
    while True:
        line = server.stdout.readline()
        if line in (b"\r\n", b"\n"):
            break
        if line.lower().startswith(b"content-length:"):
            length = int(line.split(b":")[1])
    return json.loads(server.stdout.read(length))


def request(method, params):
    i = next(ids)
    send({"jsonrpc": "2.0", "id": i, "method": method, "params": params})
    while True:
        m = receive()
        if m.get("id") == i:
            return m


def published(uri):
    while True:
        m = receive()
        if m.get("method") == "textDocument/publishDiagnostics" and m["params"]["uri"] == uri:
            return m["params"]["diagnostics"]


uri = "file://" + edited
request("initialize", {"processId": None, "rootUri": "file://" + work, "capabilities": {}})
send({"jsonrpc": "2.0", "method": "initialized", "params": {}})
start = time.perf_counter()
send({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": {"uri": uri, "languageId": "phong", "version": 1, "text": text}}})
published(uri)
opened = time.perf_counter() - start
latencies, hovers, completions = [], [], []
for k in range(edits):
    typed = text.replace("material = m5", "material = m%d" % (k + 1)) if k % 2 == 0 else text.replace("model = phong", "model = phon")
    start = time.perf_counter()
    send({"jsonrpc": "2.0", "method": "textDocument/didChange", "params": {"textDocument": {"uri": uri, "version": k + 2}, "contentChanges": [{"text": typed}]}})
    diagnostics = published(uri)
    latencies.append((time.perf_counter() - start) * 1e3)
    assert (len(diagnostics) > 0) == (k % 2 == 1), diagnostics
    start = time.perf_counter()
    request("textDocument/hover", {"textDocument": {"uri": uri}, "position": {"line": 3, "character": 48}})
    hovers.append((time.perf_counter() - start) * 1e3)
    start = time.perf_counter()
    request("textDocument/completion", {"textDocument": {"uri": uri}, "position": {"line": 3, "character": 48}})
    completions.append((time.perf_counter() - start) * 1e3)
request("shutdown", None)
send({"jsonrpc": "2.0", "method": "exit"})
server.wait()
print(f"phongc lsp, a workspace of {shaders} shaders and materials, release build, this machine")
print(f"  open to first diagnostics       {opened * 1e3:8.1f} ms")
print(f"  keystroke to diagnostics median {statistics.median(latencies):8.1f} ms  (max {max(latencies):.1f}, {edits} edits)")
print(f"  hover after it, median          {statistics.median(hovers):8.1f} ms")
print(f"  completion after it, median     {statistics.median(completions):8.1f} ms")
