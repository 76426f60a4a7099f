#!/usr/bin/env python3
"""Reads the soak run's samples (topic, actions, resident KiB, longest
frame in ms since the last sample; see scripts/soak) and checks its two
targets: after the warm-up (the first tenth of the samples) resident memory
grows by at most 10 %, and no frame takes longer than 1 s. Exit 1 when one
is missed.

Growth is where memory ends (the median of the last tenth of the samples)
against where it stood after the warm-up (the median of the second tenth).
The peak is printed too but is not growth: it is the largest working set,
a fine subdivision level held while the monkey shows it, and falls back when
a coarser one replaces it."""

import csv
import sys
from statistics import median

MAX_GROWTH = 0.10
MAX_FRAME_MS = 1000.0


def main(path):
    rows = [(t, int(n), int(kib), float(ms)) for t, n, kib, ms in csv.reader(open(path))]
    if len(rows) < 20:
        print(f"soak: only {len(rows)} samples in {path}; run longer")
        return 1
    warm = len(rows) // 10
    base = median([r[2] for r in rows[warm : 2 * warm]])
    peak = max(r[2] for r in rows[warm:])
    last = median([r[2] for r in rows[-warm:]])
    growth = (last - base) / base
    longest = max(rows, key=lambda r: r[3])
    actions = rows[-1][1]
    print(f"soak: {actions} actions, {len(rows)} samples")
    for topic in dict.fromkeys(r[0] for r in rows):
        mine = [r for r in rows if r[0] == topic]
        print(f"  {topic}: longest frame {max(r[3] for r in mine):.0f} ms")
    # Growth per 10,000 actions after the warm-up, by least squares.
    xs = [r[1] for r in rows[warm:]]
    ys = [r[2] / 1024 for r in rows[warm:]]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0
    print(f"  resident memory grows {slope * 10000:.0f} MiB per 10,000 actions after the warm-up")
    print(
        f"resident memory after the warm-up: {base / 1024:.0f} MiB, at the end {last / 1024:.0f} MiB: "
        f"{growth:+.1%} (target at most +{MAX_GROWTH:.0%}); largest working set {peak / 1024:.0f} MiB"
    )
    print(
        f"longest frame: {longest[3]:.0f} ms ({longest[0]}, near action {longest[1]}; "
        f"target at most {MAX_FRAME_MS:.0f} ms)"
    )
    ok = growth <= MAX_GROWTH and longest[3] <= MAX_FRAME_MS
    print("soak: " + ("both targets met" if ok else "a target is missed"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "target/soak/samples.csv"))
