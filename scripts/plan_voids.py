#!/usr/bin/env python3
"""Where a plan's empty volume is: above its top surface or in holes under it.

    scripts/plan_voids.py PLAN.json [PLAN.json ...]

For each plan file (the docs/FORMATS.md plan shape), over the pallet's footprint
up to the stack's highest top, on a 10 mm grid of the top view: the share of
that volume that is empty above the top surface (the height map), and the
share that is holes under it (under the surface, not inside a box).
Standard library only.
"""
import json
import sys

CELL = 10  # mm


def voids(plan):
    pallet = plan["pallet"]
    nx = -(-int(pallet["length_mm"]) // CELL)
    ny = -(-int(pallet["width_mm"]) // CELL)
    height = [[0] * ny for _ in range(nx)]
    volume = 0
    for p in plan["placements"]:
        x, y, z = int(p["x_mm"]), int(p["y_mm"]), int(p["z_mm"])
        sx, sy, sz = int(p["size_x_mm"]), int(p["size_y_mm"]), int(p["size_z_mm"])
        volume += sx * sy * sz
        for i in range(x // CELL, -(-(x + sx) // CELL)):
            row = height[i]
            for j in range(y // CELL, -(-(y + sy) // CELL)):
                row[j] = max(row[j], z + sz)
    top = max(max(r) for r in height)
    whole = nx * ny * CELL * CELL * top
    under = sum(sum(r) for r in height) * CELL * CELL
    return top, (whole - under) / whole, (under - volume) / whole


def main(paths):
    if not paths:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    print("plan,top_mm,empty_above_surface,holes_under_surface")
    for path in paths:
        with open(path) as f:
            top, above, holes = voids(json.load(f))
        print(f"{path},{top},{above:.3f},{holes:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
