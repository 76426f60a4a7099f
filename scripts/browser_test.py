#!/usr/bin/env python3
"""The browser test: the built page (target/web, from `scripts/web build`) in
Debian's headless Chromium, once on WebGL2 and once on WebGPU (both on
SwiftShader, a CPU rasteriser), driven through chromedriver's WebDriver API.

For each backend it opens every topic through a link made by `gfxlab state`,
waits for the page's first frames, takes a screenshot and compares it with
`gfxlab screenshot --state` of the same link (the native renderer on Mesa's
lavapipe); clicks a ray preset and checks the picture changes to that
preset's; opens a malformed link and checks the notice is on the page
(against the native snapshot of the same notice); and compares what the
maths answers in the browser with the desktop's (`gfxlab self-check`). The
phone and tablet checks (touch, layouts, the on-screen keyboard) are in
scripts/browser_touch.py.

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
import json
import os
import re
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


# ------------------------------------------------------------ the maths' report

# Real numbers of `gfxlab self-check` agree to this relative difference: the
# browser's transcendental functions are Rust's libm, the desktop's the C
# library's, which may differ in the last bit (2.2e-16 relative); the rest
# of the arithmetic is IEEE 754 on both, so bit-identical.
RELATIVE_TOLERANCE = 1e-9


def compare_reports(desktop, browser):
    """(problems, largest relative difference of the real numbers) of two
    `gfxlab self-check` reports."""
    problems, worst = [], [0.0]

    def walk(a, b, where):
        if isinstance(a, dict) and isinstance(b, dict):
            if a.keys() != b.keys():
                problems.append(f"{where}: keys {sorted(a)} and {sorted(b)}")
                return
            for key in a:
                walk(a[key], b[key], f"{where}.{key}")
        elif isinstance(a, list) and isinstance(b, list):
            if len(a) != len(b):
                problems.append(f"{where}: {len(a)} and {len(b)} items")
                return
            for i, (x, y) in enumerate(zip(a, b)):
                walk(x, y, f"{where}[{i}]")
        elif isinstance(a, float) and isinstance(b, float):
            scale = max(abs(a), abs(b))
            relative = abs(a - b) / scale if scale > 0 else 0.0
            worst[0] = max(worst[0], relative)
            if relative > RELATIVE_TOLERANCE:
                problems.append(f"{where}: {a!r} and {b!r}")
        elif a != b or type(a) is not type(b):
            problems.append(f"{where}: {a!r} and {b!r}")

    walk(desktop, browser, "report")
    return problems, worst[0]


# ------------------------------------------------------------------ WebDriver


class Browser:
    def __init__(self, driver_port, flags):
        self.base = f"http://127.0.0.1:{driver_port}"
        self.profile = tempfile.mkdtemp(prefix="gfxlab-chromium-")
        self.downloads = os.path.join(self.profile, "downloads")
        os.makedirs(self.downloads)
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
                    "goog:chromeOptions": {
                        "binary": "/usr/bin/chromium",
                        "args": args,
                        "prefs": {
                            "download.default_directory": self.downloads,
                            "download.prompt_for_download": False,
                        },
                    },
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

    def cdp(self, command, params):
        """A Chrome DevTools Protocol command, through chromedriver."""
        return self.call(
            "POST",
            f"/session/{self.session}/goog/cdp/execute",
            {"cmd": command, "params": params},
        )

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

    def press(self, *keys):
        """Press `keys` together (WebDriver key codes: "\ue009" is Control)."""
        down = [{"type": "keyDown", "value": k} for k in keys]
        up = [{"type": "keyUp", "value": k} for k in reversed(keys)]
        actions = {"actions": [{"type": "key", "id": "keyboard", "actions": down + up}]}
        self.call("POST", f"/session/{self.session}/actions", actions)

    def elements(self, css):
        """The elements `css` selects now."""
        found = self.call(
            "POST",
            f"/session/{self.session}/elements",
            {"using": "css selector", "value": css},
        )
        return [next(iter(f.values())) for f in found]

    def element(self, css, seconds=20):
        """The first element `css` selects, once there is one on the page."""
        deadline = time.time() + seconds
        while True:
            found = self.elements(css)
            if found:
                return found[0]
            if time.time() > deadline:
                raise RuntimeError(f"nothing on the page matches {css}")
            time.sleep(0.25)

    def click_element(self, element):
        self.call("POST", f"/session/{self.session}/element/{element}/click", {})

    def upload(self, element, path):
        """Choose the file at `path` in a file input, as WebDriver does."""
        self.call("POST", f"/session/{self.session}/element/{element}/value", {"text": path})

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
    settle(browser)
    return browser.script("return document.body.dataset.backend || '';")


def frames(browser):
    """How many frames the app has drawn (0 before the first)."""
    return int(browser.script("return document.body.dataset.frames || '0';"))


def settle(browser, quiet=1.5, seconds=60):
    """Until the app has drawn a frame and then no new one for `quiet`
    seconds: egui draws only when something changes, so its last frame is
    the scene with every mesh built. Then a moment for the compositor."""
    deadline = time.time() + seconds
    last, since = frames(browser), time.time()
    while time.time() < deadline:
        time.sleep(0.25)
        now = frames(browser)
        if now != last:
            last, since = now, time.time()
        elif now > 0 and time.time() - since >= quiet:
            break
    time.sleep(0.5)


# ----------------------------------------------------------------------- main


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    """The page's files, without a line per request."""

    def log_message(self, *_):
        pass


def main():
    import browser_touch  # noqa: PLC0415 (it imports this module's helpers)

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
        opened_path = os.path.join(args.out, "native-opened.png")
        gfxlab(
            "screenshot", "--topic", "viewer", "--open", OPENED_MESH,
            "--size", f"{SIZE[0]}x{SIZE[1]}", "--out", opened_path,
        )
        native_opened = read_png(open(opened_path, "rb").read())
        open_from = gfxlab("state", "--topic", "viewer", "--asset", "grid")
        desktop_report = json.loads(gfxlab("self-check"))
        self_checked = False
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
                    if topic == "ray" and not self_checked:
                        self_checked = True
                        in_browser = json.loads(browser.script("return window.gfxlab_self_check();"))
                        problems, worst = compare_reports(desktop_report, in_browser)
                        check(
                            not problems,
                            "the maths gives the same answers in the browser as on the desktop "
                            f"(gfxlab self-check; largest relative difference {worst:.1e})"
                            + "".join(f"\n      {p}" for p in problems[:10]),
                        )
                    d = difference(read_png(shot), native[topic])
                    check(
                        d <= MAX_DIFFERENT,
                        f"{backend} ({used}): {topic} link matches the native frame "
                        f"({d:.2%} of pixels differ)",
                    )
                    if topic == "sphere":
                        check_download(browser, check, backend)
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
                        # The address follows the scene: after the click it
                        # is a link to the frame on screen.
                        address = browser.script("return location.hash;").lstrip("#")
                        check(
                            bool(address) and address != fragment,
                            f"{backend}: the address changed with the scene ({address[:40]}…)",
                        )
                        if address and address != fragment:
                            path = os.path.join(args.out, f"native-{backend}-address.png")
                            gfxlab(
                                "screenshot", "--state", address,
                                "--size", f"{SIZE[0]}x{SIZE[1]}", "--out", path,
                            )
                            d = difference(read_png(open(path, "rb").read()), clicked)
                            check(
                                d <= MAX_DIFFERENT,
                                f"{backend}: the address is a link to the frame on screen "
                                f"({d:.2%} of pixels differ)",
                            )
                        # The embedding API: setState shows a link's scene,
                        # the frame `gfxlab screenshot --state` draws of it.
                        browser.script(f"window.gfxlab.setState({json.dumps(fragment)});")
                        settle(browser)
                        shot = browser.screenshot()
                        open(os.path.join(args.out, f"{backend}-set-state.png"), "wb").write(shot)
                        d = difference(read_png(shot), native[topic])
                        got = scene_of(browser.script("return window.gfxlab.getState();"))
                        check(
                            d <= MAX_DIFFERENT and got == scene_of(fragment),
                            f"{backend}: setState shows the link's scene ({d:.2%} of pixels differ "
                            "from the native frame) and getState gives its scene back",
                        )
                        check_figures(browser, check, backend)
                finally:
                    browser.close()
            # File > Open from the viewer on a mesh whose panel is as wide as
            # the opened one's (egui's side panel widens to its content and
            # keeps that width, so the page's history shows in the frame).
            browser = Browser(driver_port, flags)
            try:
                browser.open(f"http://127.0.0.1:{page_port}/index.html#{open_from}")
                wait_for_app(browser)
                check_open_dialog(browser, check, backend, args.out, native_opened)
            finally:
                browser.close()
            browser = Browser(driver_port, flags)
            try:
                # Nothing saved and no link read: the defaults, in the
                # browser's colour scheme; the notice was recorded dark.
                browser.cdp(
                    "Emulation.setEmulatedMedia",
                    {"features": [{"name": "prefers-color-scheme", "value": "dark"}]},
                )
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
            browser_touch.check_phone(
                driver_port, flags, page_port, links["ray"], check, backend, args.out
            )
            browser_touch.check_tablet(
                driver_port, flags, page_port, links["ray"], check, backend, args.out
            )
            check_offline(driver_port, flags, web, links["ray"], check, backend)
            check_embedded(driver_port, flags, page_port, check, backend)
            if backend == "webgl2":
                check_printed_sheet(driver_port, flags, gfxlab, args.out, check)
            # A first visit (no link, nothing saved) takes the browser's
            # colour scheme: the topic list's background is light or dark.
            if backend == "webgl2":
                for scheme in ("light", "dark"):
                    browser = Browser(driver_port, flags)
                    try:
                        browser.cdp(
                            "Emulation.setEmulatedMedia",
                            {"features": [{"name": "prefers-color-scheme", "value": scheme}]},
                        )
                        browser.open(f"http://127.0.0.1:{page_port}/index.html")
                        wait_for_app(browser)
                        _, height, rows = read_png(browser.screenshot())
                        panel = rows[height - 20][4 * 40 : 4 * 40 + 3]
                        level = sum(panel) / 3
                        check(
                            (level > 160) if scheme == "light" else (level < 90),
                            f"{backend}: a first visit with prefers-color-scheme {scheme} "
                            f"starts {scheme} (the topic list's grey {level:.0f})",
                        )
                    finally:
                        browser.close()
    finally:
        driver.terminate()
        server.shutdown()
    print(f"browser test: {len(failures)} failed; frames in {args.out}")
    return 1 if failures else 0


def check_printed_sheet(driver_port, flags, gfxlab, out, check):
    """`gfxlab practice --format html` printed to PDF as a browser prints
    it (CDP Page.printToPDF, A4): three questions and their worked answers
    from a page of their own come to at least two pages, and the figures of
    the questions' scenes are on the sheet."""
    sheet = os.path.join(out, "practice-sheet.html")
    gfxlab(
        "practice", "--topic", "ray", "--seed", "3", "--count", "3",
        "--format", "html", "--out", sheet,
    )
    browser = Browser(driver_port, flags)
    try:
        browser.open("file://" + sheet)
        figures = browser.script("return document.querySelectorAll('figure svg').length;")
        answers_break = browser.script(
            "return getComputedStyle(document.querySelector('.answers')).breakBefore;"
        )
        pdf = base64.b64decode(
            browser.cdp(
                "Page.printToPDF",
                {"paperWidth": 8.27, "paperHeight": 11.69, "printBackground": True},
            )["data"]
        )
        open(os.path.join(out, "practice-sheet.pdf"), "wb").write(pdf)
        pages = pdf_pages(pdf)
        check(
            pages >= 2 and figures == 3 and answers_break == "page",
            f"the practice sheet prints to {pages} A4 pages (at least 2), with {figures} figures "
            f"of the 3 questions' scenes and the worked answers from a new page "
            f"(break-before: {answers_break})",
        )
    finally:
        browser.close()


def pdf_pages(pdf):
    """The page count of a PDF as Chromium writes it: the /Count of its page
    tree's root (the largest /Count, the root counting every page)."""
    counts = [int(n) for n in re.findall(rb"/Type\s*/Pages\b[^>]*?/Count\s+(\d+)", pdf)]
    counts += [int(n) for n in re.findall(rb"/Count\s+(\d+)[^>]*?/Type\s*/Pages\b", pdf)]
    return max(counts, default=0)


# ------------------------------------------------------- phones and tablets


def check_offline(driver_port, flags, web, ray, check, backend):
    """After one visit the page starts with no server at all: its service
    worker's cache."""
    port = free_port()
    handler = functools.partial(QuietHandler, directory=web)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    browser = Browser(driver_port, flags)
    try:
        url = f"http://127.0.0.1:{port}/index.html#{ray}"
        browser.open(url)
        wait_for_app(browser)
        deadline = time.time() + 60
        while time.time() < deadline and not browser.script(
            "return !!(navigator.serviceWorker && navigator.serviceWorker.controller);"
        ):
            # The worker takes over once it has cached the page's files.
            time.sleep(0.5)
        server.shutdown()
        server.server_close()
        browser.cdp("Network.enable", {})
        browser.cdp(
            "Network.emulateNetworkConditions",
            {"offline": True, "latency": 0, "downloadThroughput": -1, "uploadThroughput": -1},
        )
        browser.open(url)
        try:
            wait_for_app(browser)
            started = frames(browser) > 0
        except RuntimeError as problem:
            started = False
            print(f"      {problem}")
        check(started, f"{backend}: with the server gone and the network off, the page starts again")
    finally:
        browser.close()


def check_embedded(driver_port, flags, page_port, check, backend):
    """web/embed-example.html: a course page with gfxlab in an <iframe>,
    asking it through postMessage what is on screen, and setting a scene."""
    browser = Browser(driver_port, flags)
    try:
        browser.open(f"http://127.0.0.1:{page_port}/embed-example.html")
        deadline = time.time() + 90
        while time.time() < deadline and not browser.script(
            "const f = document.getElementById('gfxlab').contentWindow;"
            "return !!(f.document.body && f.document.body.dataset.frames);"
        ):
            time.sleep(0.5)
        time.sleep(2)
        browser.click_element(browser.element("#state"))
        time.sleep(1)
        answer = browser.script("return document.getElementById('out').textContent;")
        inside = browser.script(
            "return document.getElementById('gfxlab').contentWindow.gfxlab.getState();"
        )
        check(
            answer.strip('"\n ') == inside and inside.startswith("v1/ray/"),
            f"{backend}: a course page asks the embedded app what is on screen by postMessage "
            f"({answer[:30]}…)",
        )
        browser.script(
            "document.getElementById('gfxlab').contentWindow.postMessage("
            "{gfxlab: {id: 99, method: 'setState', args: ['v7/ray/e30']}}, '*');"
        )
        time.sleep(1)
        refused = browser.script(
            "return document.getElementById('gfxlab').contentWindow.gfxlab.getState();"
        )
        check(refused == inside, f"{backend}: a link it cannot read changes nothing")
    finally:
        browser.close()




def check_open_dialog(browser, check, backend, out, native_opened):
    """File → Open (Ctrl+O) shows the page's file card; the file chosen in
    it opens in the viewer; Cancel closes the card and a new one opens."""
    before = read_png(browser.screenshot())
    browser.press("\ue009", "o")
    browser.upload(browser.element("#rfd-input"), OPENED_MESH)
    browser.click_element(browser.element("#rfd-card .rfd-button"))
    settle(browser)
    shot = browser.screenshot()
    open(os.path.join(out, f"{backend}-opened.png"), "wb").write(shot)
    shot = read_png(shot)
    d = difference(shot, native_opened)
    check(
        difference(shot, before) > 0.01 and d <= MAX_DIFFERENT,
        f"{backend}: a mesh chosen with File > Open opens ({d:.2%} differ from the native frame)",
    )
    browser.press("\ue009", "o")
    browser.element("#rfd-card .rfd-button")
    ok, cancel = browser.elements("#rfd-card .rfd-button")
    browser.click_element(cancel)
    settle(browser)
    # The bug this guards against (the app never noticed a Cancel, so File >
    # Open stayed dead) leaves every press unanswered. A single press can
    # also be lost when the software-rendered page is slow to give the
    # canvas its focus back, as a user would press again: up to three.
    reopened = 0
    for press in range(1, 4):
        browser.press("\ue009", "o")
        try:
            browser.element("#rfd-input", seconds=8)
            reopened = press
            break
        except RuntimeError:
            settle(browser)
    check(
        reopened > 0,
        f"{backend}: after Cancel, File > Open opens its card again"
        + (f" (at press {reopened})" if reopened > 1 else ""),
    )


def check_download(browser, check, backend):
    """Export mesh… saves the sphere as a download: a whole GLB file."""
    browser.click(*EXPORT_BUTTON)
    browser.click_element(browser.element("#rfd-output"))
    path = os.path.join(browser.downloads, EXPORTED_NAME)
    deadline = time.time() + 30
    while not os.path.isfile(path) and time.time() < deadline:
        time.sleep(0.25)
    data = open(path, "rb").read() if os.path.isfile(path) else b""
    whole = (
        len(data) >= 12
        and data[:4] == b"glTF"
        and int.from_bytes(data[8:12], "little") == len(data)
    )
    check(whole, f"{backend}: Export mesh downloads {EXPORTED_NAME} ({len(data)} bytes, a whole GLB)")


def scene_of(fragment):
    """The ray topic's scene in a link (`v1/ray/<base64 JSON>`): its query,
    solver and precision, without the camera (which frames the view it
    is shown in until it is moved)."""
    payload = fragment.split("/", 2)[2]
    state = json.loads(base64.urlsafe_b64decode(payload + "=" * (-len(payload) % 4)))
    ray = state.get("ray", {})
    return {key: ray.get(key) for key in ("query", "solver", "precision", "layout")}


def download(browser, name, seconds=30):
    """The bytes of the download `name` once it is whole (empty if none came)."""
    path = os.path.join(browser.downloads, name)
    deadline = time.time() + seconds
    while time.time() < deadline:
        if os.path.isfile(path) and not os.path.exists(path + ".crdownload"):
            return open(path, "rb").read()
        time.sleep(0.25)
    return b""


def check_figures(browser, check, backend):
    """File > Export figure (Ctrl+Shift+E) in the browser: the view as a
    PNG download, read back from the page's frame, as large as the view; the
    cross-section as an SVG download with its labels as text."""
    centre = (SIZE[0] // 2, SIZE[1] // 2)
    view = browser.script("return window.gfxlab.layout().view;")
    browser.press("\ue009", "\ue008", "e")
    settle(browser, quiet=0.5)
    browser.click(centre[0] + VIEW_PNG[0], centre[1] + VIEW_PNG[1])
    browser.click_element(browser.element("#rfd-output"))
    data = download(browser, "ray-view.png")
    size = read_png(data)[:2] if data[:8] == b"\x89PNG\r\n\x1a\n" else (0, 0)
    check(
        size == (round(view["w"]), round(view["h"])),
        f"{backend}: Export figure saves the view as a PNG download ({size[0]}x{size[1]} "
        f"pixels, the view {view['w']}x{view['h']})",
    )
    settle(browser, quiet=0.5)
    browser.press("\ue009", "\ue008", "e")
    settle(browser, quiet=0.5)
    browser.click(centre[0] + SECTION_SVG[0], centre[1] + SECTION_SVG[1])
    browser.click_element(browser.element("#rfd-output"))
    svg = download(browser, "ray-section.svg").decode("utf-8", "replace")
    check(
        "<svg" in svg[:400] and "t1 = 3" in svg,
        f"{backend}: Export figure saves the cross-section as SVG with its labels as text "
        f"({len(svg)} characters)",
    )


# The Export figure window's "The view (PNG)" and cross-section (SVG)
# buttons from the window's centre, where it opens (see
# target/browser-test/webgl2-ray.png's frame with the window open).
VIEW_PNG = (-112, 15)
SECTION_SVG = (-10, 38)

# What File > Open opens in the browser test, and the file the sphere
# topic's export downloads for its scene.
OPENED_MESH = os.path.join(ROOT, "tests/data/quad_pyramid.obj")
EXPORTED_NAME = "sphere-icosahedron-3.glb"

# The sphere topic's "Export mesh…" button in a 1100×700 frame, below the
# "Walkthrough of part (b)" button at the top of the controls panel (see
# target/browser-test/native-sphere.png when the panel changes).
EXPORT_BUTTON = (836, 289)

# Where the ray topic's "The ray misses the sphere" preset is in a 1100×700
# frame (the panels are laid out by egui the same way on both renderers;
# see target/browser-test/native-ray.png when the panel changes).
MISS_BUTTON = (883, 233)

if __name__ == "__main__":
    sys.exit(main())
