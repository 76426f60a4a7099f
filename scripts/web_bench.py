#!/usr/bin/env python3
"""The browser build's benchmark (`scripts/web bench`): the page that
`scripts/web build` made, in headless Chromium on WebGL2 (SwiftShader, a CPU
rasteriser), driven as the browser test drives it (scripts/browser_test.py).

Prints one table (measure, ours, baseline, ratio, target, pass/fail):

- the .wasm gzipped, against the 4 MB target;
- page load to the first frame (the app marks it on the page:
  `data-first-frame-ms`, milliseconds since navigation began), the median
  of fresh browsers; baseline: the same pages' DOMContentLoaded (the HTML
  and the JS glue, before the .wasm is compiled);
- frames per second while the ray's eye E is dragged back and forth in the
  cross-section, so that the quadratic, both views and the ray-traced eye
  view (320×240) change every frame; baseline: the same moves over an empty
  part of the page, where only egui's panels are redrawn (the browser's
  floor); and the app's own work per frame (the UI pass the page reports
  as `data-ui-ms`: layout, the maths, the eye view, the scene), which is
  what the app, not the browser's software rasteriser, costs;
- the same drag with the CPU throttled 4× (a phone-class processor): the
  95th percentile of the app's work over the last 120 frames, as the page's
  `window.gfxlab.frameStats()` gives it, against the unthrottled one;
- the longest frame while a level-8 icosphere (1,310,720 triangles) and the
  comparison of every method at that budget are built and first drawn, and
  how many frames the page drew meanwhile; baseline: the time from the link
  to the last of those frames.

Usage: scripts/web_bench.py [--gfxlab PATH] [--loads N]
Exit code 1 when a target is missed.
"""

import argparse
import functools
import gzip
import http.server
import os
import statistics
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser_test as bt  # noqa: E402

TARGET_GZIP_BYTES = 4_000_000
TARGET_LOAD_MS = 3000
TARGET_FPS = 30
# A phone: the CPU throttled this many times (CDP's setCPUThrottlingRate),
# and the 95th percentile of the app's work per frame it must keep to.
THROTTLE = 4
TARGET_THROTTLED_P95_MS = 16
# How long the throttled drag lasts: well over 120 frames at its frame rate.
THROTTLED_SECONDS = 30.0
# Where the ray topic's eye E is in the cross-section of its default scene
# (1100×700), how far the drag moves it, and an empty part of the topic list.
EYE = (443, 280)
DRAG = 40
PANELS_ONLY = (80, 400)


def drag(browser, start, dx, seconds):
    """Press at `start` and move back and forth by `dx` pixels, one move per
    animation frame, for `seconds`, then release: the page's own events
    (what eframe listens to), so WebDriver's round trips do not pace it.
    The page's frames per second meanwhile and the median UI pass (ms)."""
    script = """
    const [x0, y0, dx, seconds] = arguments;
    const canvas = document.getElementById('gfxlab_canvas');
    const send = (type, x, buttons) => canvas.dispatchEvent(type === 'mousemove'
        ? new MouseEvent(type, {clientX: x, clientY: y0, buttons, bubbles: true})
        : new PointerEvent(type, {clientX: x, clientY: y0, button: 0, buttons,
            bubbles: true, pointerId: 1, pointerType: 'mouse', isPrimary: true}));
    window.benchUi = [];
    window.benchResult = null;
    const watch = new MutationObserver(
        () => window.benchUi.push(+document.body.dataset.uiMs));
    watch.observe(document.body, {attributes: true, attributeFilter: ['data-ui-ms']});
    const f0 = +document.body.dataset.frames, t0 = performance.now();
    send('mousemove', x0, 0);
    send('pointerdown', x0, 1);
    let i = 0;
    const step = () => {
        i += 1;
        const phase = (i % 40) / 20;
        send('mousemove', x0 + dx * (phase <= 1 ? phase : 2 - phase), 1);
        if (performance.now() - t0 < seconds * 1000) {
            requestAnimationFrame(step);
        } else {
            send('pointerup', x0, 0);
            watch.disconnect();
            window.benchResult = [+document.body.dataset.frames - f0,
                                  (performance.now() - t0) / 1000];
        }
    };
    requestAnimationFrame(step);
    """
    browser.call(
        "POST",
        f"/session/{browser.session}/execute/sync",
        {"script": script, "args": [start[0], start[1], dx, seconds]},
    )
    while browser.script("return window.benchResult;") is None:
        time.sleep(0.25)
    frames, elapsed = browser.script("return window.benchResult;")
    ui = browser.script("return window.benchUi;") or [0]
    return frames / elapsed, statistics.median(ui)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--gfxlab", default=os.path.join(bt.ROOT, "target/debug/gfxlab"))
    parser.add_argument("--loads", type=int, default=5)
    args = parser.parse_args()
    web = os.path.join(bt.ROOT, "target/web")
    wasm = os.path.join(web, "gfxlab_bg.wasm")
    if not os.path.isfile(wasm):
        sys.exit("web bench: no page built; run scripts/web build first")

    def gfxlab(*command):
        return subprocess.run(
            [args.gfxlab, *command], check=True, capture_output=True, text=True
        ).stdout.strip()

    port = bt.free_port()
    handler = functools.partial(bt.QuietHandler, directory=web)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    driver_port = bt.free_port()
    driver = subprocess.Popen(
        ["/usr/bin/chromedriver", f"--port={driver_port}"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    flags = bt.BACKENDS["webgl2"]
    rows = []
    try:
        time.sleep(1)
        page = f"http://127.0.0.1:{port}/index.html"
        raw = open(wasm, "rb").read()
        gz = len(gzip.compress(raw, 9))
        rows.append(
            ("wasm gzipped", f"{gz / 1e6:.2f} MB", f"{len(raw) / 1e6:.2f} MB raw",
             f"{len(raw) / gz:.1f}× smaller", "≤ 4 MB", gz <= TARGET_GZIP_BYTES)
        )

        ray = gfxlab("state", "--topic", "ray", "--preset", "outside")
        loads, dom = [], []
        for _ in range(args.loads):
            browser = bt.Browser(driver_port, flags)
            try:
                browser.open(f"{page}#{ray}")
                bt.wait_for_app(browser)
                loads.append(float(browser.script("return document.body.dataset.firstFrameMs;")))
                dom.append(browser.script(
                    "const n = performance.getEntriesByType('navigation')[0];"
                    "return n.domContentLoadedEventEnd;"
                ))
            finally:
                browser.close()
        load, base = statistics.median(loads), statistics.median(dom)
        rows.append(
            (f"page load to first frame (median of {len(loads)})", f"{load:.0f} ms",
             f"DOMContentLoaded {base:.0f} ms", f"{load / base:.1f}×",
             f"≤ {TARGET_LOAD_MS} ms", load <= TARGET_LOAD_MS)
        )

        browser = bt.Browser(driver_port, flags)
        try:
            browser.open(f"{page}#{ray}")
            bt.wait_for_app(browser)
            drag(browser, EYE, DRAG, 1.0)  # warm-up
            bt.settle(browser)
            fps, ui = drag(browser, EYE, DRAG, 5.0)
            # The embedding API's own figure: the app's work in the last 120 frames.
            p95 = browser.script("return window.gfxlab.frameStats();")["p95_ms"]
            bt.settle(browser)
            # A phone-class processor: the same drag with the CPU four
            # times slower, one drag long enough for 120 frames of it (the
            # frame that lets go, which draws the whole eye view, is one).
            browser.cdp("Emulation.setCPUThrottlingRate", {"rate": THROTTLE})
            drag(browser, EYE, DRAG, THROTTLED_SECONDS)
            throttled = browser.script("return window.gfxlab.frameStats();")["p95_ms"]
            browser.cdp("Emulation.setCPUThrottlingRate", {"rate": 1})
            bt.settle(browser)
            # The same moves over the empty part of the topic list: only
            # egui's panels change, nothing is traced or drawn in 3D.
            floor, floor_ui = drag(browser, PANELS_ONLY, DRAG, 5.0)
        finally:
            browser.close()
        rows.append(
            ("ray drag with the eye view (320×240)", f"{fps:.1f} frames/s",
             f"panels only {floor:.1f} frames/s", f"{fps / floor:.2f}×",
             f"≥ {TARGET_FPS} frames/s", fps >= TARGET_FPS)
        )
        rows.append(
            (f"the app's work per drag frame at {THROTTLE}× CPU throttling (frameStats p95)",
             f"{throttled:.1f} ms", f"unthrottled {p95:.1f} ms", f"{throttled / p95:.1f}×",
             f"≤ {TARGET_THROTTLED_P95_MS} ms", throttled <= TARGET_THROTTLED_P95_MS)
        )
        rows.append(
            ("the app's own work per drag frame (UI pass, median)", f"{ui:.1f} ms",
             f"panels only {floor_ui:.1f} ms", f"{1000 / ui:.0f} frames/s if drawing were free",
             f"≤ {1000 / TARGET_FPS:.1f} ms", ui <= 1000 / TARGET_FPS)
        )

        browser = bt.Browser(driver_port, flags)
        try:
            browser.open(f"{page}#" + gfxlab("state", "--topic", "sphere", "--method", "icosahedron", "--level", "2"))
            bt.wait_for_app(browser)
            browser.script(
                "window.gaps = []; let last = performance.now();"
                "function tick(t) { window.gaps.push(t - last); last = t; requestAnimationFrame(tick); }"
                "requestAnimationFrame(tick); return 0;"
            )
            heavy = gfxlab("state", "--topic", "sphere", "--method", "icosahedron", "--level", "8")
            f0 = bt.frames(browser)
            t0 = browser.script(f"const t = performance.now(); location.hash = '#{heavy}'; return t;")
            bt.settle(browser, quiet=3, seconds=300)
            took = (float(browser.script("return document.body.dataset.lastFrameMs;")) - t0) / 1000
            drawn = bt.frames(browser) - f0
            longest = max(browser.script("return window.gaps;")) / 1000
        finally:
            browser.close()
        rows.append(
            ("longest frame building a 1.3 M-triangle sphere", f"{longest:.2f} s",
             f"whole build {took:.1f} s", f"{longest / took:.0%} of it",
             f"{drawn} frames drawn meanwhile", None)
        )
    finally:
        driver.terminate()
        server.shutdown()

    print("| measure | ours | baseline | ratio | target | |")
    print("|---|---|---|---|---|---|")
    for measure, ours, baseline, ratio, target, ok in rows:
        verdict = "" if ok is None else ("pass" if ok else "FAIL")
        print(f"| {measure} | {ours} | {baseline} | {ratio} | {target} | {verdict} |")
    return 0 if all(ok in (None, True) for *_, ok in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
