#!/usr/bin/env python3
"""The browser test's phones and tablets (run by scripts/browser_test.py):
Chromium's device emulation with touch at a phone's and a tablet's size,
the layout the page chooses there (window.gfxlab.layout()), a finger's drag
of a handle found by window.gfxlab.handles(), a pinch, a long press, and
practice answers typed as an on-screen keyboard types them (CDP
Input.insertText and key events)."""

import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser_test as bt  # noqa: E402

def emulate(browser, width, height):
    """A phone or tablet: `width`×`height` CSS pixels, two device pixels
    to one (the browser started with --force-device-scale-factor=2, so the
    canvas's pixels agree with devicePixelRatio as on a device), touch."""
    browser.cdp(
        "Emulation.setDeviceMetricsOverride",
        {"width": width, "height": height, "deviceScaleFactor": 2, "mobile": True},
    )
    browser.cdp("Emulation.setTouchEmulationEnabled", {"enabled": True, "maxTouchPoints": 5})
    # A phone's page in front has the focus; a headless window in a busy
    # machine's background may not, and then nothing takes the keyboard.
    browser.cdp("Emulation.setFocusEmulationEnabled", {"enabled": True})


def touch(browser, kind, points):
    """A touch event of `kind` (touchStart, touchMove, touchEnd) with
    fingers at `points` (CSS pixels)."""
    browser.cdp(
        "Input.dispatchTouchEvent",
        {
            "type": kind,
            "touchPoints": [{"x": x, "y": y, "id": i} for i, (x, y) in enumerate(points)],
        },
    )


def touch_drag(browser, start, end, steps=8):
    """One finger from `start` to `end`."""
    touch(browser, "touchStart", [start])
    for k in range(1, steps + 1):
        t = k / steps
        touch(browser, "touchMove", [(start[0] + (end[0] - start[0]) * t, start[1] + (end[1] - start[1]) * t)])
        time.sleep(0.03)
    touch(browser, "touchEnd", [])


def pinch(browser, centre, start, end, steps=8):
    """Two fingers about `centre`, `start` CSS pixels apart, to `end` apart."""
    x, y = centre
    touch(browser, "touchStart", [(x - start / 2, y), (x + start / 2, y)])
    for k in range(1, steps + 1):
        d = start + (end - start) * k / steps
        touch(browser, "touchMove", [(x - d / 2, y), (x + d / 2, y)])
        time.sleep(0.03)
    touch(browser, "touchEnd", [])


def share(rect, width, height):
    return rect["w"] * rect["h"] / (width * height)


def on_device(driver_port, flags, page_port, ray, width, height):
    """A browser emulating a `width`×`height` device, on the ray link, and
    the layout the page chose there: (browser, its name, its rectangles)."""
    browser = bt.Browser(driver_port, flags + ["--force-device-scale-factor=2"])
    try:
        emulate(browser, width, height)
        browser.open(f"http://127.0.0.1:{page_port}/index.html#{ray}")
        bt.wait_for_app(browser)
        name = browser.script("return window.gfxlab.layoutName();")
        return browser, name, browser.script("return window.gfxlab.layout();")
    except BaseException:
        browser.close()
        raise


def check_phone(driver_port, flags, page_port, ray, check, backend, out):
    """On a phone (390×844): the compact layout, the view most of the
    screen; a finger drags E where handles() says it is, the address
    follows the drag; a pinch on the 3D view changes the camera."""
    browser, name, rects = on_device(driver_port, flags, page_port, ray, 390, 844)
    try:
        view = rects.get("view", {"w": 0, "h": 0})
        check(
            name == "compact-portrait" and share(view, 390, 844) >= 0.5,
            f"{backend}: a phone gets the compact layout ({name}), the view "
            f"{share(view, 390, 844):.0%} of the screen (layout(): {sorted(rects)})",
        )
        handles = browser.script("return window.gfxlab.handles();")
        before = browser.script("return window.gfxlab.getState();")
        eye = handles.get("E")
        if eye is None:
            check(False, f"{backend}: handles() names E ({handles})")
            return
        touch_drag(browser, (eye["x"], eye["y"]), (eye["x"], eye["y"] - 70))
        bt.settle(browser)
        open(os.path.join(out, f"{backend}-phone-drag.png"), "wb").write(browser.screenshot())
        after = browser.script("return window.gfxlab.getState();")
        moved = browser.script("return window.gfxlab.handles();").get("E", eye)
        check(
            after != before and moved["y"] < eye["y"] - 40,
            f"{backend}: a finger drags E up (from y {eye['y']} to {moved['y']}; getState changed)",
        )
        address = browser.script("return location.hash;").lstrip("#")
        check(address == after, f"{backend}: after the drag the address is the scene's link")
        # The 3D view is the lower half of the view (a tall view stacks them).
        centre = (view["x"] + view["w"] / 2, view["y"] + view["h"] * 0.75)
        pinch(browser, centre, 60, 180)
        bt.settle(browser)
        pinched = browser.script("return window.gfxlab.getState();")
        check(pinched != after, f"{backend}: a pinch on the 3D view changes the camera (the link)")
    finally:
        browser.close()


def check_tablet(driver_port, flags, page_port, ray, check, backend, out):
    """On a tablet (820×1180): the medium layout, one side panel; a long
    press on a row of the quadratic shows its definition and changes
    nothing."""
    browser, name, rects = on_device(driver_port, flags, page_port, ray, 820, 1180)
    try:
        view, side = rects.get("view", {"w": 0, "h": 0}), rects.get("side")
        check(
            name == "medium" and side is not None and share(view, 820, 1180) >= 0.5,
            f"{backend}: a tablet gets the medium layout ({name}) with its side panel, "
            f"the view {share(view, 820, 1180):.0%} of the screen",
        )
        if side is None:
            return
        before_state = browser.script("return window.gfxlab.getState();")
        before = bt.read_png(browser.screenshot())
        row = (side["x"] + QUADRATIC_ROW[0], side["y"] + QUADRATIC_ROW[1])
        touch(browser, "touchStart", [row])
        time.sleep(1.5)
        held = browser.screenshot()
        touch(browser, "touchEnd", [])
        # The definition goes when the finger lifts; wait for that frame.
        bt.settle(browser, quiet=0.5, seconds=10)
        open(os.path.join(out, f"{backend}-tablet-long-press.png"), "wb").write(held)
        d = bt.difference(bt.read_png(held), before)
        check(
            d > 0.002 and browser.script("return window.gfxlab.getState();") == before_state,
            f"{backend}: a long press on 'a = D·D' shows its definition ({d:.2%} of the frame "
            "changed while held) and changes nothing",
        )
        check_typing(browser, side, check, backend, out)
    finally:
        browser.close()


def tap(browser, at, hold=False):
    """A finger's tap at `at`, then until the page has drawn what it did.
    Quick (lifted a tenth of a second later, as a finger does), or with
    `hold`, lifted once the app has drawn a frame with it down but within
    half a second. egui sees a click only when the frames that see the
    press and the lift start under 0.8 s apart; on a slow page a quick tap
    reaches it in one frame, on a quicker one the press and the lift may
    reach it in two."""
    before = bt.frames(browser)
    touch(browser, "touchStart", [at])
    time.sleep(0.1)
    deadline = time.time() + (0.4 if hold else 0.0)
    while bt.frames(browser) == before and time.time() < deadline:
        time.sleep(0.05)
    touch(browser, "touchEnd", [])
    bt.settle(browser, quiet=0.5, seconds=10)


def around(browser, at, dxs, dys):
    """The (r, g, b) of the screenshot's pixels at `at` (CSS pixels) moved
    by each of `dxs` across and `dys` down."""
    width, _, rows = bt.read_png(browser.screenshot())
    scale = width / browser.script("return window.innerWidth;")
    for dy in dys:
        for dx in dxs:
            px, py = int((at[0] + dx) * scale), int((at[1] + dy) * scale)
            yield tuple(rows[py][4 * px : 4 * px + 3])


def selected(browser, at):
    """Whether the tab at `at` (CSS pixels) is drawn selected: most of the
    pixels around it egui's selection blue (the dark theme's), not the
    panel's grey."""
    pixels = list(around(browser, at, range(-8, 9), range(-3, 4)))
    blue = sum(b > 90 and b > r + 40 for r, _, b in pixels)
    return blue > len(pixels) * 0.3


def focused(browser, at):
    """Whether the text field at `at` (CSS pixels) has the keyboard: egui
    draws a focused field's outline and cursor in the dark theme's
    selection light blue (192, 222, 255), which nothing else near it is."""
    pixels = around(browser, at, range(-90, 91), range(-16, 17, 2))
    light = sum(170 <= r <= 215 and 200 <= g <= 240 and b >= 235 for r, g, b in pixels)
    return light >= 4


def key(browser, name, code):
    """A key of the on-screen keyboard that is not text (Backspace)."""
    for kind in ("rawKeyDown", "keyUp"):
        browser.cdp(
            "Input.dispatchKeyEvent",
            {"type": kind, "key": name, "code": name, "windowsVirtualKeyCode": code},
        )
    time.sleep(0.1)


def check_typing(browser, side, check, backend, out):
    """Practice with the on-screen keyboard (text as Input.insertText sends
    it, as a phone's keyboard does, and its keys as key events): the seed
    typed and Enter, the question loaded; the first answer field tapped,
    each answer typed (a fraction, a minus sign, a Backspace mending a
    slip) and the keyboard's Next (Tab) to the next field; Enter in the last
    checks it: the score counts it right."""
    x, y = side["x"], side["y"]
    started, first = time.time(), bt.frames(browser)

    def tap_until(at, shown):
        """Taps `at` until `shown(browser, at)`: on a loaded machine a tap
        can reach egui as a long press, which does nothing."""
        for hold in (False, True, False, True):
            tap(browser, at, hold)
            if shown(browser, at):
                return True
        return False

    missed = []
    if not tap_until((x + PRACTICE_TAB[0], y + PRACTICE_TAB[1]), selected):
        missed.append("the Practice tab")
    if not tap_until((x + SEED_FIELD[0], y + SEED_FIELD[1]), focused):
        missed.append("the seed field")
    browser.cdp("Input.insertText", {"text": PRACTICE_SEED})
    key(browser, "Enter", 13)
    bt.settle(browser)
    if not tap_until((x + ANSWER_FIELDS[0], y + ANSWER_FIELDS[1]), focused):
        missed.append("the first answer field")
    for row, answer in enumerate(PRACTICE_ANSWERS):
        if row == 1:
            # A slip mended: "99", two Backspaces, then the answer.
            browser.cdp("Input.insertText", {"text": "99"})
            key(browser, "Backspace", 8)
            key(browser, "Backspace", 8)
        browser.cdp("Input.insertText", {"text": answer})
        if row + 1 < len(PRACTICE_ANSWERS):
            key(browser, "Tab", 9)
        else:
            key(browser, "Enter", 13)
        bt.settle(browser, quiet=0.3, seconds=5)
    bt.settle(browser)
    open(os.path.join(out, f"{backend}-tablet-practice.png"), "wb").write(browser.screenshot())
    score = browser.script("return window.gfxlab.score();") or {}
    # How fast the page drew meanwhile: a tap is a click to egui only when
    # the frames that see its press and its lift are under 0.8 s apart.
    drawn = bt.frames(browser) - first
    pace = f"{(time.time() - started) / drawn * 1000:.0f} ms a frame" if drawn else "no frames"
    check(
        score.get("answered") == 1 and score.get("right") == 1,
        f"{backend}: practice answers typed with the on-screen keyboard are checked right "
        f"(score() {score}; {pace}"
        + (f"; taps that did nothing: {', '.join(missed)}" if missed else "")
        + ")",
    )


# Where the ray topic's "a = D·D" row is in the medium layout's side panel
# from its top left corner, in CSS pixels (see tests/snapshots/
# small_ray_820x1180_side.png when the panel changes).
QUADRATIC_ROW = (40, 553)

# The practice page of the same side panel (see the frame
# target/browser-test/webgl2-tablet-practice.png when it changes): its tab,
# the seed field and the first answer field, from the panel's top left
# corner.
PRACTICE_TAB = (189, 16)
SEED_FIELD = (190, 161)
ANSWER_FIELDS = (100, 325)
# `gfxlab practice --topic ray --seed 7 --count 1 --json`: the ray misses
# (a = 6 typed as a fraction, b = 8, c = 47, b² − 4ac = −1064).
PRACTICE_SEED = "7"
PRACTICE_ANSWERS = ["12/2", "8", "47", "-1064", "none", "none", "miss", "none", "none"]
