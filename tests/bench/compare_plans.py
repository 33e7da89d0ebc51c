#!/usr/bin/env python3
"""Two `quadgrasp` binaries' plans, side by side, on every mesh at hand.

For a change meant to keep every answer (a speed-up said to be exact): each plan's JSON
answer, timings left out, must be byte for byte the same from both (a change of the
stats or warnings only shows as "the same grasps"). For one that may
change them: how much the returned grasps' stability indices move (the first, and the
sum of all returned), per plan and over all of them. Plans: the shipped meshes, and the
analytic and scanned ones of ../shared/meshes where that exists, each with the default
gripper, with a table (`--support lowest`), with narrower pads, with shorter and
shallower pads, and with `--contact-model mesh`. Run it by hand; a binary built before
the change can be kept with `cp build/bin/quadgrasp /tmp/before` (the import worker,
quadgrasp-import, must sit beside each binary).

  tests/bench/compare_plans.py BEFORE AFTER
"""
import glob
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "meshes")

VARIANTS = [
    [],
    ["--support", "lowest"],
    ["--gripper", '{"pad_width": 0.012}'],
    ["--gripper", '{"pad_length": 0.03, "closing_depth": 0.002}'],
    ["--contact-model", "mesh"],
]


def meshes():
    found = sorted(glob.glob(os.path.join(ROOT, "clients", "meshes", "*.stl")))
    found += sorted(glob.glob(os.path.join(SHARED, "analytic", "*.stl")))
    found += sorted(glob.glob(os.path.join(SHARED, "real", "*.obj")))
    return found


def answer(exe, args):
    run = subprocess.run([exe, "plan"] + args, capture_output=True, text=True)
    if run.returncode != 0:
        return {"error": run.stderr.strip()}
    j = json.loads(run.stdout)
    j.pop("timing_ms", None)
    return j


def change(a, b):
    return (b / a - 1) * 100 if a else float("nan")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    before, after = sys.argv[1], sys.argv[2]
    rows = []
    for mesh in meshes():
        for variant in VARIANTS:
            a, b = answer(before, [mesh] + variant), answer(after, [mesh] + variant)
            same = json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
            same_grasps = json.dumps(a.get("grasps"), sort_keys=True) == json.dumps(
                b.get("grasps"), sort_keys=True)
            ia = [g["stability_index"] for g in a.get("grasps", [])]
            ib = [g["stability_index"] for g in b.get("grasps", [])]
            first = change(ia[0], ib[0]) if ia and ib else float("nan")
            total = change(sum(ia), sum(ib)) if ia and ib else float("nan")
            name = os.path.basename(mesh) + " " + " ".join(variant)
            rows.append((name, same, len(ia), len(ib), first, total, same_grasps))
            if not same:
                print("%-60s grasps %2d -> %2d  first %+7.2f%%  sum %+7.2f%%%s"
                      % (name[:60], len(ia), len(ib), first, total,
                         "  (the same grasps)" if same_grasps else ""))
    same = sum(r[1] for r in rows)
    print("%d plans, %d the same byte for byte, %d with the same grasps array"
          % (len(rows), same, sum(r[6] for r in rows)))
    moved = [r for r in rows if not r[1] and r[4] == r[4]]
    if moved:
        firsts, totals = [r[4] for r in moved], [r[5] for r in moved]
        print("the first grasp's index: mean %+.2f%%, from %+.2f%% to %+.2f%%; the sum's: "
              "mean %+.2f%%, from %+.2f%% to %+.2f%%"
              % (statistics.mean(firsts), min(firsts), max(firsts), statistics.mean(totals),
                 min(totals), max(totals)))
    sys.exit(0 if same == len(rows) else 1)


if __name__ == "__main__":
    main()
