#!/usr/bin/env python3
"""How often a batch's k lands inside the range of the human segment counts.

Usage: scripts/k_in_human_range.py OUT [PSB_DIR]
  OUT: an `imseg batch PSB_DIR --out OUT -k auto` folder (one <model>.json per model);
  PSB_DIR: default ../shared/data/psb_dev (its seg/<model>/*.seg are the human segmentations).
Prints the count inside the range and the models outside it.
"""
import glob
import json
import os
import sys

out = sys.argv[1]
psb = sys.argv[2] if len(sys.argv) > 2 else "../shared/data/psb_dev"
inside, outside = 0, []
for path in sorted(glob.glob(os.path.join(out, "*.json"))):
    model = os.path.basename(path)[:-5]
    k = json.load(open(path))["k"]
    counts = [len(set(open(s).read().split())) for s in glob.glob(os.path.join(psb, "seg", model, "*.seg"))]
    if not counts:
        continue
    if min(counts) <= k <= max(counts):
        inside += 1
    else:
        outside.append(f"{model}: k {k}, humans {min(counts)}-{max(counts)}")
print(f"{inside} of {inside + len(outside)} models inside the human range")
for line in outside:
    print("  " + line)
