#!/usr/bin/env python3
"""Writes scenes/heart.json and the shape streams: heart.jsonl (the main job: seed 000 fig. 9),
star.jsonl, s.jsonl and ring.jsonl (the same operators on other outlines).

A striped pool of liquid lies on a 1 m canvas (no gravity: the canvas is seen from above). Each
stream, by gesture-equivalent Commands only: (a) draws a closed outline as control particles
(fluid shape control, §4.1) and switches attraction on, so the liquid takes the drawn shape;
(b) specifies the control particles with a lasso (range specification, §4.3); (c) scales them
together (§4.4) until the liquid is a ball; (d) the scaling spreads them again and is stopped
at the drawn size, so the ball deforms back into the shape. Every outline has the heart's area
and centre, so the same scene serves all four.

Run from the repository root: python3 scripts/make_heart_demo.py
"""
import json
import math

S = 0.0125                    # heart scale [m per unit of the parametric curve]
CENTER = (0.5, 0.5)           # canvas centre [m]
PARTICLES = 20000             # fluid particles of the shipped scene
N = 160                       # points per drawn outline


def shoelace(pts):
    """Signed area and area centroid of a closed polygon."""
    a = cx = cy = 0.0
    for k in range(len(pts)):
        x0, y0 = pts[k]
        x1, y1 = pts[(k + 1) % len(pts)]
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    a *= 0.5
    return a, cx / (6 * a), cy / (6 * a)


def placed(raw, area):
    """raw scaled to `area` and moved so that its area centroid is the canvas centre."""
    a, cx, cy = shoelace(raw)
    k = math.sqrt(area / abs(a))
    return [(CENTER[0] + k * (x - cx), CENTER[1] + k * (y - cy)) for x, y in raw]


def heart_outline():
    def heart(theta):
        x = 16 * math.sin(theta) ** 3
        y = 13 * math.cos(theta) - 5 * math.cos(2 * theta) - 2 * math.cos(3 * theta) - math.cos(4 * theta)
        return x, y
    raw = [heart(2 * math.pi * k / N) for k in range(N)]
    a, _, _ = shoelace(raw)
    return placed(raw, abs(a) * S * S)


def star_outline(area):
    """Five points, inner radius half the outer: sharp convex tips and concave notches."""
    pts = []
    for k in range(N):
        u = 10.0 * k / N
        c0 = int(u) % 10
        c1 = (c0 + 1) % 10
        f = u - math.floor(u)

        def corner(c):
            ang = math.pi / 2 + c * math.pi / 5
            r = 0.5 if c % 2 else 1.0
            return r * math.cos(ang), r * math.sin(ang)
        p0, p1 = corner(c0), corner(c1)
        pts.append((p0[0] * (1 - f) + p1[0] * f, p0[1] * (1 - f) + p1[1] * f))
    return placed(pts, area)


def s_outline(area):
    """The letter S: two 240° arcs of radius 1 joined at the centre, as a band of constant
    width with round ends (thin, curved, concave on both sides). The width is found so that
    the band has `area` once scaled to the heart's size (radius 0.12 m)."""
    def band(w):
        centre = []
        m = 60
        for k in range(m + 1):   # the top arc, counter-clockwise from 30° to 270°
            a = math.radians(30 + 240 * k / m)
            centre.append((math.cos(a), 1 + math.sin(a), -math.sin(a), math.cos(a)))
        for k in range(1, m + 1):  # the bottom arc, clockwise from 90° to -150°
            a = math.radians(90 - 240 * k / m)
            centre.append((math.cos(a), -1 + math.sin(a), math.sin(a), -math.cos(a)))
        left = [(x - ty * w / 2, y + tx * w / 2) for x, y, tx, ty in centre]
        right = [(x + ty * w / 2, y - tx * w / 2) for x, y, tx, ty in centre]

        def cap(p, t, sign):  # half circle around the end p, from the left side to the right
            out = []
            for k in range(1, 12):
                a = math.atan2(t[0], -t[1]) + sign * math.pi * k / 12
                out.append((p[0] + w / 2 * math.cos(a), p[1] + w / 2 * math.sin(a)))
            return out
        end, start = centre[-1], centre[0]
        return (left + cap(end[:2], end[2:], -1) + right[::-1] + cap(start[:2], (-start[2], -start[3]), -1))
    r = 0.12
    lo, hi = 0.05, 1.2
    for _ in range(60):
        w = 0.5 * (lo + hi)
        a, _, _ = shoelace(band(w))
        if abs(a) * r * r < area:
            lo = w
        else:
            hi = w
    pts = band(0.5 * (lo + hi))
    # resample evenly to N points along the outline
    return placed(resample(pts, N), area)


def resample(pts, n):
    closed = pts + [pts[0]]
    seg = [math.dist(closed[k], closed[k + 1]) for k in range(len(pts))]
    total = sum(seg)
    out, k, acc = [], 0, 0.0
    for i in range(n):
        s = total * i / n
        while acc + seg[k] < s:
            acc += seg[k]
            k += 1
        f = (s - acc) / seg[k] if seg[k] > 0 else 0.0
        a, b = closed[k], closed[k + 1]
        out.append((a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])))
    return out


def ring_outlines(area):
    """A ring: an outer circle and a hole of half its radius (drawn as a second circle)."""
    outer = math.sqrt(area / (math.pi * 0.75))
    circle = lambda r, n: [(CENTER[0] + r * math.cos(2 * math.pi * k / n),
                            CENTER[1] + r * math.sin(2 * math.pi * k / n)) for k in range(n)]
    return [circle(outer, N), circle(0.5 * outer, N // 2)]


def stream(title, outlines):
    lines = ["# %s; written by scripts/make_heart_demo.py" % title,
             "# control particles every 2.5 cm; their pull reaches 16 cm",
             json.dumps({"t": 0.0, "cmd": "set", "name": "control_spacing", "value": 0.025}),
             json.dumps({"t": 0.0, "cmd": "set", "name": "control_radius", "value": 0.08}),
             "# (a) the right index finger draws the outline as control particles (§4.1)"]
    t = 0.2
    per = 1.0 / len(outlines)
    for pts in outlines:
        lines.append(json.dumps({"t": round(t, 4), "cmd": "stroke_begin", "target": "control",
                                 "x": round(pts[0][0], 6), "y": round(pts[0][1], 6)}))
        for k in range(1, len(pts) + 1):
            p = pts[k % len(pts)]
            t += per / len(pts)
            lines.append(json.dumps({"t": round(t, 4), "cmd": "stroke_extend",
                                     "x": round(p[0], 6), "y": round(p[1], 6)}))
        t += 0.02
        lines.append(json.dumps({"t": round(t, 4), "cmd": "stroke_end"}))
    lines.append("# left hand clenched: attraction on, the liquid takes the drawn shape")
    lines.append(json.dumps({"t": 1.3, "cmd": "attract", "on": True}))
    lines.append("# (b) left index+middle+thumb: range of control particles; right index draws it")
    t = 4.0
    m = 48
    for k in range(m + 1):
        ang = 2 * math.pi * k / m
        p = (CENTER[0] + 0.42 * math.cos(ang), CENTER[1] + 0.42 * math.sin(ang))
        cmd = {"t": round(t, 4), "cmd": "stroke_begin" if k == 0 else "stroke_extend",
               "x": round(p[0], 6), "y": round(p[1], 6)}
        if k == 0:
            cmd["target"] = "lasso"
        lines.append(json.dumps(cmd))
        t += 0.4 / m
    lines.append(json.dumps({"t": 4.45, "cmd": "stroke_end"}))
    lines.append("# left clench confirms the range: the control particles are selected")
    lines.append(json.dumps({"t": 4.5, "cmd": "select", "target": "control"}))
    lines.append("# (c) right index+middle+thumb: scaling on; narrowing to 0.3 takes 1.4 s (the ball),")
    lines.append("# (d) spreading back to the drawn size 1.4 s more; all right fingers up stop it there")
    lines.append(json.dumps({"t": 4.6, "cmd": "scale", "on": True}))
    lines.append(json.dumps({"t": 7.6, "cmd": "scale", "on": False}))
    return "\n".join(lines) + "\n"


def main():
    heart = heart_outline()
    area = abs(shoelace(heart)[0])
    spacing = math.sqrt(area / PARTICLES)
    # The pool: a rectangle twice as wide as high, of the heart's area, striped across (§5).
    hw, hh = math.sqrt(area / 2), math.sqrt(area / 2) / 2
    pool = [[round(CENTER[0] + sx * hw, 6), round(CENTER[1] + sy * hh, 6)]
            for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    scene = {
        "name": "heart demo (seed 000 fig. 9): a pool shaped into a heart, drawn together into "
                "a ball and deformed back into the heart",
        "container": {"min": [0, 0], "max": [1, 1]},
        "spacing": round(spacing, 7),
        "physics": {"rest_density": 1000, "gravity": [0, 0], "viscosity": 1e-4,
                    "expected_speed": 0.5, "solver": "dfsph"},
        "fluid": [{"polygon": pool, "color": "#2a6fb0"}],
        "stripes": {"width": 0.03, "colors": ["#c0392b", "#f4f1ea", "#e67e22", "#f4f1ea",
                                              "#8e44ad", "#f4f1ea"]},
        "view": {"center": [0.5, 0.5], "width": 1.0, "size": [960, 960], "fps": 30,
                 "background": "#1b1e24", "splat_scale": 1.6, "look": "stripes"},
        "duration": 11.0,
    }
    with open("scenes/heart.json", "w") as f:
        f.write(json.dumps(scene, indent=2) + "\n")
    shapes = {
        "heart": ("heart demo (seed 000 fig. 9)", [heart]),
        "star": ("star: a five-pointed star of the heart's area and centre", [star_outline(area)]),
        "s": ("letter S of the heart's area and centre", [s_outline(area)]),
        "ring": ("ring of the heart's area and centre: a circle, and a circle inside it for the hole",
                 ring_outlines(area)),
    }
    for name, (title, outlines) in shapes.items():
        with open("scenes/%s.jsonl" % name, "w") as f:
            f.write(stream(title, outlines))
    print("scenes/heart.json: %d particles at spacing %.5f m, heart area %.4f m^2"
          % (PARTICLES, spacing, area))


if __name__ == "__main__":
    main()
