#!/usr/bin/env python3
"""The Python peer segmenting the models of an `imseg batch` run, with the same k, in one process.

Reads `OUT/summary.jsonl` of `imseg batch DIR --out OUT` and runs `../shared/peers/pyseg.py`'s
`run()` on every model it segmented, with `--k` set to the k imseg used for that model, the same
proxy (`--proxy 2000 --proxy-above 3000`, imseg's defaults) and the peer's defaults otherwise
(CHOLMOD when scikit-sparse is installed). Imports are paid once, before the clock starts.
Prints one line: `peer_batch models=N seconds=S` (the wall time of the loop alone).

Usage: scripts/peer_batch.py OUT   (run it with the Python that has the peer's packages;
single-threaded BLAS, as the peer's RESULTS.md measures it, is set here)
"""

import json
import os
import sys
import time

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.normpath(os.path.join(ROOT, "..", "shared", "peers")))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: scripts/peer_batch.py OUT")
    out = sys.argv[1]
    models = []
    with open(os.path.join(out, "summary.jsonl")) as f:
        for line in f:
            row = json.loads(line)
            if row.get("k") is not None and row.get("error") is None:
                models.append((row["file"], row["k"]))
    import pyseg  # the peer's imports (libigl, scipy, scikit-learn), outside the clock

    parser = pyseg.build_parser()
    start = time.perf_counter()
    for path, k in models:
        pyseg.run(parser.parse_args(
            [path, "--k", str(k), "--proxy", "2000", "--proxy-above", "3000", "--quiet"]))
    print(f"peer_batch models={len(models)} seconds={time.perf_counter() - start:.3f}")


if __name__ == "__main__":
    main()
