#!/usr/bin/env python3
"""Draws the page's icons (web/icon-192.png, web/icon-512.png): the exam's
first picture, a ray from the eye meeting a sphere, in the app's colours,
inside the middle 80 % (the safe zone of a maskable icon). Run it again
after changing the picture; the PNGs are kept in the repository.

Usage: scripts/make_icons.py
"""

import math
import os
import struct
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

BACKGROUND = (30, 32, 38)
SPHERE = (74, 120, 200)
RIM = (130, 170, 240)
RAY = (240, 170, 60)
EYE = (245, 245, 245)
HIT = (230, 70, 70)

# In units of the icon's side: the sphere, the eye, the ray's direction.
CENTRE, RADIUS = (0.60, 0.52), 0.20
EYE_AT = (0.17, 0.68)


def colour_at(x, y):
    """The colour of the point (x, y) of the unit square (y down)."""
    cx, cy = CENTRE
    d = math.hypot(x - cx, y - cy)
    # The ray from the eye through the sphere's centre, and a little past.
    ex, ey = EYE_AT
    dx, dy = cx - ex, cy - ey
    length = math.hypot(dx, dy)
    ux, uy = dx / length, dy / length
    t = (x - ex) * ux + (y - ey) * uy
    off = abs((x - ex) * uy - (y - ey) * ux)
    hit_t = length - RADIUS
    hit = (ex + ux * hit_t, ey + uy * hit_t)
    if math.hypot(x - ex, y - ey) < 0.045:
        return EYE
    if math.hypot(x - hit[0], y - hit[1]) < 0.04:
        return HIT
    if 0 <= t <= length + RADIUS + 0.12 and off < 0.018 and (t < hit_t or d > RADIUS):
        return RAY
    if d < RADIUS - 0.012:
        shade = 0.75 + 0.25 * max(0.0, 1 - math.hypot(x - cx + 0.07, y - cy + 0.07) / RADIUS)
        return tuple(min(255, int(c * shade)) for c in SPHERE)
    if d < RADIUS + 0.006:
        return RIM
    return BACKGROUND


def icon(size, samples=4):
    rows = []
    for j in range(size):
        row = bytearray([0])
        for i in range(size):
            total = [0, 0, 0]
            for sj in range(samples):
                for si in range(samples):
                    c = colour_at((i + (si + 0.5) / samples) / size, (j + (sj + 0.5) / samples) / size)
                    for k in range(3):
                        total[k] += c[k]
            row += bytes(round(t / samples**2) for t in total)
        rows.append(bytes(row))
    return png(size, size, b"".join(rows))


def png(width, height, raw):
    def chunk(kind, body):
        return (
            struct.pack(">I", len(body))
            + kind
            + body
            + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
        )

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(raw, 9))
        + chunk(b"IEND", b"")
    )


def main():
    for size in (192, 512):
        path = os.path.join(ROOT, "web", f"icon-{size}.png")
        with open(path, "wb") as f:
            f.write(icon(size))
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
