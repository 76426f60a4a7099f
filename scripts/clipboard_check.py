#!/usr/bin/env python3
"""The desktop's system clipboard: gfxlab in a real window on an X server
(Xvfb), driven by xdotool, with the clipboard written and read outside the
app by xclip. Ctrl+C in a text field (the ray's eye z) puts its text on the
clipboard; a number put on the clipboard outside is pasted (Ctrl+V) into
the eye's x field; then Copy link (Ctrl+Shift+C) copies the link of the
scene, which is read outside and must hold that eye.

Usage: scripts/clipboard_check.py [--gfxlab PATH]
Exit code 0 when every check passes, 1 otherwise.
"""

import argparse
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SIZE = (1280, 800)
# Where the ray topic's Eye E x field is in the default 1280×800 window (see
# `gfxlab screenshot --topic ray --size 1280x800`), and an empty part of the
# topic list (a click there leaves no field focused).
EYE_X = (1085, 417)
EYE_Z = (1195, 417)
EMPTY = (60, 400)
PASTED = "1.5"


def free_display():
    """An X display number no server uses."""
    for n in range(91, 200):
        if not os.path.exists(f"/tmp/.X11-unix/X{n}") and not os.path.exists(f"/tmp/.X{n}-lock"):
            return f":{n}"
    sys.exit("clipboard check: no free X display")


def scene_of(link):
    """The scene JSON of a link `#v1/<topic>/<base64url JSON>`."""
    data = link.strip().lstrip("#").split("/", 2)[2]
    return json.loads(base64.urlsafe_b64decode(data + "=" * (-len(data) % 4)))


def find(value, key):
    """The first value under `key` anywhere in a JSON value."""
    if isinstance(value, dict):
        if key in value:
            return value[key]
        value = list(value.values())
    if isinstance(value, list):
        for item in value:
            found = find(item, key)
            if found is not None:
                return found
    return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--gfxlab", default=os.path.join(ROOT, "target/debug/gfxlab"))
    args = parser.parse_args()
    for tool in ("Xvfb", "xdotool", "xclip"):
        if not shutil.which(tool):
            sys.exit(f"clipboard check: {tool} is missing (Debian: xvfb, xdotool, xclip)")
    home = tempfile.mkdtemp(prefix="gfxlab-clipboard-")
    display = free_display()
    env = {
        key: value for key, value in os.environ.items() if key not in ("WAYLAND_DISPLAY",)
    }
    env.update(DISPLAY=display, HOME=home, XDG_DATA_HOME=os.path.join(home, "data"),
               XDG_CONFIG_HOME=os.path.join(home, "config"), XDG_RUNTIME_DIR=home)
    server = subprocess.Popen(
        ["Xvfb", display, "-screen", "0", f"{SIZE[0]}x{SIZE[1]}x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    failures = []

    def check(ok, what):
        print(("ok    " if ok else "FAIL  ") + what, flush=True)
        if not ok:
            failures.append(what)

    def run(*command, **kw):
        return subprocess.run(command, env=env, check=True, timeout=30, **kw)

    app = None
    try:
        time.sleep(1)
        link = run(args.gfxlab, "state", "--topic", "ray", capture_output=True, text=True).stdout
        app = subprocess.Popen(
            [args.gfxlab, "--state", link.strip()], env=env,
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
        )
        run("xdotool", "search", "--sync", "--onlyvisible", "--name", "gfxlab",
            capture_output=True)
        time.sleep(8)  # the first frames (a debug build on a software rasteriser)
        window = run("xdotool", "search", "--onlyvisible", "--name", "gfxlab",
                     capture_output=True, text=True).stdout.split()[0]
        # No window manager gives the window the keyboard: give it.
        run("xdotool", "windowfocus", "--sync", window)
        time.sleep(0.5)

        def click(at):
            run("xdotool", "mousemove", str(at[0]), str(at[1]), "click", "1")
            time.sleep(1.0)

        def keys(*names):
            for name in names:
                run("xdotool", "key", name)
                time.sleep(0.6)

        def clipboard():
            return run("xclip", "-o", "-selection", "clipboard", capture_output=True,
                       text=True).stdout

        # Ctrl+C in a text field: the eye's z, all of it selected.
        click(EYE_Z)
        keys("ctrl+a", "ctrl+c", "Escape")
        copied_field = clipboard()
        check(copied_field.strip() in ("-5.00", "-5"),
              f"Ctrl+C in a text field puts its text on the system clipboard ({copied_field!r})")
        # Outside the app: the clipboard holds a number; in the app: the eye
        # x field clicked, all of it selected, Ctrl+V, Enter.
        xclip = subprocess.Popen(["xclip", "-i", "-selection", "clipboard"], env=env,
                                 stdin=subprocess.PIPE)
        xclip.communicate(PASTED.encode(), timeout=10)
        click(EYE_X)
        keys("ctrl+a", "ctrl+v", "Return")
        click(EMPTY)
        # In the app: Copy link puts the scene's link on the clipboard;
        # outside: read it.
        keys("ctrl+shift+c")
        copied = clipboard()
        check(copied.startswith("#v1/ray/"),
              f"Copy link (Ctrl+Shift+C) puts the scene's link on the system clipboard "
              f"({copied[:24]}…)")
        eye = None
        try:
            eye = find(scene_of(copied), "eye")
        except (ValueError, IndexError, json.JSONDecodeError):
            pass
        check(isinstance(eye, list) and eye and abs(eye[0] - float(PASTED)) < 1e-9,
              f"{PASTED} put on the clipboard outside and pasted with Ctrl+V into the eye's x "
              f"field reaches the scene (the copied link's eye {eye})")
    finally:
        if app is not None:
            app.terminate()
            try:
                _, err = app.communicate(timeout=10)
                if failures and err:
                    print(err.decode(errors="replace")[-2000:])
            except subprocess.TimeoutExpired:
                app.kill()
        server.terminate()
        shutil.rmtree(home, ignore_errors=True)
    print(f"clipboard check: {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
