#!/usr/bin/env python3
"""The browser test: the built page (target/web, from `scripts/web build`) in
Debian's headless Chromium, once on WebGL2 and once on WebGPU (both on
SwiftShader, a CPU rasteriser), driven through chromedriver's WebDriver API.

For each backend it opens every topic through a link made by `gfxlab state`,
waits for the page's first frames, takes a screenshot and compares it with
`gfxlab screenshot --state` of the same link (the native renderer on Mesa's
lavapipe); clicks a ray preset and checks the picture changes to that
preset's; and opens a malformed link and checks the notice is on the page
(against the native snapshot of the same notice).

Why a tolerance and which: the two frames come from different rasterisers
(SwiftShader in Chromium, lavapipe natively), which differ in anti-aliased
edges, in the last bit of blended colours and in where a one-pixel line lands.
A frame passes when at most MAX_DIFFERENT of its pixels differ by more than
CHANNEL_TOLERANCE in some channel: the panels' text and layout are the same
pixels on both, so a wrong scene, a missing panel or a blank viewport
changes far more than that.

Usage: scripts/browser_test.py [--gfxlab PATH] [--out DIR]
Exit code 0 when every check passes, 1 otherwise.
"""

import argparse
import base64
import functools
import http.server
import io
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SIZE = (1100, 700)
CHANNEL_TOLERANCE = 24
MAX_DIFFERENT = 0.04

BACKENDS = {
    # ANGLE on SwiftShader; WebGPU left off, so wgpu takes its GL backend.
    "webgl2": ["--enable-unsafe-swiftshader", "--use-angle=swiftshader"],
    # WebGPU on SwiftShader's Vulkan (wgpu prefers WebGPU where the browser
    # has it). With ANGLE on SwiftShader's GL instead, the page gets a WebGPU
    # adapter but headless screenshots show the canvas blank (seen here with
    # a plain WebGPU clear too), so compositing goes through Vulkan as well.
    "webgpu": [
        "--enable-unsafe-swiftshader",
        "--enable-unsafe-webgpu",
        "--use-angle=vulkan",
        "--use-vulkan=swiftshader",
        "--enable-features=Vulkan",
    ],
}

SCENES = {
    "viewer": ["--topic", "viewer", "--asset", "torus"],
    "ray": ["--topic", "ray", "--preset", "outside"],
    "sphere": ["--topic", "sphere", "--method", "icosahedron", "--budget", "1280"],
    "subdivision": ["--topic", "subdivision", "--asset", "patch_v5", "--levels", "2"],
}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# ---------------------------------------------------------------- PNG reading


def read_png(data):
    """(width, height, rows of RGBA bytes) of an 8-bit RGB or RGBA PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, chunks, header = 8, [], None
    while pos < len(data):
        length = int.from_bytes(data[pos : pos + 4], "big")
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = body
        elif kind == b"IDAT":
            chunks.append(body)
        elif kind == b"IEND":
            break
    width = int.from_bytes(header[0:4], "big")
    height = int.from_bytes(header[4:8], "big")
    depth, colour = header[8], header[9]
    assert depth == 8 and colour in (2, 6), f"PNG depth {depth} colour type {colour}"
    channels = 4 if colour == 6 else 3
    raw = zlib.decompress(b"".join(chunks))
    stride = width * channels
    rows, previous, i = [], bytearray(stride), 0
    for _ in range(height):
        kind = raw[i]
        line = bytearray(raw[i + 1 : i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = previous[x]
            c = previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pred) & 255
        rows.append(bytes(line) if channels == 4 else rgb_to_rgba(line))
        previous = line
    return width, height, rows


def rgb_to_rgba(line):
    out = bytearray()
    for x in range(0, len(line), 3):
        out += line[x : x + 3] + b"\xff"
    return bytes(out)


def difference(a, b):
    """The fraction of pixels of two frames that differ by more than the tolerance."""
    (wa, ha, ra), (wb, hb, rb) = a, b
    assert (wa, ha) == (wb, hb), f"sizes {wa}x{ha} and {wb}x{hb}"
    different = 0
    for row_a, row_b in zip(ra, rb):
        for x in range(0, len(row_a), 4):
            if any(abs(row_a[x + k] - row_b[x + k]) > CHANNEL_TOLERANCE for k in range(3)):
                different += 1
    return different / (wa * ha)


# ------------------------------------------------------------------ WebDriver


class Browser:
    def __init__(self, driver_port, flags):
        self.base = f"http://127.0.0.1:{driver_port}"
        self.profile = tempfile.mkdtemp(prefix="gfxlab-chromium-")
        args = [
            "--headless=new",
            "--no-sandbox",
            "--no-first-run",
            "--disable-quic",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
            f"--window-size={SIZE[0]},{SIZE[1]}",
            f"--user-data-dir={self.profile}",
        ] + flags
        caps = {
            "capabilities": {
                "alwaysMatch": {
                    "browserName": "chrome",
                    "goog:chromeOptions": {"binary": "/usr/bin/chromium", "args": args},
                }
            }
        }
        self.session = self.call("POST", "/session", caps)["sessionId"]
        # The inner size is what the page (and its screenshot) gets.
        self.call(
            "POST",
            f"/session/{self.session}/window/rect",
            {"width": SIZE[0], "height": SIZE[1]},
        )
        inner = self.script("return [window.innerWidth, window.innerHeight];")
        dx, dy = SIZE[0] - inner[0], SIZE[1] - inner[1]
        if dx or dy:
            self.call(
                "POST",
                f"/session/{self.session}/window/rect",
                {"width": SIZE[0] + dx, "height": SIZE[1] + dy},
            )

    def call(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        request = urllib.request.Request(
            self.base + path,
            data=data,
            method=method,
            headers={"Content-Type": "application/json"},
        )
        with urllib.request.urlopen(request, timeout=120) as response:
            return json.loads(response.read())["value"]

    def script(self, source):
        return self.call(
            "POST",
            f"/session/{self.session}/execute/sync",
            {"script": source, "args": []},
        )

    def open(self, url):
        self.call("POST", f"/session/{self.session}/url", {"url": url})

    def screenshot(self):
        return base64.b64decode(self.call("GET", f"/session/{self.session}/screenshot"))

    def click(self, x, y):
        actions = {
            "actions": [
                {
                    "type": "pointer",
                    "id": "mouse",
                    "parameters": {"pointerType": "mouse"},
                    "actions": [
                        {"type": "pointerMove", "x": x, "y": y, "duration": 0},
                        {"type": "pointerDown", "button": 0},
                        {"type": "pause", "duration": 50},
                        {"type": "pointerUp", "button": 0},
                    ],
                }
            ]
        }
        self.call("POST", f"/session/{self.session}/actions", actions)

    def close(self):
        try:
            self.call("DELETE", f"/session/{self.session}")
        finally:
            shutil.rmtree(self.profile, ignore_errors=True)


def wait_for_app(browser, seconds=90):
    """Until the page says the app started (its loading line is gone) and it
    has had time for its first frames; the error on the page if it failed."""
    deadline = time.time() + seconds
    while time.time() < deadline:
        state = browser.script(
            "const s = document.getElementById('gfxlab_status');"
            "return s ? s.textContent : null;"
        )
        if state is None:
            break
        if "could not" in state:
            raise RuntimeError(f"the page says: {state}")
        time.sleep(0.5)
    else:
        raise RuntimeError("the app did not start within the time allowed")
    # Meshes and the first frames (SwiftShader is slow); then one more settle.
    time.sleep(6)
    return browser.script("return document.body.dataset.backend || '';")


# ----------------------------------------------------------------------- main


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    """The page's files, without a line per request."""

    def log_message(self, *_):
        pass


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--gfxlab", default=os.path.join(ROOT, "target/debug/gfxlab"))
    parser.add_argument("--out", default=os.path.join(ROOT, "target/browser-test"))
    parser.add_argument("--backend", choices=sorted(BACKENDS), action="append")
    args = parser.parse_args()
    backends = {name: BACKENDS[name] for name in (args.backend or BACKENDS)}
    web = os.path.join(ROOT, "target/web")
    if not os.path.isfile(os.path.join(web, "index.html")):
        sys.exit("browser test: no page built; run scripts/web build first")
    os.makedirs(args.out, exist_ok=True)

    def gfxlab(*command):
        return subprocess.run(
            [args.gfxlab, *command], check=True, capture_output=True, text=True
        ).stdout.strip()

    # The page, served on loopback only by this test.
    page_port = free_port()
    handler = functools.partial(QuietHandler, directory=web)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", page_port), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    driver_port = free_port()
    driver = subprocess.Popen(
        ["/usr/bin/chromedriver", f"--port={driver_port}"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    failures = []

    def check(ok, what):
        print(("ok    " if ok else "FAIL  ") + what, flush=True)
        if not ok:
            failures.append(what)

    try:
        time.sleep(1)
        links = {topic: gfxlab("state", *scene) for topic, scene in SCENES.items()}
        native = {}
        for topic, fragment in links.items():
            path = os.path.join(args.out, f"native-{topic}.png")
            gfxlab("screenshot", "--state", fragment, "--size", f"{SIZE[0]}x{SIZE[1]}", "--out", path)
            native[topic] = read_png(open(path, "rb").read())
        miss = gfxlab("state", "--topic", "ray", "--preset", "miss")
        miss_path = os.path.join(args.out, "native-ray-miss.png")
        gfxlab("screenshot", "--state", miss, "--size", f"{SIZE[0]}x{SIZE[1]}", "--out", miss_path)
        native_miss = read_png(open(miss_path, "rb").read())
        notice = read_png(
            open(os.path.join(ROOT, "tests/snapshots/links_future_version_notice.png"), "rb").read()
        )

        for backend, flags in backends.items():
            # A fresh browser (and so empty local storage) for every page:
            # each frame must come from its link alone, as the native one does.
            for topic, fragment in links.items():
                browser = Browser(driver_port, flags)
                try:
                    browser.open(f"http://127.0.0.1:{page_port}/index.html#{fragment}")
                    used = wait_for_app(browser)
                    shot = browser.screenshot()
                    open(os.path.join(args.out, f"{backend}-{topic}.png"), "wb").write(shot)
                    d = difference(read_png(shot), native[topic])
                    check(
                        d <= MAX_DIFFERENT,
                        f"{backend} ({used}): {topic} link matches the native frame "
                        f"({d:.2%} of pixels differ)",
                    )
                    if topic == "ray":
                        check(
                            used == ("gl" if backend == "webgl2" else "browserwebgpu"),
                            f"{backend}: the page renders with the intended backend ({used})",
                        )
                        # The "The ray misses the sphere" preset in the panel.
                        browser.click(*MISS_BUTTON)
                        time.sleep(4)
                        clicked = browser.screenshot()
                        open(os.path.join(args.out, f"{backend}-ray-miss.png"), "wb").write(clicked)
                        clicked = read_png(clicked)
                        check(
                            difference(clicked, native[topic]) > 0.01,
                            f"{backend}: clicking a preset changes the picture",
                        )
                        d = difference(clicked, native_miss)
                        check(
                            d <= MAX_DIFFERENT,
                            f"{backend}: after the click it is the miss preset's frame ({d:.2%} differ)",
                        )
                finally:
                    browser.close()
            browser = Browser(driver_port, flags)
            try:
                browser.open(f"http://127.0.0.1:{page_port}/index.html#v7/ray/e30")
                wait_for_app(browser)
                shot = browser.screenshot()
                open(os.path.join(args.out, f"{backend}-bad-link.png"), "wb").write(shot)
                d = difference(read_png(shot), notice)
                check(
                    d <= MAX_DIFFERENT,
                    f"{backend}: a link from a newer gfxlab shows the notice ({d:.2%} differ)",
                )
            finally:
                browser.close()
    finally:
        driver.terminate()
        server.shutdown()
    print(f"browser test: {len(failures)} failed; frames in {args.out}")
    return 1 if failures else 0


# Where the ray topic's "Miss" preset button is in a 1100×700 frame (the
# panels are laid out by egui the same way on both renderers).
MISS_BUTTON = (883, 210)

if __name__ == "__main__":
    sys.exit(main())
