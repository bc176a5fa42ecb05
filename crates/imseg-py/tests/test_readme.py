"""The README's Python examples run as they are written."""

import re
import subprocess
import sys

import numpy as np
import pytest

import imseg
from conftest import CAT, REPO, icosphere, torus

BLOCKS = re.findall(r"```python\n(.*?)```", (REPO / "README.md").read_text(), re.S)


def test_the_trimesh_example(tmp_path):
    pytest.importorskip("trimesh", reason="the example loads with trimesh")
    code = BLOCKS[0].replace('"data/cat.obj"', repr(str(CAT)))
    assert "trimesh.load" in code and len(code.strip().splitlines()) <= 12
    subprocess.run([sys.executable, "-c", code], cwd=tmp_path, check=True, capture_output=True, text=True)
    V, F = imseg.read(tmp_path / "cat-segments.ply")
    assert len(F) == len(imseg.read(CAT)[1])


def test_the_process_pool_example(tmp_path):
    code = BLOCKS[1]
    assert "ProcessPoolExecutor" in code
    (tmp_path / "meshes").mkdir()
    imseg.write(tmp_path / "meshes" / "a.off", *torus())
    imseg.write(tmp_path / "meshes" / "b.off", *icosphere(2))
    (tmp_path / "example.py").write_text(code)
    out = subprocess.run([sys.executable, "example.py"], cwd=tmp_path, check=True, capture_output=True, text=True).stdout
    names = [line.split()[0] for line in out.splitlines()]
    assert names == ["a.off", "b.off"]
    k = int(out.splitlines()[0].split()[1])
    assert k == imseg.segment(*torus()).k
    assert np.all([int(line.split()[2]) > 0 for line in out.splitlines()])
