#!/usr/bin/env python3
"""The Python bindings' costs: what `import imseg` adds to `imseg segment`, how it compares with
the Python peer, and threads against processes over a folder of meshes.

    scripts/python_bench.py overhead [--reps N] [--k K] [MESH...]
        imseg.segment(V, F, k=K) in this interpreter against `imseg segment MESH -k K --json`
        in fresh processes, alternated. Per mesh, medians of: the CLI process's wall time
        (reading included) and its pipeline time (the report's total_seconds); the Python
        call's wall time (arrays in, Segmentation out; reading by imseg.read apart) and its
        pipeline time. The overhead of the Python layer is (call - pipeline) against
        (process - pipeline - read) of the CLI; the ratio call / CLI process answers "at most
        5 % above the CLI" (the call does not read the file, the process does).
        Default meshes: PSB 1 (5k vertices), the koala (50k), Igea (134k) from ../shared/data.

    scripts/python_bench.py peer [--reps N] [--k K] [MESH...]
        ../shared/peers/pyseg.py's run() and imseg.read + imseg.segment in this interpreter,
        same proxy (2000) and k, alternated; single-threaded BLAS/OpenMP for the peer as in
        its RESULTS.md. Needs the peer's packages (../shared/peers/requirements.txt; with
        scikit-sparse the peer solves with CHOLMOD, the table says which solver it used).

    scripts/python_bench.py pool [--workers W] [--k K] [DIR]
        imseg.segment mapped over every mesh of DIR (default ../shared/data/psb_dev/off, the
        38 dev models): one after the other, in a ThreadPoolExecutor of W threads (the GIL is
        released, the calls share rayon's pool), and in a ProcessPoolExecutor of W spawned
        processes with RAYON_NUM_THREADS = cores / W each. Reports wall times and checks
        that all three give the same labels.

Prints Markdown. --imseg names the CLI (default target/release/imseg). Timings need a quiet
machine: the load average is printed with every table.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from multiprocessing import get_context
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data"
PEER = ROOT.parent / "shared" / "peers" / "pyseg.py"
DEFAULT_MESHES = [
    DATA / "psb_dev" / "off" / "1.off",
    DATA / "odedstein_meshes" / "koala" / "koala.obj.gz",
    DATA / "common_3d_test_models" / "igea_triangles.off.gz",
]


def loadavg():
    with open("/proc/loadavg") as fh:
        return " ".join(fh.read().split()[:3])


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def overhead(args):
    import imseg

    print(f"## imseg.segment against `imseg segment -k {args.k}` ({args.reps} alternated runs, medians; load {loadavg()})")
    print()
    print("| mesh | #V | CLI process s | CLI pipeline s | read s | Python call s | Python pipeline s | CLI overhead s | Python overhead s | call / process |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for mesh in args.meshes:
        t = time.perf_counter()
        V, F = imseg.read(mesh)
        read_s = time.perf_counter() - t
        proc, proc_pipe, call, call_pipe, reads = [], [], [], [], [read_s]
        imseg.segment(V, F, k=args.k)  # warm: page the module and rayon's pool in
        for _ in range(args.reps):
            t = time.perf_counter()
            out = subprocess.run([args.imseg, "segment", str(mesh), "-k", str(args.k), "--json"],
                                 capture_output=True, text=True, check=True).stdout
            proc.append(time.perf_counter() - t)
            proc_pipe.append(json.loads(out)["total_seconds"])
            t = time.perf_counter()
            s = imseg.segment(V, F, k=args.k)
            call.append(time.perf_counter() - t)
            call_pipe.append(s.report["total_seconds"])
            t = time.perf_counter()
            imseg.read(mesh)
            reads.append(time.perf_counter() - t)
        p, pp, c, cp, r = map(median, (proc, proc_pipe, call, call_pipe, reads))
        print(f"| {Path(mesh).name} | {len(V)} | {p:.3f} | {pp:.3f} | {r:.3f} | {c:.3f} | {cp:.3f} | "
              f"{p - pp - r:.3f} | {c - cp:.3f} | {c / p:.3f} |")


def peer(args):
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    sys.path.insert(0, str(PEER.parent))
    try:
        import pyseg
    except ImportError as e:
        sys.exit(f"python_bench.py peer: cannot import the peer ({e}); install its packages: "
                 f"pip install -r {PEER.parent / 'requirements.txt'}")
    import imseg

    print(f"## imseg against pyseg.py in one interpreter, --proxy 2000, k = {args.k} ({args.reps} alternated runs, medians; load {loadavg()})")
    print()
    print("| mesh | #V | peer solver | pyseg s | imseg (read + segment) s | imseg segment s | peer / imseg |")
    print("|---|---:|---|---:|---:|---:|---:|")
    parser = pyseg.build_parser()
    for mesh in args.meshes:
        with tempfile.TemporaryDirectory() as tmp:
            peer_args = [str(mesh), "--k", str(args.k), "--proxy", "2000", "--quiet", "--json", os.path.join(tmp, "t.json")]
            theirs, ours, ours_seg, n, solver = [], [], [], 0, "?"
            for _ in range(args.reps):
                t = time.perf_counter()
                info, _, _ = pyseg.run(parser.parse_args(peer_args))
                theirs.append(time.perf_counter() - t)
                solver = info.get("solver", "?")
                t = time.perf_counter()
                V, F = imseg.read(mesh)
                t2 = time.perf_counter()
                imseg.segment(V, F, k=args.k, proxy=2000)
                ours_seg.append(time.perf_counter() - t2)
                ours.append(time.perf_counter() - t)
                n = len(V)
        a, b, c = median(theirs), median(ours), median(ours_seg)
        print(f"| {Path(mesh).name} | {n} | {solver} | {a:.3f} | {b:.3f} | {c:.3f} | {a / b:.1f}x |")


def _init_worker(threads):
    # Before the first call: rayon sizes its pool once per process.
    os.environ["RAYON_NUM_THREADS"] = str(threads)


def _segment_file(path_and_k):
    import imseg

    path, k = path_and_k
    V, F = imseg.read(path)
    return imseg.segment(V, F, k=k).face_labels


def pool(args):
    import imseg  # noqa: F401  (fail early when the package is missing)

    files = sorted(p for p in Path(args.dir).iterdir() if p.suffix in (".off", ".obj", ".ply", ".gz"))
    if not files:
        sys.exit(f"python_bench.py pool: no meshes in {args.dir}")
    jobs = [(str(p), args.k) for p in files]
    cores = os.cpu_count() or 1
    print(f"## imseg.segment over {len(files)} meshes of {args.dir}, k = {args.k}, {args.workers} workers, {cores} cores (load {loadavg()})")
    print()
    print("| how | wall s | per mesh s |")
    print("|---|---:|---:|")
    t = time.perf_counter()
    sequential = [_segment_file(j) for j in jobs]
    rows = [("one after the other", time.perf_counter() - t)]
    t = time.perf_counter()
    with ThreadPoolExecutor(max_workers=args.workers) as ex:
        threaded = list(ex.map(_segment_file, jobs))
    rows.append((f"ThreadPoolExecutor({args.workers})", time.perf_counter() - t))
    # spawn, not fork: a forked child inherits rayon's pool without its threads.
    threads = max(1, cores // args.workers)
    t = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers, mp_context=get_context("spawn"),
                             initializer=_init_worker, initargs=(threads,)) as ex:
        processes = list(ex.map(_segment_file, jobs))
    rows.append((f"ProcessPoolExecutor({args.workers}, spawn, {threads} rayon threads each)", time.perf_counter() - t))
    for how, wall in rows:
        print(f"| {how} | {wall:.2f} | {wall / len(jobs):.3f} |")
    same = all((a == b).all() and (a == c).all() for a, b, c in zip(sequential, threaded, processes))
    print()
    print(f"labels identical in all three: {same}")
    if not same:
        sys.exit(1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["overhead", "peer", "pool"])
    ap.add_argument("paths", nargs="*")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--k", default="10", help="a number of segments or auto (default 10)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--imseg", default=str(Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "imseg"))
    args = ap.parse_intermixed_args()
    args.k = int(args.k) if args.k.isdigit() else args.k
    if args.mode == "pool":
        args.dir = args.paths[0] if args.paths else str(DATA / "psb_dev" / "off")
        pool(args)
        return
    args.meshes = [Path(p) for p in args.paths] or [m for m in DEFAULT_MESHES if m.exists()]
    if not args.meshes:
        sys.exit(f"python_bench.py: no meshes given and none of the defaults under {DATA}")
    {"overhead": overhead, "peer": peer}[args.mode](args)


if __name__ == "__main__":
    main()
