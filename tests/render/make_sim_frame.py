#!/usr/bin/env python3
"""Writes tests/data/sim_frame.json: a stand-in for one frame of a short fixed simulation.

Until the engine can produce one, this is a plausible synthetic bed: ~1200 disks (radii 4-6 mm)
on a jittered triangular lattice in the 0.6 m x 0.3 m box, a 60 degree plate whose lower edge is
0.08 m under the 0.2 m surface, grains coloured by a made-up displacement, and a drag/lift
trace. Replace the file with a real frame (furrow::WriteFrameJson of the app's Frame) and run
`make update-golden` to regenerate media/golden/sim_frame.png.

Usage: python3 tests/render/make_sim_frame.py > tests/data/sim_frame.json
"""
import json
import math
import random

rng = random.Random(2024)
W, H, SURFACE = 0.6, 0.3, 0.2
PX, PY, A, PL = 0.2, 0.12, math.radians(60.0), 0.19
ux, uy = math.cos(A), math.sin(A)


def dist_to_plate(x, y):
    t = max(0.0, min(PL, (x - PX) * ux + (y - PY) * uy))
    return math.hypot(x - (PX + t * ux), y - (PY + t * uy))


def ahead(x, y):
    return (x - PX) * uy - (y - PY) * ux > 0.0


circles, arrows = [], []
pitch = 0.0106
row = pitch * math.sqrt(3) / 2
j = 0
while True:
    y = 0.0053 + j * row
    if y > SURFACE:
        break
    i = 0
    while True:
        x = 0.0053 + i * pitch + (0.5 * pitch if j % 2 else 0.0)
        if x > W - 0.0053:
            break
        r = 0.004 + 0.002 * rng.random()
        cx = x + (rng.random() - 0.5) * 0.001
        cy = y + (rng.random() - 0.5) * 0.001
        i += 1
        if dist_to_plate(cx, cy) < r + 0.002 or cx - r < 0.001 or cx + r > W - 0.001:
            continue
        d = dist_to_plate(cx, cy)
        m = (0.02 if ahead(cx, cy) else 0.006) * math.exp(-d / 0.04)
        ang = 0.45 if ahead(cx, cy) else -0.7
        circles.append([round(cx, 6), round(cy, 6), round(r, 6), round(m * 1e3, 4)])
        arrows.append([round(cx, 6), round(cy, 6), round(m * math.cos(ang), 7),
                       round(m * math.sin(ang), 7)])
    j += 1

xs = [0.5 * k for k in range(0, 103)]
drag = [round(118 * (1 - math.exp(-x / 14)) + 5 * math.sin(0.8 * x), 3) for x in xs]
lift = [round(62 * (1 - math.exp(-x / 18)) + 3 * math.sin(0.8 * x + 1), 3) for x in xs]
wall = [0.2, 0.2, 0.22, 1]
frame = {
    "world": [-0.01, -0.01, 0.61, 0.31],
    "title": "Inclined plate, A = 60\u00b0, V = 0.1 m/s, Z = 80 mm",
    "texts": [{"text": s} for s in
              ["t = 0.512 s", "x = 51.2 mm", "drag = 120.3 N/m", "lift = 64.9 N/m"]],
    "circle_scale": {"colormap": "viridis", "min": 0, "max": 20, "log": False,
                     "label": "displacement", "unit": "mm"},
    "circles": circles,
    "segments": [{"p": [0, 0, W, 0], "thickness": 0.004, "color": wall},
                 {"p": [0, 0, 0, H], "thickness": 0.004, "color": wall},
                 {"p": [W, 0, W, H], "thickness": 0.004, "color": wall},
                 {"p": [PX, PY, round(PX + PL * ux, 6), round(PY + PL * uy, 6)],
                  "thickness": 0.004, "color": [0.75, 0.12, 0.1, 1]}],
    "arrows": {"scale": 1.0, "legend_length": 0.01, "legend_label": "displacement",
               "items": arrows},
    "chart": {"series": [{"label": "drag", "x": xs, "y": drag},
                         {"label": "lift", "x": xs, "y": lift}],
              "x_label": "plate displacement x", "x_unit": "mm",
              "y_label": "force", "y_unit": "N/m", "placement": "auto"},
}
print(json.dumps(frame, separators=(",", ":")))
