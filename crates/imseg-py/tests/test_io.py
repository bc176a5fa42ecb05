"""imseg.read and imseg.write: every format the command line reads, round trips, and the
labelled PLY byte for byte as `imseg segment --ply` writes it."""

import gzip

import numpy as np
import pytest

import imseg
from conftest import CAT, DATA, icosphere


@pytest.mark.parametrize("name", ["m.obj", "m.off", "m.ply", "m.stl", "m.obj.gz", "m.off.gz", "m.ply.gz", "m.stl.gz"])
def test_write_then_read_round_trips(tmp_path, name):
    V, F = icosphere(2)
    imseg.write(tmp_path / name, V, F)
    V2, F2 = imseg.read(tmp_path / name)
    if ".stl" in name:
        # STL stores three corners per triangle, in float32.
        assert V2.shape == (3 * len(F), 3)
        np.testing.assert_allclose(V2[F2].reshape(-1, 3), V[F].reshape(-1, 3).astype(np.float32), rtol=0, atol=0)
        return
    np.testing.assert_array_equal(F2, F)
    if ".ply" in name:
        np.testing.assert_array_equal(V2, V.astype(np.float32))  # binary PLY holds float32
    else:
        np.testing.assert_array_equal(V2, V)  # text formats keep every digit


def test_gz_output_is_gzip(tmp_path):
    V, F = icosphere(1)
    imseg.write(tmp_path / "m.off.gz", V, F)
    assert gzip.decompress((tmp_path / "m.off.gz").read_bytes()).startswith(b"OFF")


def test_read_returns_the_file_as_it_is(tmp_path):
    # A quad is fan-triangulated; an unused vertex stays; nothing is cleaned.
    p = tmp_path / "q.off"
    p.write_text("OFF\n5 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n7 7 7\n4 0 1 2 3\n")
    V, F = imseg.read(p)
    assert V.shape == (5, 3) and V.dtype == np.float64
    np.testing.assert_array_equal(F, [[0, 1, 2], [0, 2, 3]])
    assert F.dtype == np.int64
    assert imseg.read(str(p))[1].shape == (2, 3), "str paths too"


def test_the_labelled_ply_is_the_clis(cli, tmp_path, cat):
    V, F = cat
    s = imseg.segment(V, F)
    ours = tmp_path / "ours.ply"
    imseg.write(ours, V, F, face_labels=s.face_labels)
    theirs = tmp_path / "cli.ply"
    cli("segment", CAT, "--ply", theirs)
    assert ours.read_bytes() == theirs.read_bytes()


def test_labelled_obj_has_one_group_per_label(cli, tmp_path, cat):
    V, F = cat
    s = imseg.segment(V, F)
    ours = tmp_path / "ours.obj"
    imseg.write(ours, V, F, face_labels=s.face_labels)
    theirs = tmp_path / "cli.obj"
    cli("segment", CAT, "--obj-groups", theirs)
    assert ours.read_bytes() == theirs.read_bytes()
    groups = [line for line in ours.read_text().splitlines() if line.startswith("g ")]
    assert len(groups) == s.n_segments
    # Read back: the same mesh, faces grouped by label.
    V2, F2 = imseg.read(ours)
    np.testing.assert_array_equal(V2, V)
    assert sorted(map(tuple, F2)) == sorted(map(tuple, F))


def test_labelled_gz_ply(tmp_path):
    V, F = icosphere(1)
    labels = np.arange(len(F)) % 3
    imseg.write(tmp_path / "l.ply.gz", V, F, face_labels=labels)
    V2, F2 = imseg.read(tmp_path / "l.ply.gz")
    np.testing.assert_array_equal(F2, F)


def test_every_bundled_format_reads(tmp_path):
    meshes = [CAT]
    for rel in ("common_3d_test_models/igea.ply", "odedstein_meshes/koala/koala.obj.gz", "psb_dev/off/1.off"):
        if (DATA / rel).exists():
            meshes.append(DATA / rel)
    for m in meshes:
        V, F = imseg.read(m)
        assert V.ndim == 2 and V.shape[1] == 3 and F.shape[1] == 3 and len(F) > 0
        assert F.min() >= 0 and F.max() < len(V)
