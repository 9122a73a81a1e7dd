#!/usr/bin/env python3
"""Writes the scripted 3D sketch scenes of seed 001 (scenes/sketch-*.json + .jsonl).

sketch-swirl: six coloured helical strokes drawn around a vertical axis with the ink preset;
  the curl noise curls them and age-based settling (§4.3) brings them to rest; the camera
  turns slowly around the sketch.
  Additive light (§4.7) on a dark background.
sketch-push:  one thick horizontal stroke; a hand sweeps through it and drags it along
  (sphere influence, eq. 2), then a blow from the front scatters it (cone influence, eq. 3).
  Composited as paint on the seed's light gray.

Brush samples come at 60 Hz, as from the tracker of §4.1. Run from the repository root:
  python3 scripts/make_sketch_demos.py
"""
import json
import math

HZ = 60.0


def line(d):
    return json.dumps(d, separators=(", ", ": "))


def r6(v):
    return [round(x, 6) for x in v]


def brush_stroke(t0, points, dirs, joy=None, pressure=None):
    """brush_begin/extend/end commands for sample points taken at 60 Hz from t0."""
    out = []
    for k, (p, d) in enumerate(zip(points, dirs)):
        c = {"t": round(t0 + k / HZ, 6), "cmd": "brush_begin" if k == 0 else "brush_extend",
             "pos": r6(p), "dir": r6(d)}
        if joy:
            c["joy"] = r6(joy[k])
        if pressure:
            c["pressure"] = round(pressure[k], 6)
        out.append(c)
    out.append({"t": round(t0 + len(points) / HZ, 6), "cmd": "brush_end"})
    return out


def set_color(t, rgb):
    return [{"t": t, "cmd": "set", "name": "brush_color_" + ch, "value": round(v, 6)}
            for ch, v in zip("rgb", rgb)]


def scene(name, commands, preset, duration, view):
    return {
        "name": name,
        "sketch": {"volume": {"min": [-1.5, 0, -1.5], "max": [1.5, 2.5, 1.5]},
                   "cell_size": 0.1, "capacity": 2000000, "seed": 1,
                   "preset": preset, "commands": commands},
        "view": view,
        "duration": duration,
    }


def demo_view(target, yaw, pitch, distance, orbit, background, exposure, style):
    """Both demos' view: 960x960 at 30 fps, fov 45, billboards 12 mm; the camera and look given."""
    return {"target": target, "yaw": yaw, "pitch": pitch, "distance": distance, "fov": 45,
            "orbit": orbit, "size": [960, 960], "fps": 30, "background": background,
            "exposure": exposure, "diameter": 0.012, "style": style}


def swirl():
    colors = [(0.85, 0.18, 0.16), (0.95, 0.55, 0.10), (0.95, 0.85, 0.20),
              (0.15, 0.65, 0.35), (0.15, 0.45, 0.85), (0.55, 0.25, 0.75)]
    cmds = [{"t": 0.0, "cmd": "set", "name": "brush_density", "value": 24},
            {"t": 0.0, "cmd": "set", "name": "brush_size", "value": 0.03},
            {"t": 0.0, "cmd": "set", "name": "fluid_diffusion_speed", "value": 3},
            {"t": 0.0, "cmd": "set", "name": "fluid_vorticity", "value": 0.3}]
    t = 0.2
    for s, rgb in enumerate(colors):
        cmds += set_color(round(t, 6), rgb)
        n = 90  # 1.5 s per stroke
        pts, dirs, press = [], [], []
        for k in range(n):
            u = k / (n - 1)
            a = 2 * math.pi * (s / 6 + 1.25 * u)
            r = 0.25 + 0.35 * u
            pts.append((r * math.cos(a), 0.7 + 0.8 * u, r * math.sin(a)))
            dirs.append((-math.sin(a), 0.3, math.cos(a)))
            press.append(0.5 + 0.5 * math.sin(math.pi * u))  # swell in the middle
        cmds += brush_stroke(t, pts, dirs, pressure=press)
        t += n / HZ + 0.1
    view = demo_view(target=[0, 1.1, 0], yaw=0, pitch=18, distance=3.0, orbit=12,
                     background="#1e2026", exposure=0.35, style="glow")
    return cmds, scene("swirl of coloured strokes settling (seed 001 §4.2, §4.3)",
                       "sketch-swirl.jsonl", "ink", 14.0, view)


def push():
    cmds = [{"t": 0.0, "cmd": "set", "name": "brush_density", "value": 30},
            {"t": 0.0, "cmd": "set", "name": "brush_size", "value": 0.08},
            {"t": 0.0, "cmd": "set", "name": "fluid_diffusion_speed", "value": 0.3},
            {"t": 0.0, "cmd": "set", "name": "tools_hand_radius", "value": 0.25},
            {"t": 0.0, "cmd": "set", "name": "tools_hand_strength", "value": 3},
            {"t": 0.0, "cmd": "set", "name": "tools_blow_range", "value": 2.0}]
    cmds += set_color(0.0, (0.2, 0.5, 0.95))
    n = 60
    pts = [(-0.7 + 1.4 * k / (n - 1), 1.0, 0.0) for k in range(n)]
    cmds += brush_stroke(0.2, pts, [(1, 0, 0)] * n)
    # The hand comes from behind (z = -0.5) and sweeps forward through the middle of the stroke.
    for k in range(61):
        cmds.append({"t": round(2.0 + k / HZ, 6), "cmd": "hand", "on": True,
                     "pos": r6((0.0, 1.0, -0.5 + 1.0 * k / 60))})
    cmds.append({"t": 3.1, "cmd": "hand", "on": False})
    # A blow from the front and slightly above, ramping up and down over 2 s.
    for k in range(121):
        level = 4 * math.sin(math.pi * k / 120)
        cmds.append({"t": round(4.0 + k / HZ, 6), "cmd": "blow", "value": round(level, 6),
                     "pos": [0.0, 1.2, 1.2], "dir": [0.0, -0.15, -1.0]})
    cmds.append({"t": 6.05, "cmd": "blow", "value": 0, "pos": [0.0, 1.2, 1.2], "dir": [0.0, -0.15, -1.0]})
    view = demo_view(target=[0, 1.0, 0], yaw=35, pitch=20, distance=2.6, orbit=0,
                     background="#c0c0c0", exposure=0.3, style="paint")
    return cmds, scene("a stroke pushed by a hand and blown apart (seed 001 eq. 2, eq. 3)",
                       "sketch-push.jsonl", "water", 8.0, view)


def main():
    for name, (cmds, sc) in (("sketch-swirl", swirl()), ("sketch-push", push())):
        with open(f"scenes/{name}.jsonl", "w") as f:
            f.write(f"# {sc['name']} — written by scripts/make_sketch_demos.py\n")
            for c in cmds:
                f.write(line(c) + "\n")
        with open(f"scenes/{name}.json", "w") as f:
            json.dump(sc, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
