"""The same input gives the same labels: call after call, on any thread count, from several
Python threads at once (the GIL is released while imseg computes)."""

import os
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import imseg
from conftest import torus


def test_repeated_calls_are_identical(cat):
    V, F = cat
    first = imseg.segment(V, F)
    for _ in range(2):
        again = imseg.segment(V, F)
        np.testing.assert_array_equal(again.face_labels, first.face_labels)
        np.testing.assert_array_equal(again.eigenvalues, first.eigenvalues)


def test_one_thread_gives_the_labels_of_two():
    # rayon reads RAYON_NUM_THREADS once per process: run each count in its own interpreter.
    code = (
        "import imseg, sys; from conftest import torus; V, F = torus(); "
        "sys.stdout.write(' '.join(map(str, imseg.segment(V, F, k=4).face_labels)))"
    )
    here = os.path.dirname(__file__)
    out = []
    for threads in ("1", "2"):
        env = dict(os.environ, RAYON_NUM_THREADS=threads, PYTHONPATH=here + os.pathsep + os.environ.get("PYTHONPATH", ""))
        out.append(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout)
    assert out[0] == out[1] and out[0]


def test_threads_give_the_sequential_labels(cat):
    V, F = cat
    meshes = [(V, F), torus(), (V, F), torus(n=50)]
    sequential = [imseg.segment(v, f).face_labels for v, f in meshes]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(lambda m: imseg.segment(*m).face_labels, meshes))
    for a, b in zip(sequential, threaded):
        np.testing.assert_array_equal(a, b)


def test_the_gil_is_released_while_segmenting(cat):
    V, F = cat
    ticks = 0
    stop = threading.Event()

    def count():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.perf_counter()
    imseg.segment(V, F)
    elapsed = time.perf_counter() - start
    during = ticks
    stop.set()
    t.join()
    # Holding the GIL for the whole call would leave the counter at (almost) nothing; it
    # ticks at most once a millisecond, so ask for a tenth of that.
    assert during > 0.1 * elapsed * 1000, (during, elapsed)


def _labels(mesh):
    import imseg

    return imseg.segment(*mesh, k=4).face_labels


def test_process_pools_give_the_same_labels_fork_included():
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    meshes = [torus(), torus(n=50)]
    # The parent has used imseg (and so its worker threads) before it forks: a forked child
    # must start threads of its own rather than wait for its parent's.
    expected = [_labels(m) for m in meshes]
    for method in ("fork", "spawn"):
        if method not in multiprocessing.get_all_start_methods():
            continue
        with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context(method)) as pool:
            futures = [pool.submit(_labels, m) for m in meshes]
            got = [f.result(timeout=300) for f in futures]
        for a, b in zip(expected, got):
            np.testing.assert_array_equal(a, b)
