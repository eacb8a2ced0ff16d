#!/usr/bin/env python3
"""The authoring server under edits: what one edit costs the server (the requests the
page sends for it: check, the draw list, then one request that renders the CPU
reference and judges the page's two 256x256 images against it), median over EDITS
edits, and the server's memory (VmRSS) before and after them.

Usage: tests/bench/serve.py [EDITS]   (needs a release build: cargo build --release)
Each edit changes one colour of shaders/examples/blinn.phong (unsaved, as the page
sends it) in a copy of shaders/examples served by `phongc serve`.
"""
import base64, json, os, shutil, statistics, subprocess, sys, tempfile, time, urllib.request

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
phongc = os.environ.get("PHONGC", os.path.join(root, "target/release/phongc"))
edits = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
if not os.access(phongc, os.X_OK):
    sys.exit(f"no {phongc}: run cargo build --release first")

work = tempfile.mkdtemp()
served = os.path.join(work, "examples")
shutil.copytree(os.path.join(root, "shaders/examples"), served)
server = subprocess.Popen([phongc, "serve", served, "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
# The page's address carries the run's secret, which the API wants as a header.
url, token = server.stdout.readline().strip().split("?token=")


def post(path, body):
    headers = {"content-type": "application/json", "x-phongc-token": token}
    request = urllib.request.Request(url + path.lstrip("/"), data=json.dumps(body).encode(), headers=headers)
    with urllib.request.urlopen(request) as response:
        return response.read()


def rss_mib():
    with open(f"/proc/{server.pid}/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024


text = open(os.path.join(served, "blinn.phong")).read()
size = 256
phases = {"check": [], "draw": [], "compare": [], "total": []}
try:
    post("/api/check", {})
    before = rss_mib()
    growth = []
    for i in range(edits):
        # A colour of the scene's light, changed at each edit (the page's control does this).
        edited = text.replace("color = rgb(1, 1, 1)", "color = rgb(1, %.3f, 1)" % (0.5 + (i % 100) / 200))
        assert edited != text
        body = {"edits": {"blinn.phong": edited}, "scene": "blinn_demo"}
        start = time.perf_counter()
        post("/api/check", body)
        t1 = time.perf_counter()
        post("/api/draw", {**body, "width": size, "height": size})
        t2 = time.perf_counter()
        pixels = base64.b64encode(bytes(size * size * 4)).decode()
        post("/api/compare", {**body, "width": size, "height": size, "images": {"webgl2": pixels, "webgpu": pixels}})
        t3 = time.perf_counter()
        for name, seconds in zip(phases, (t1 - start, t2 - t1, t3 - t2, t3 - start)):
            phases[name].append(seconds * 1e3)
        if (i + 1) % (edits // 4 or 1) == 0:
            growth.append((i + 1, rss_mib()))
    after = rss_mib()
finally:
    server.terminate()
    shutil.rmtree(work)

print(f"{edits} edits of shaders/examples/blinn.phong, {size}x{size}, phongc serve (release) on this machine")
for name, values in phases.items():
    values.sort()
    print(f"  {name:<9} median {statistics.median(values):7.1f} ms   p90 {values[int(0.9 * len(values))]:7.1f} ms")
print(f"  memory (VmRSS) after the first check {before:.1f} MiB, after {edits} edits {after:.1f} MiB")
print("  memory along the way: " + ", ".join(f"{n} edits {m:.1f} MiB" for n, m in growth))
