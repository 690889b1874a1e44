#!/usr/bin/env python3
"""Export a prm scene (TOML) as the plain text the OMPL benchmark reads.

Usage: bench/export-scene.py SCENE.toml [--resolution R] > scene.txt

Output lines (one record per line, numbers separated by spaces):
  robot point DIM RADIUS          | robot arm NLINKS LINK_RADIUS SELF(0/1) BASE_X BASE_Y L1 .. Ln
  bounds LO HI                    (one line per configuration coordinate)
  resolution R
  box MIN.. MAX..                 (2 or 3 values each)
  circle CX CY R | sphere CX CY CZ R
  query START.. GOAL..            (when the scene has one)
Convex polygons are not exported (no shipped scene uses one); the script fails on them.
Only python3's standard library is used (tomllib, Python 3.11+).
"""
import sys
import tomllib


def main() -> int:
    args = sys.argv[1:]
    if not args:
        print(__doc__, file=sys.stderr)
        return 2
    path = args[0]
    resolution = None
    if "--resolution" in args:
        resolution = float(args[args.index("--resolution") + 1])
    with open(path, "rb") as f:
        scene = tomllib.load(f)
    robot = scene["robot"]
    planner = scene.get("planner", {})
    if resolution is None:
        resolution = float(planner.get("resolution", 0.01))
    out = []
    kind = robot["kind"]
    bounds = robot["bounds"]
    if kind == "point":
        out.append(f"robot point {len(bounds)} {float(robot.get('radius', 0.0))}")
    elif kind == "planar-arm":
        links = robot["links"]
        base = robot.get("base", [0.0, 0.0])
        self_c = 1 if robot.get("self_collision", True) else 0
        out.append(
            f"robot arm {len(links)} {float(robot.get('link_radius', 0.0))} {self_c} "
            f"{base[0]} {base[1]} " + " ".join(str(float(l)) for l in links)
        )
    else:
        print(f"{path}: robot kind {kind} is not supported", file=sys.stderr)
        return 2
    for lo, hi in bounds:
        out.append(f"bounds {float(lo)} {float(hi)}")
    out.append(f"resolution {resolution}")
    for ob in scene.get("obstacles", []):
        shape = ob["shape"]
        if shape == "box":
            out.append("box " + " ".join(str(float(v)) for v in ob["min"] + ob["max"]))
        elif shape in ("circle", "sphere"):
            c = ob["center"]
            name = "circle" if len(c) == 2 else "sphere"
            out.append(f"{name} " + " ".join(str(float(v)) for v in c) + f" {float(ob['radius'])}")
        else:
            print(f"{path}: obstacle shape {shape} is not supported", file=sys.stderr)
            return 2
    q = scene.get("query")
    if q:
        out.append("query " + " ".join(str(float(v)) for v in q["start"] + q["goal"]))
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
