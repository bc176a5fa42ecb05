"""Shared fixtures: where the repository, the shared data and the imseg binary are, and small
meshes built here (no data needed)."""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]
CAT = REPO / "data" / "cat.obj"
# `../shared/data` beside the repository, as the Rust tests expect it; IMSEG_DATA overrides.
DATA = Path(os.environ.get("IMSEG_DATA", REPO.parent / "shared" / "data"))
PSB = DATA / "psb_dev"


def imseg_binary():
    """The `imseg` command line to compare against: $IMSEG_BIN, else the release build,
    else the debug build of this checkout, else one on PATH; None when there is none."""
    env = os.environ.get("IMSEG_BIN")
    if env:
        return env
    for profile in ("release", "debug"):
        p = REPO / "target" / profile / "imseg"
        if p.is_file():
            return str(p)
    return shutil.which("imseg")


@pytest.fixture(scope="session")
def cli():
    """Runs `imseg ARGS...`, returning stdout; skips the test when no binary was built."""
    binary = imseg_binary()
    if binary is None:
        pytest.skip("no imseg binary: build it with `cargo build --release -p imseg` or set IMSEG_BIN")

    def run(*args):
        done = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, f"imseg {' '.join(map(str, args))}: {done.stderr}"
        return done.stdout

    return run


def psb_models():
    """The PSB development models (`psb_dev/off/*.off`), sorted by id; [] without the data."""
    off = PSB / "off"
    if not off.is_dir():
        return []
    return sorted(off.glob("*.off"), key=lambda p: int(p.stem))


def require_psb():
    if not psb_models():
        pytest.skip(f"the PSB dev meshes are not at {PSB} (../shared/data beside the repository, or IMSEG_DATA)")


def icosphere(subdivisions):
    """A unit icosphere: (V, F) with 10 * 4**s + 2 vertices."""
    t = (1.0 + 5.0**0.5) / 2.0
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
         (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    verts = [np.array(p, float) / np.linalg.norm(p) for p in v]
    faces = f
    for _ in range(subdivisions):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = verts[a] + verts[b]
                verts.append(m / np.linalg.norm(m))
                cache[key] = len(verts) - 1
            return cache[key]

        new = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return np.array(verts), np.array(faces, dtype=np.int64)


def torus(R=2.0, r=0.6, n=40, m=16):
    """A torus of n x m quads split into triangles."""
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    u, w = 2 * np.pi * i / n, 2 * np.pi * j / m
    V = np.stack([(R + r * np.cos(w)) * np.cos(u), (R + r * np.cos(w)) * np.sin(u), r * np.sin(w)], -1).reshape(-1, 3)
    idx = lambda a, b: (a % n) * m + (b % m)  # noqa: E731
    F = []
    for a in range(n):
        for b in range(m):
            F.append((idx(a, b), idx(a + 1, b), idx(a + 1, b + 1)))
            F.append((idx(a, b), idx(a + 1, b + 1), idx(a, b + 1)))
    return V, np.array(F, dtype=np.int64)


@pytest.fixture(scope="session")
def cat():
    import imseg

    return imseg.read(CAT)
