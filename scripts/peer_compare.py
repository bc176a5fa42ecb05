#!/usr/bin/env python3
"""imseg against the Python peer (../shared/peers/pyseg.py), same meshes, same proxy and k.

For each mesh: `imseg segment MESH -k 10 --json` (release binary) and
`pyseg.py MESH --k 10 --proxy 2000 --json t.json --quiet` (single-threaded BLAS/OpenMP, as in
the peer's RESULTS.md), alternated in fresh processes. Reported per side: median wall time of
the whole process, median in-process pipeline time (imseg: "total_seconds" of its JSON, the wall
time of the pipeline after reading; pyseg: "total_s", the sum of its stages from reading the
file, without its ~0.9 s of imports) and the peak RSS of the process (wait4 ru_maxrss). Ratios
are peer / imseg. Repetitions: 3 when the slower side's first run is under 60 s, else 1.

Usage: scripts/peer_compare.py [--imseg BIN] [--python PY] [--reps N] [--sphere DIR] MESH...
Only the standard library is needed; prints a Markdown table.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PEER = os.path.normpath(os.path.join(ROOT, "..", "shared", "peers", "pyseg.py"))


def run_rss(cmd, env=None):
    """Runs cmd with output to files; returns (wall s, cpu s, peak RSS MiB, stdout bytes)."""
    with tempfile.TemporaryFile() as fo, tempfile.TemporaryFile() as fe:
        t = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=fo, stderr=fe, env=env)
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t
        p.returncode = os.waitstatus_to_exitcode(status)
        fo.seek(0)
        fe.seek(0)
        out, err = fo.read(), fe.read()
    if p.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), p.returncode, err.decode()[-2000:]))
    return wall, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024.0, out


def loadavg():
    with open("/proc/loadavg") as fh:
        return " ".join(fh.read().split()[:3])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("meshes", nargs="+")
    ap.add_argument("--imseg", default=os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release", "imseg"))
    ap.add_argument("--python", default="/work/pyenv/bin/python")
    ap.add_argument("--peer", default=PEER)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--k", default="10")
    args = ap.parse_args()

    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    print("imseg: %s; peer: %s with %s (OPENBLAS_NUM_THREADS=OMP_NUM_THREADS=1); load average at start %s"
          % (args.imseg, args.peer, args.python, loadavg()))
    print()
    print("| mesh | #V | runs | imseg process s (cpu) | imseg pipeline s | imseg peak MiB | peer process s (cpu) | peer imports s | peer pipeline s | peer eigsh s (band / vectors) | peer solver | peer peak MiB | process ratio (cpu) | pipeline ratio | load avg |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---|")
    with tempfile.TemporaryDirectory() as tmp:
        tjson = os.path.join(tmp, "t.json")
        for mesh in args.meshes:
            if not os.path.exists(mesh):
                print("skipping %s: absent" % mesh, file=sys.stderr)
                continue
            im_wall, im_pipe, im_rss, im_cpu, py_cpu = [], [], [], [], []
            py_wall, py_pipe, py_rss, py_eig, py_imp = [], [], [], [], []
            nv, solver = None, None
            reps = args.reps
            i = 0
            while i < reps:
                w, c, rss, out = run_rss([args.imseg, "segment", mesh, "-k", args.k, "--json"], env=env)
                r = json.loads(out)
                im_wall.append(w)
                im_cpu.append(c)
                im_rss.append(rss)
                im_pipe.append(float(r["total_seconds"]))
                nv = r.get("vertices", nv)
                w, c, rss, _ = run_rss([args.python, args.peer, mesh, "--k", args.k, "--proxy", "2000",
                                     "--json", tjson, "--quiet"], env=env)
                with open(tjson) as fh:
                    p = json.load(fh)
                py_wall.append(w)
                py_cpu.append(c)
                py_rss.append(rss)
                py_pipe.append(float(p["total_s"]))
                py_imp.append(float(p.get("import_s", float("nan"))))
                ts = p["timings_s"]
                py_eig.append((ts.get("band_eigsh", 0.0), ts.get("vectors_eigsh", 0.0)))
                solver = p.get("solver")
                if i == 0 and max(im_wall[0], py_wall[0]) > 60:
                    reps = 1
                i += 1
            med = statistics.median
            eig_band = med(e[0] for e in py_eig)
            eig_vec = med(e[1] for e in py_eig)
            nv_s = nv if isinstance(nv, int) else (nv.get("count") if isinstance(nv, dict) else nv)
            print("| %s | %s | %d | %.3f (%.2f) | %.3f | %.0f | %.3f (%.2f) | %.3f | %.3f | %.3f / %.3f | %s | %.0f | %.1fx (%.1fx) | %.1fx | %s |" % (
                os.path.basename(mesh), nv_s, reps, med(im_wall), med(im_cpu), med(im_pipe), max(im_rss),
                med(py_wall), med(py_cpu), med(py_imp), med(py_pipe), eig_band, eig_vec, solver, max(py_rss),
                med(py_wall) / med(im_wall), med(py_cpu) / med(im_cpu), med(py_pipe) / med(im_pipe),
                loadavg()), flush=True)


if __name__ == "__main__":
    sys.exit(main())
