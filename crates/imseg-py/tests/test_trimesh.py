"""A trimesh Trimesh's vertices and faces go in as they are."""

import numpy as np
import pytest

import imseg
from conftest import CAT

trimesh = pytest.importorskip("trimesh", reason="trimesh is a test-only dependency")


def test_a_trimesh_mesh_segments_directly(cat):
    V, F = cat
    mesh = trimesh.Trimesh(vertices=V, faces=F, process=False)
    # TrackedArray (an ndarray subclass), float64 and int64: no conversion by the caller.
    assert type(mesh.vertices).__name__ == "TrackedArray"
    s = imseg.segment(mesh.vertices, mesh.faces)
    np.testing.assert_array_equal(s.face_labels, imseg.segment(V, F).face_labels)
    # Colour the faces and export, as the README shows.
    mesh.visual.face_colors = np.array(s.report["levels"][0]["segment_colors"], dtype=np.uint8)[s.face_labels]
    assert mesh.visual.face_colors.shape == (len(F), 4)


def test_a_mesh_loaded_by_trimesh(tmp_path):
    mesh = trimesh.load(CAT, force="mesh")  # trimesh merges and reorders on load
    s = imseg.segment(mesh.vertices, mesh.faces)
    assert s.face_labels.shape == (len(mesh.faces),)
    assert 2 <= s.n_segments <= 20
    L, M = imseg.laplacian(mesh.vertices, mesh.faces)
    assert L.shape == (len(mesh.vertices),) * 2
