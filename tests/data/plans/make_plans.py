#!/usr/bin/env python3
"""Writes the hand-made plans of the stability replay tests (physics, issue 3).

Each case is an order file (docs/FORMATS.md order shape) and a plan file (docs/FORMATS.md
plan shape) whose expected verdict follows from statics; MANIFEST.txt lists
them. Not run by the build or the tests: run it by hand after editing a case.
"""
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
PALLET = {"length_mm": 1200, "width_mm": 800, "max_load_height_mm": 2000,
          "max_load_weight_kg": 0}


def write(name, items, boxes, verdict, why):
    """items: {sku: (l, w, h, kg)}; boxes: [(sku, x, y, z, sx, sy, sz)] in seq order."""
    counts = {}
    for b in boxes:
        counts[b[0]] = counts.get(b[0], 0) + 1
    order = {"order_id": name, "pallet": PALLET,
             "items": [{"sku": s, "length_mm": l, "width_mm": w, "height_mm": h,
                        "weight_kg": kg, "quantity": counts[s], "max_load_on_top_kg": 0,
                        "allowed_up": ["HEIGHT"]}
                       for s, (l, w, h, kg) in items.items()]}
    plan = {"order_id": name, "pallet": PALLET,
            "placements": [{"seq": i + 1, "sku": s, "x_mm": x, "y_mm": y, "z_mm": z,
                            "size_x_mm": sx, "size_y_mm": sy, "size_z_mm": sz}
                           for i, (s, x, y, z, sx, sy, sz) in enumerate(boxes)]}
    with open(os.path.join(HERE, name + ".order.json"), "w") as f:
        json.dump(order, f, indent=1)
        f.write("\n")
    with open(os.path.join(HERE, name + ".plan.json"), "w") as f:
        json.dump(plan, f, indent=1)
        f.write("\n")
    return f"{name}.plan.json {name}.order.json {verdict}  # {why}"


lines = []
A = (400, 300, 250, 12.0)
lines.append(write("column_2m", {"A": A}, [("A", 0, 0, 250 * i, 400, 300, 250) for i in range(8)],
                   "STABLE", "8 boxes exactly stacked, 2.0 m"))

boxes = []
for k in range(4):
    for j in range(2):
        for i in range(3):
            boxes.append(("C", 400 * i, 400 * j, 250 * k, 400, 400, 250))
lines.append(write("full_layers_24", {"C": (400, 400, 250, 15.0)}, boxes, "STABLE",
                   "4 full layers of 3 x 2"))

boxes = []
for j in range(2):
    for i in range(3):
        boxes.append(("A", 400 * i, 300 * j, 0, 400, 300, 250))
for layer in (1, 2, 3):
    shifted = layer % 2 == 1
    for j in range(2):
        if shifted:
            boxes.append(("H", 0, 300 * j, 250 * layer, 200, 300, 250))
            for i in range(2):
                boxes.append(("A", 200 + 400 * i, 300 * j, 250 * layer, 400, 300, 250))
            boxes.append(("H", 1000, 300 * j, 250 * layer, 200, 300, 250))
        else:
            for i in range(3):
                boxes.append(("A", 400 * i, 300 * j, 250 * layer, 400, 300, 250))
lines.append(write("brick_4_layers", {"A": (400, 300, 250, 9.0), "H": (200, 300, 250, 4.5)},
                   boxes, "STABLE", "odd layers shifted by half a box, half boxes at the ends"))

S = (400, 400, 200, 20.0)
lines.append(write("overhang_inside", {"S": S, "T": (300, 300, 300, 10.0)},
                   [("S", 0, 0, 0, 400, 400, 200), ("T", 220, 50, 200, 300, 300, 300)],
                   "STABLE", "top centre 30 mm (10 %) inside the support edge"))
lines.append(write("overhang_outside", {"S": S, "T": (300, 300, 300, 10.0)},
                   [("S", 0, 0, 0, 400, 400, 200), ("T", 280, 50, 200, 300, 300, 300)],
                   "UNSTABLE", "top centre 30 mm (10 %) past the support edge"))
lines.append(write("corner", {"A": (400, 300, 250, 10.0)},
                   [("A", 0, 0, 0, 400, 300, 250), ("A", 350, 250, 250, 400, 300, 250)],
                   "UNSTABLE", "second box on a 50 x 50 mm corner of the first"))
lines.append(write("counterweight_later",
                   {"S": S, "A": (400, 400, 200, 10.0), "B": (200, 400, 200, 50.0)},
                   [("S", 0, 0, 0, 400, 400, 200), ("A", 250, 0, 200, 400, 400, 200),
                    ("B", 250, 0, 400, 200, 400, 200)],
                   "UNSTABLE",
                   "A tips when placed; only B (placed after it) would hold it down"))
lines.append(write("stair_pyramid", {"C": (400, 400, 250, 15.0)},
                   [("C", 0, 0, 0, 400, 400, 250), ("C", 400, 0, 0, 400, 400, 250),
                    ("C", 800, 0, 0, 400, 400, 250), ("C", 200, 0, 250, 400, 400, 250),
                    ("C", 600, 0, 250, 400, 400, 250), ("C", 400, 0, 500, 400, 400, 250)],
                   "STABLE", "each upper box on two lower ones, centred over their joint"))
lines.append(write("floating_at_its_turn", {"A": (400, 300, 250, 10.0)},
                   [("A", 0, 0, 250, 400, 300, 250), ("A", 0, 0, 0, 400, 300, 250)],
                   "INVALID_ARGUMENT", "seq 1 stands on seq 2"))

with open(os.path.join(HERE, "MANIFEST.txt"), "w") as f:
    f.write("# Stability replay tests: plan-file order-file EXPECTED_VERDICT  [# why]\n")
    f.write("# EXPECTED_VERDICT: STABLE, UNSTABLE, or INVALID_ARGUMENT (rejected by the\n")
    f.write("# pre-checks). Every *.plan.json here must have a line. Hand-made ones come\n")
    f.write("# from make_plans.py; planner-produced ones are added by hand.\n")
    for line in lines:
        f.write(line + "\n")
