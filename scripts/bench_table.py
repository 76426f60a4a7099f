#!/usr/bin/env python3
"""Print the benchmark table from criterion's results and a timed screenshot.

Reads target/criterion/<group>/<function>/<parameter>/new/estimates.json
(written by `cargo bench -p gfxlab-core`) and the side-by-side ratios in
$GFXLAB_SIDE_BY_SIDE (default target/side_by_side; see
core/benches/common/mod.rs), times the release binary's headless screenshot,
and prints one Markdown table: measure, ours, baseline, ratio, target,
pass/fail. Every ratio compares two figures from the same run. Where a
target is a ratio it is judged on the side-by-side median (the two timed in
alternating pairs); the ratio of criterion's two means, measured seconds
apart, is shown next to it as "apart". Exit code 1 when a target is missed.
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
CRITERION = os.path.join(TARGET, "criterion")
SIDE_BY_SIDE = os.environ.get("GFXLAB_SIDE_BY_SIDE") or os.path.join(TARGET, "side_by_side")


def seconds(group, function, parameter=None):
    """Mean time of one iteration in seconds, or None when not measured."""
    parts = [CRITERION, group, function] + ([str(parameter)] if parameter is not None else [])
    path = os.path.join(*parts, "new", "estimates.json")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)["mean"]["point_estimate"] * 1e-9
    except (OSError, KeyError, ValueError):
        return None


def elements(group, function, parameter=None):
    """Elements per iteration from criterion's throughput, if declared."""
    parts = [CRITERION, group, function] + ([str(parameter)] if parameter is not None else [])
    path = os.path.join(*parts, "new", "benchmark.json")
    try:
        with open(path, encoding="utf-8") as f:
            throughput = json.load(f).get("throughput") or {}
        return throughput.get("Elements")
    except (OSError, ValueError):
        return None


def side_by_side_ratio(name):
    """Median ratio ours/baseline of the alternating pairs, or None."""
    try:
        with open(os.path.join(SIDE_BY_SIDE, f"{name}.json"), encoding="utf-8") as f:
            return json.load(f)["ratio_median"]
    except (OSError, KeyError, ValueError):
        return None


def judged_ratio(name, ours, baseline, unit="×"):
    """(ratio a target is judged on, its text): the side-by-side median when
    measured, else the ratio of the two criterion means."""
    apart = ours / baseline if ours and baseline else None
    paired = side_by_side_ratio(name)
    if paired is not None:
        text = f"{paired:.2f}{unit} side by side"
        if apart is not None:
            text += f" ({apart:.2f}{unit} apart)"
        return paired, text
    return apart, "—" if apart is None else f"{apart:.2f}{unit} apart"


def ms(t):
    return "—" if t is None else f"{t * 1e3:.3g} ms"


ROWS = []


def row(measure, ours, baseline, ratio, target, ok):
    ROWS.append((measure, ours, baseline, ratio, target, ok))


def check(ok):
    return "—" if ok is None else ("pass" if ok else "FAIL")


def icospheres():
    for k in range(4, 9):
        ours = seconds("icosphere", "gfxlab", k)
        hexa = seconds("icosphere", "hexasphere", k)
        ratio = hexa / ours if ours and hexa else None
        row(
            f"icosphere k={k}",
            ms(ours),
            f"hexasphere {ms(hexa)}",
            "—" if ratio is None else f"{ratio:.2f}× faster",
            "≥ 2× faster",
            None if ratio is None else ratio >= 2.0,
        )
    for k in range(4, 9):
        uv = seconds("icosphere", "uv_equal_count", k)
        ico = seconds("icosphere", "gfxlab", k)
        row(
            f"UV sphere at the count of icosphere k={k}",
            ms(uv),
            f"icosphere {ms(ico)}",
            "—" if not (uv and ico) else f"{uv / ico:.2f}×",
            "extra row (no target)",
            None,
        )
    t = seconds("metrics", "icosphere_level_6")
    n = elements("metrics", "icosphere_level_6")
    row(
        "metrics pass, icosphere level 6",
        "—" if t is None else ms(t) + ("" if not n else f" ({n / t / 1e6:.1f} M triangles/s)"),
        "—",
        "—",
        "extra row (no target)",
        None,
    )
    ours = seconds("icosphere", "gfxlab", 8)
    floor = seconds("icosphere", "write_only_floor", 8)
    ratio, text = judged_ratio("icosphere_8_vs_write_only_floor", ours, floor, "× floor")
    row(
        "icosphere level 8 (1,310,720 triangles)",
        ms(ours),
        f"write-only floor {ms(floor)}",
        text,
        "≤ 15 ms; ≤ 5× floor",
        None if ratio is None or ours is None else (ours <= 0.015 and ratio <= 5.0),
    )


def subdivision():
    """Refinement rows: the repeated refine with kept buffers (the app's use,
    which the targets are for), then the same with fresh arrays each time as
    extra rows, each against the output-arrays floor written the same way."""
    inputs = subdivision_inputs()
    for name in inputs:
        times = {}
        for scheme in ("interpolating", "catmull-clark"):
            times[scheme] = refine_row(scheme, name, fresh=False)
        a, b = times.get("interpolating"), times.get("catmull-clark")
        ratio, text = judged_ratio(f"interpolating_vs_catmull-clark_{name}", a, b)
        row(
            f"interpolating vs Catmull–Clark, {name}",
            ms(a),
            f"Catmull–Clark {ms(b)}",
            text,
            "≤ 1.5×",
            None if ratio is None else ratio <= 1.5,
        )
        for scheme in ("interpolating", "catmull-clark"):
            refine_row(scheme, name, fresh=True)
    t = seconds("edit_to_surface_4_levels", "interpolating", "cube")
    cc = seconds("edit_to_surface_4_levels", "catmull-clark", "cube")
    row(
        "edit → level-4 surface, default mesh (cube)",
        ms(t),
        f"Catmull–Clark {ms(cc)}" if cc else "—",
        "—" if not (t and cc) else f"{t / cc:.2f}×",
        "≤ 16 ms",
        None if t is None else t <= 0.016,
    )


def refine_row(scheme, name, fresh):
    """One two-level refine row against the output-arrays floor written the
    same way (kept buffers: the ≥ 20 M vertices/s target; fresh arrays: an
    extra row). Returns the refine's time."""
    suffix, kind = ("_fresh", "fresh") if fresh else ("", "kept")
    t = seconds("refine_2_levels", scheme + suffix, name)
    n = elements("refine_2_levels", scheme + suffix, name)
    floor = seconds("refine_2_levels", "output_arrays_floor" + suffix, name)
    rate = n / t if t and n else None
    row(
        f"{scheme}, {name}, 2 levels ({'fresh arrays' if fresh else 'buffers kept'})",
        "—" if rate is None else f"{rate / 1e6:.1f} M vertices/s ({ms(t)})",
        f"output-arrays floor, {kind} {ms(floor)}",
        "—" if not (t and floor) else f"{t / floor:.2f}× floor",
        "extra row (no target)" if fresh else "≥ 20 M vertices/s",
        None if fresh or rate is None else rate >= 20e6,
    )
    return t


def subdivision_inputs():
    root = os.path.join(CRITERION, "refine_2_levels", "interpolating")
    try:
        return sorted(d for d in os.listdir(root) if d != "report")
    except OSError:
        return []


def side_by_side(name):
    """The whole side-by-side record of `name`, or None."""
    try:
        with open(os.path.join(SIDE_BY_SIDE, f"{name}.json"), encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


# (side-by-side name, measure, has the "≥ 1.6× on 2 cores" target)
PARALLEL = [
    (f"parallel_step_{scheme}_{name}", f"{title} step, {what}", True)
    for scheme, title in (("interpolating", "interpolating"), ("catmull-clark", "Catmull–Clark"))
    for name, what in (
        ("torus_10000_to_160000", "torus 40 k → 160 k faces"),
        ("patch5_10125_to_162000", "valence-5 patch 40.5 k → 162 k faces"),
        ("torus_10000_to_2560000", "torus 640 k → 2.56 M faces"),
    )
] + [
    ("parallel_icosphere_7", "icosphere level 7 (327,680 triangles)", True),
    ("parallel_icosphere_8", "icosphere level 8 (1,310,720 triangles)", True),
    ("parallel_split_step_7", "split step of any mesh, icosphere 7 → 8", True),
    ("parallel_metrics_6", "sphere metrics, icosphere level 6", True),
    ("parallel_metrics_7", "sphere metrics, icosphere level 7", True),
    ("parallel_sweep_5", "spectrum sweep, 33 samples, valence 5", False),
    ("parallel_sweep_9", "spectrum sweep, 33 samples, valence 9", False),
]


def parallel():
    """Every core against the serial path (the same code in a one-thread
    pool), timed side by side."""
    cores = os.cpu_count()
    for name, measure, targeted in PARALLEL:
        record = side_by_side(name)
        speedup = None if record is None else 1 / record["ratio_median"]
        row(
            f"{measure}, {cores} cores",
            "—" if record is None else ms(record["ours_median_s"]),
            "—" if record is None else f"one thread {ms(record['baseline_median_s'])}",
            "—" if speedup is None else f"{speedup:.2f}× faster side by side",
            "≥ 1.6× faster on 2 cores" if targeted else "extra row (no target)",
            None if speedup is None or not targeted else speedup >= 1.6,
        )


def rays():
    n = 1_000_000
    for precision in ("f32", "f64"):
        stable = seconds("ray_sphere_1M", f"stable_{precision}")
        textbook = seconds("ray_sphere_1M", f"textbook_{precision}")
        rate = n / stable if stable else None
        ratio, text = judged_ratio(f"ray_sphere_1M_stable_{precision}", stable, textbook)
        # The targets are the f32 row's; f64 is measured alongside.
        if precision == "f32":
            target = "≥ 250 M rays/s; stable/textbook ≤ 1.3"
            ok = None if ratio is None or rate is None else (ratio <= 1.3 and rate >= 250e6)
        else:
            target = "extra row (the targets are for f32)"
            ok = None
        row(
            f"ray–sphere stable {precision}, 1 M rays",
            "—" if rate is None else f"{rate / 1e6:.0f} M rays/s",
            f"textbook {ms(textbook)}",
            text,
            target,
            ok,
        )
    for precision in ("f32", "f64"):
        t = seconds("eye_view_320x240", f"stable_{precision}")
        row(
            f"eye view 320×240, {precision}",
            "—" if t is None else f"{1 / t:.0f} frames/s",
            "—",
            "—",
            "≥ 30 frames/s",
            None if t is None else 1 / t >= 30,
        )


def spectrum():
    worst = None
    for scheme in spectrum_schemes():
        for n in range(3, 13):
            t = seconds("update", scheme, n)
            if t is not None and (worst is None or t > worst[0]):
                worst = (t, scheme, n)
    # No dense baseline exists (see core/benches/spectrum.rs); the parts of
    # the n = 12 interpolating update are shown instead.
    matrix = seconds("parts", "matrix_12")
    eigen = seconds("parts", "spectrum_12")
    if worst is None:
        row("spectrum update, n ≤ 12", "—", "—", "—", "≤ 5 ms", None)
        return
    t, scheme, n = worst
    row(
        f"spectrum update, slowest n ≤ 12 ({scheme}, n={n})",
        ms(t),
        f"parts at n=12: local matrix {ms(matrix)}, spectrum {ms(eigen)}",
        "—",
        "≤ 5 ms",
        t <= 0.005,
    )


def spectrum_schemes():
    root = os.path.join(CRITERION, "update")
    try:
        return sorted(d for d in os.listdir(root) if d != "report")
    except OSError:
        return []


def screenshot():
    binary = os.path.join(TARGET, "release", "gfxlab")
    if not os.path.exists(binary):
        row("headless screenshot, whole process", "—", "—", "—", "≤ 0.6 s", None)
        return
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    cube = os.path.join(ROOT, "assets", "cube.glb")

    def timed(args, runs=5):
        samples = []
        for _ in range(runs):
            start = time.perf_counter()
            subprocess.run([binary] + args, env=env, check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            samples.append(time.perf_counter() - start)
        return statistics.median(samples)

    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "shot.png")
        timed(["screenshot", "--out", out], runs=1)  # warm the caches
        shot = timed(["screenshot", "--out", out])
        info = timed(["info", cube])
    row(
        "headless screenshot 1280×800, whole process",
        f"{shot:.2f} s",
        f"`gfxlab info` {info:.2f} s",
        f"{shot / info:.1f}×",
        "≤ 0.6 s",
        shot <= 0.6,
    )


def main():
    icospheres()
    subdivision()
    rays()
    spectrum()
    parallel()
    screenshot()
    print("| measure | ours | baseline | ratio | target | |")
    print("|---|---|---|---|---|---|")
    failed = False
    for measure, ours, baseline, ratio, target, ok in ROWS:
        print(f"| {measure} | {ours} | {baseline} | {ratio} | {target} | {check(ok)} |")
        failed |= ok is False
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
