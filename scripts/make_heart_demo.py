#!/usr/bin/env python3
"""Writes scenes/heart.json and scenes/heart.jsonl: the heart demo of seed 000 (fig. 9).

A striped fluid disc rests on a 1 m canvas (no gravity: the canvas is seen from above). The
command stream draws heart-shaped control particles (fluid shape control, §4.1), selects them
with a lasso (range specification, §4.3), switches attraction on and scales them (§4.4): they
narrow toward their centroid, gathering the fluid into a ball, spread again past the minimum
interval and are stopped at the heart's drawn size, so the ball is deformed into the heart.

Run from the repository root: python3 scripts/make_heart_demo.py
"""
import json
import math

S = 0.0125                    # heart scale [m per unit of the parametric curve]
CENTER = (0.5, 0.5)           # canvas centre [m]
PARTICLES = 20000             # fluid particles of the shipped scene


def heart(theta):
    x = 16 * math.sin(theta) ** 3
    y = 13 * math.cos(theta) - 5 * math.cos(2 * theta) - 2 * math.cos(3 * theta) - math.cos(4 * theta)
    return x, y


def main():
    n = 160
    raw = [heart(2 * math.pi * k / n) for k in range(n)]
    # Area and centroid of the curve (shoelace), to centre it and size the fluid.
    a = cx = cy = 0.0
    for k in range(n):
        x0, y0 = raw[k]
        x1, y1 = raw[(k + 1) % n]
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    a *= 0.5
    cx /= 6 * a
    cy /= 6 * a
    pts = [(CENTER[0] + S * (x - cx), CENTER[1] + S * (y - cy)) for x, y in raw]
    area = abs(a) * S * S
    radius = math.sqrt(area / math.pi)
    spacing = math.sqrt(area / PARTICLES)

    disc = [[round(CENTER[0] + radius * math.cos(2 * math.pi * k / 96), 6),
             round(CENTER[1] + radius * math.sin(2 * math.pi * k / 96), 6)] for k in range(96)]
    scene = {
        "name": "heart demo (seed 000 fig. 9): a fluid ball deformed into a heart",
        "container": {"min": [0, 0], "max": [1, 1]},
        "spacing": round(spacing, 7),
        "physics": {"rest_density": 1000, "gravity": [0, 0], "viscosity": 1e-4,
                    "expected_speed": 0.5, "solver": "dfsph"},
        "fluid": [{"polygon": disc, "color": "#2a6fb0"}],
        "stripes": {"width": 0.03, "colors": ["#c0392b", "#f4f1ea", "#e67e22", "#f4f1ea",
                                              "#8e44ad", "#f4f1ea"]},
        "view": {"center": [0.5, 0.5], "width": 1.0, "size": [960, 960], "fps": 30,
                 "background": "#1b1e24", "splat_scale": 1.6},
        "duration": 9.0,
    }
    with open("scenes/heart.json", "w") as f:
        f.write(json.dumps(scene, indent=2) + "\n")

    lines = ["# heart demo (seed 000 fig. 9); written by scripts/make_heart_demo.py",
             "# control particles every 2.5 cm; their pull reaches 16 cm: the whole fluid ball",
             json.dumps({"t": 0.0, "cmd": "set", "name": "control_spacing", "value": 0.025}),
             json.dumps({"t": 0.0, "cmd": "set", "name": "control_radius", "value": 0.08}),
             "# 1. draw the heart's control particles with the right index finger (§4.1)"]
    t = 0.2
    start = pts[0]
    lines.append(json.dumps({"t": round(t, 4), "cmd": "stroke_begin", "target": "control",
                             "x": round(start[0], 6), "y": round(start[1], 6)}))
    for k in range(1, n + 1):
        p = pts[k % n]
        t += 1.0 / n
        lines.append(json.dumps({"t": round(t, 4), "cmd": "stroke_extend",
                                 "x": round(p[0], 6), "y": round(p[1], 6)}))
    t += 0.05
    lines.append(json.dumps({"t": round(t, 4), "cmd": "stroke_end"}))
    lines.append("# 2. left index+middle+thumb: range of control particles; right index draws it")
    t = 1.5
    m = 48
    for k in range(m + 1):
        ang = 2 * math.pi * k / m
        p = (CENTER[0] + 0.34 * math.cos(ang), CENTER[1] + 0.34 * math.sin(ang))
        cmd = {"t": round(t, 4), "cmd": "stroke_begin" if k == 0 else "stroke_extend",
               "x": round(p[0], 6), "y": round(p[1], 6)}
        if k == 0:
            cmd["target"] = "lasso"
        lines.append(json.dumps(cmd))
        t += 0.4 / m
    lines.append(json.dumps({"t": 1.95, "cmd": "stroke_end"}))
    lines.append("# 3. left clench confirms the range: the control particles are selected")
    lines.append(json.dumps({"t": 2.0, "cmd": "select", "target": "control"}))
    lines.append("# 4. attraction on (left hand clenched), scaling on (right index+middle+thumb)")
    lines.append(json.dumps({"t": 2.1, "cmd": "attract", "on": True}))
    lines.append(json.dumps({"t": 2.2, "cmd": "scale", "on": True}))
    lines.append("# narrowing to 0.3 takes 1.4 s, spreading back to the drawn size 1.4 s more;")
    lines.append("# 5. all right fingers up stop the scaling at the heart's size")
    lines.append(json.dumps({"t": 5.2, "cmd": "scale", "on": False}))
    with open("scenes/heart.jsonl", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("scenes/heart.json: %d particles at spacing %.5f m, heart area %.4f m^2"
          % (PARTICLES, spacing, area))


if __name__ == "__main__":
    main()
