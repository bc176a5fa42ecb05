#!/usr/bin/env python3
"""Human-vs-human baseline on the PSB dev set: scores every human segmentation of a model
against the model's other human segmentations with `imseg eval` and prints the mean 1 - RI
per category and overall (the README's check of the metric code against the benchmark's
published Human row).

Usage: python3 scripts/human_baseline.py [IMSEG_BINARY] [PSB_DIR]
(defaults: target/release/imseg, ../shared/data/psb_dev; build with
`cargo build --release -p imseg`)."""
import glob
import json
import os
import statistics
import subprocess
import sys

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/imseg"
PSB = sys.argv[2] if len(sys.argv) > 2 else "../shared/data/psb_dev"
CATEGORIES = [(1, 20, "human"), (21, 40, "cup"), (41, 60, "glasses"), (61, 80, "airplane"),
              (81, 100, "ant"), (101, 120, "chair"), (121, 140, "octopus"), (141, 160, "table"),
              (161, 180, "teddy"), (181, 200, "hand"), (201, 220, "plier"), (221, 240, "fish"),
              (241, 260, "bird"), (281, 300, "armadillo"), (301, 320, "bust"), (321, 340, "mech"),
              (341, 360, "bearing"), (361, 380, "vase"), (381, 400, "fourleg")]

ids = sorted(int(os.path.basename(p)[:-4]) for p in glob.glob(f"{PSB}/off/*.off"))
if not ids:
    sys.exit(f"no PSB meshes under {PSB}/off")
per_model = {}
for i in ids:
    segs = sorted(glob.glob(f"{PSB}/seg/{i}/*.seg"))
    scores = []
    for s in segs:
        others = [t for t in segs if t != s]
        out = subprocess.run([BIN, "eval", "--json", "--mesh", f"{PSB}/off/{i}.off", s, *others],
                             capture_output=True, text=True, check=True).stdout
        scores.append(json.loads(out)["mean"]["rand_index_error"])
    per_model[i] = statistics.mean(scores)
by_category = {}
for i, v in per_model.items():
    name = next(n for lo, hi, n in CATEGORIES if lo <= i <= hi)
    by_category.setdefault(name, []).append(v)
for _, _, name in CATEGORIES:
    if name in by_category:
        print(f"{name:10s} {statistics.mean(by_category[name]):.4f}")
print(f"{'overall':10s} {statistics.mean(per_model.values()):.4f}")
