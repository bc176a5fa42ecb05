"""The command line's table of hostile input (README "Robustness"), built here and given to
the Python layer: every case raises the exception its kind calls for (ValueError for bad
input, FileNotFoundError/OSError for files, ConvergenceError for numerical failure) with the
library's message naming the line, face, vertex or edge, or is repaired as the command line
repairs it. Never a crash, never a panic."""

import gzip
import math
import struct

import numpy as np
import pytest

import imseg
from conftest import icosphere, torus

QUAD_OFF = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"


def write_text(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def read_error(tmp_path, name, text, match, kind=ValueError):
    p = write_text(tmp_path, name, text) if isinstance(text, str) else tmp_path / name
    if not isinstance(text, str):
        p.write_bytes(text)
    with pytest.raises(kind, match=match) as info:
        imseg.read(p)
    assert str(p) in str(info.value), "the message names the file"
    assert "panicked" not in str(info.value)


# ---- files: the readers' rows of the table ----------------------------------------------


def test_empty_files(tmp_path):
    read_error(tmp_path, "empty.off", "", r"empty file")
    read_error(tmp_path, "empty.ply", "", r"empty file")
    V, F = imseg.read(write_text(tmp_path, "empty.obj", ""))
    assert V.shape == (0, 3) and F.shape == (0, 3)
    with pytest.raises(ValueError, match=r"no faces left after cleaning"):
        imseg.segment(V, F)


def test_header_only_and_truncated_lists(tmp_path):
    read_error(tmp_path, "header.off", "OFF\n3 1 0\n", r"header claims 3 vertices but at most 0 are possible")
    read_error(tmp_path, "verts.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n", r"header claims 4 vertices")
    # Padded so that the size check passes: the data runs out instead.
    read_error(tmp_path, "padded.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n" + " " * 200, r"file ends after 2 of 4 vertices")
    read_error(tmp_path, "faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", r"header claims 2 faces but at most 1")


def test_a_two_billion_count_in_a_tiny_file(tmp_path):
    read_error(tmp_path, "huge.off", "OFF\n2000000000 1 0\n0 0 0\n", r"header claims 2000000000 vertices but at most 1 are possible")
    header = b"ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
    read_error(tmp_path, "huge.ply", header + b"\0" * 12, r"header claims 2000000000 vertices")


def test_bad_indices_name_the_face_and_line(tmp_path):
    read_error(tmp_path, "neg.off", QUAD_OFF.replace("3 0 1 2", "3 -1 1 2"), r"vertex index -1 out of range in face 0 \(line 7\)")
    read_error(tmp_path, "big.off", QUAD_OFF.replace("3 0 2 3", "3 0 2 9"), r"vertex index 9 out of range in face 1 \(line 8\)")
    read_error(tmp_path, "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", r"vertex index 0 out of range in face 0 \(line 4\)")


def test_non_finite_and_non_numeric_coordinates(tmp_path):
    read_error(tmp_path, "nan.off", QUAD_OFF.replace("1 0 0", "nan 0 0"), r"non-finite coordinate in vertex 1 \(line 4\)")
    read_error(tmp_path, "inf.off", QUAD_OFF.replace("1 0 0", "1e400 0 0"), r"non-finite coordinate in vertex 1 \(line 4\)")
    read_error(tmp_path, "word.off", QUAD_OFF.replace("1 0 0", "zero 0 0"), r'line 4: expected a number for a vertex coordinate, found "zero"')


def test_binary_ply_with_the_wrong_endianness(tmp_path):
    body = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<B3i", 3, 0, 1, 2)
    header = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
    read_error(tmp_path, "endian.ply", header + body, r"out of range|non-finite|list count|ends after")


def test_faces_with_fewer_than_three_vertices(tmp_path):
    read_error(tmp_path, "short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1    \n", r"face 0 has 2 vertices \(line 6\)")


def test_a_corrupt_gzip_file(tmp_path):
    data = gzip.compress(QUAD_OFF.encode())
    read_error(tmp_path, "cut.off.gz", data[: len(data) // 2], r"incomplete|file ends after|cannot read", kind=(ValueError, OSError))
    (tmp_path / "ok.off.gz").write_bytes(data)
    V, F = imseg.read(tmp_path / "ok.off.gz")
    assert F.shape == (2, 3)


def test_missing_files_and_unknown_formats(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"nothing.off"):
        imseg.read(tmp_path / "nothing.off")
    read_error(tmp_path, "mesh.3ds", "whatever", r"unsupported")
    with pytest.raises(ValueError, match=r"unsupported mesh format"):
        imseg.write(tmp_path / "out.3ds", *icosphere(0))
    with pytest.raises(OSError, match=r"no-such-folder"):
        imseg.write(tmp_path / "no-such-folder" / "out.off", *icosphere(0))


# ---- meshes: cleaning's rows of the table -----------------------------------------------


def test_all_faces_degenerate():
    V = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], float)
    for F in ([[0, 1, 2]], [[0, 0, 1]]):
        with pytest.raises(ValueError, match=r"no faces left after cleaning"):
            imseg.segment(V, F)


def test_isolated_vertices_only():
    with pytest.raises(ValueError, match=r"no faces left after cleaning"):
        imseg.segment(np.zeros((5, 3)), np.zeros((0, 3), dtype=np.int64))


def test_duplicate_faces_are_dropped():
    V, F = torus()
    F2 = np.vstack([F, F[:1, ::-1]])
    _, F3, report = imseg.clean(V, F2)
    assert report["duplicate_faces"] == 1 and len(F3) == len(F)
    s = imseg.segment(V, F2, k=3)
    assert s.face_labels.shape == (len(F2),)
    assert s.face_labels[-1] == s.face_labels[0], "a dropped face takes its vertices' label"


def three_faces_on_one_edge():
    V = np.array([[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0], [0.5, 0, 1]], float)
    return V, np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])


def test_three_faces_on_one_edge():
    V, F = three_faces_on_one_edge()
    _, _, report = imseg.clean(V, F)
    assert report["non_manifold_edges_split"] == 1
    with pytest.raises(ValueError, match=r"non-manifold edge \(v0, v1\) shared by faces f0, f1, f2"):
        imseg.clean(V, F, reject_non_manifold=True)
    with pytest.raises(ValueError, match=r"non-manifold edge \(v0, v1\)"):
        imseg.segment(V, F, reject_non_manifold=True)


def test_a_bow_tie_vertex():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]], float)
    F = np.array([[0, 1, 2], [0, 3, 4]])
    _, V2_faces, report = imseg.clean(V, F)
    assert report["non_manifold_vertices_split"] == 1 and report["vertices_added"] == 1
    with pytest.raises(ValueError, match=r"non-manifold vertex v0: its faces form 2 separate fans"):
        imseg.spectrum(V, F, band=2, reject_non_manifold=True)


def test_inconsistent_orientation_is_repaired():
    V, F = icosphere(1)
    F2 = F.copy()
    F2[:3] = F2[:3, ::-1]
    _, _, report = imseg.clean(V, F2)
    assert report["faces_flipped"] == 3
    np.testing.assert_array_equal(imseg.segment(V, F2, k=3).face_labels, imseg.segment(V, F, k=3).face_labels)


def mobius(n=20):
    V, F = [], []
    for i in range(n):
        u = 2 * math.pi * i / n
        for s in (0.3, -0.3):
            r = 1 + s * math.cos(u / 2)
            V.append((r * math.cos(u), r * math.sin(u), s * math.sin(u / 2)))
    for i in range(n):
        top, bottom = 2 * i, 2 * i + 1
        top_next, bottom_next = (2 * (i + 1), 2 * (i + 1) + 1) if i + 1 < n else (1, 0)
        F += [(top, bottom, bottom_next), (top, bottom_next, top_next)]
    return np.array(V), np.array(F)


def test_a_moebius_strip_is_refused():
    with pytest.raises(ValueError, match=r"component 0 is non-orientable \(orientation contradiction at face f\d+\)"):
        imseg.segment(*mobius())


def test_three_disconnected_components_segment_fine():
    parts = [icosphere(2), icosphere(2), icosphere(2)]
    V = np.vstack([v + 3 * i for i, (v, _) in enumerate(parts)])
    F = np.vstack([f + i * len(parts[0][0]) for i, (_, f) in enumerate(parts)])
    for k in (3, 5, "auto"):
        s = imseg.segment(V, F, k=k)
        assert s.report["zero_eigenvalues"] == 3
        per_component = [set(s.face_labels[i * len(parts[0][1]):(i + 1) * len(parts[0][1])]) for i in range(3)]
        assert all(per_component), "every component has a segment"
        assert not (per_component[0] & per_component[1] or per_component[1] & per_component[2]), "no label spans two"


# ---- arrays: what a Python caller can get wrong -----------------------------------------


@pytest.mark.parametrize("vertices,match", [
    (np.zeros((4, 2)), r"vertices must be an \(n, 3\) array, not of shape \(4, 2\)"),
    (np.zeros(12), r"vertices must be an \(n, 3\) array, not of shape \(12,\)"),
    (np.zeros((2, 4, 3)), r"not of shape \(2, 4, 3\)"),
    (np.zeros((4, 3), dtype=complex), r"vertices must be a float array \(float32 or float64\), not complex128"),
    (np.zeros((4, 3), dtype=bool), r"not bool"),
    (np.array([["a", "b", "c"]] * 4), r"not <U1"),
    (None, r"vertices must be an \(n, 3\) array"),
    ("cat.obj", r"vertices must be an \(n, 3\) array"),
    ([[0, 0], [1, 1, 1]], r"vertices cannot be read as an array"),
])
def test_bad_vertex_arrays(vertices, match):
    with pytest.raises(ValueError, match=match):
        imseg.segment(vertices, [[0, 1, 2]])


@pytest.mark.parametrize("faces,match", [
    (np.array([[0, 1]]), r"faces must be an \(m, 3\) array of vertex indices \(triangles\), not of shape \(1, 2\)"),
    (np.array([[0, 1, 2, 3]]), r"not of shape \(1, 4\)"),
    (np.array([[0.0, 1.0, 2.0]]), r"faces must be an integer array of vertex indices, not float64"),
    (np.array([[0, 1, -1]]), r"vertex index -1 out of range in face f0 \(the mesh has 4 vertices\)"),
    (np.array([[0, 1, 2], [0, 2, 4]]), r"vertex index 4 out of range in face f1 \(the mesh has 4 vertices\)"),
    (np.array([[0, 1, 2**40]], dtype=np.int64), r"vertex index 1099511627776 out of range in face f0"),
    (np.array([[0, 1, 2**63]], dtype=np.uint64), r"vertex index 9223372036854775808 out of range"),
])
def test_bad_face_arrays(faces, match):
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    for call in (imseg.segment, imseg.clean, imseg.laplacian, lambda v, f: imseg.write("/tmp/never-written.off", v, f)):
        with pytest.raises(ValueError, match=match):
            call(V, faces)


def test_non_finite_coordinates_name_the_vertex():
    V, F = icosphere(1)
    V = V.copy()
    V[7, 1] = np.nan
    for call in (imseg.segment, imseg.clean, imseg.spectrum):
        with pytest.raises(ValueError, match=r"vertex v7 has a non-finite coordinate"):
            call(V, F)
    with pytest.raises(ValueError, match=r"vertex v7 has a non-finite coordinate"):
        imseg.laplacian(V, F)
    V[7, 1] = np.inf
    with pytest.raises(ValueError, match=r"vertex v7 has a non-finite coordinate"):
        imseg.write("/tmp/never-written.off", V, F)


@pytest.mark.parametrize("kwargs,match", [
    ({"k": 0}, r"k takes `auto` or a positive number, not `0`"),
    ({"k": -3}, r"not `-3`"),
    ({"k": "many"}, r"not `many`"),
    ({"k": 2.5}, r"not `2.5`"),
    ({"k": 50}, r"k = 50 is larger than the band of 40 eigenvalues \(raise band\)"),
    ({"band": 0}, r"^band must be at least 1$"),
    ({"proxy_tol": 2.0}, r"^proxy_tol must be in \(0, 1\), not 2$"),
    ({"tol": -1.0}, r"^tol must be positive, not -1$"),
    ({"method": "kmeans", "prolongated_band": True}, r"^prolongated_band needs method parts$"),
    ({"method": "spectral"}, r"method must be one of 'parts', 'kmeans', not 'spectral'"),
    ({"mass": "lumped"}, r"mass must be one of 'voronoi', 'barycentric', not 'lumped'"),
    ({"decimator": 3}, r"decimator must be one of 'qem', 'meshopt', not 3"),
    ({"gap_rule": "largest"}, r"gap_rule must be one of 'default', 'absolute', 'relative'"),
    ({"embedding": "raw"}, r"embedding must be one of 'paper', 'scaled'"),
])
def test_bad_options(cat, kwargs, match):
    with pytest.raises(ValueError, match=match):
        imseg.segment(*cat, **kwargs)


def test_a_proxy_too_small_for_the_band():
    V, F = torus(n=80, m=40)
    with pytest.raises(ValueError, match=r"^proxy 10 cannot hold a band of 40 eigenvalues \(use at least 40\)$"):
        imseg.segment(V, F, proxy=10)
    with pytest.raises(ValueError, match=r"^proxy 10 cannot hold"):
        imseg.spectrum(V, F, proxy=10)


def test_bad_labels_for_evaluate_and_write(tmp_path):
    V, F = icosphere(1)
    good = np.zeros(len(F), dtype=np.int64)
    with pytest.raises(ValueError, match=r"pred has 3 labels, but the mesh has 80 faces"):
        imseg.evaluate(V, F, [0, 1, 2], [good])
    with pytest.raises(ValueError, match=r"truths\[1\] has 79 labels"):
        imseg.evaluate(V, F, good, [good, good[1:]])
    with pytest.raises(ValueError, match=r"truths is empty"):
        imseg.evaluate(V, F, good, [])
    bad = good.copy()
    bad[5] = -2
    with pytest.raises(ValueError, match=r"label -2 of face f5 is not a label"):
        imseg.write(tmp_path / "x.ply", V, F, face_labels=bad)
    with pytest.raises(ValueError, match=r"face labels can be written to .ply and .obj files only"):
        imseg.write(tmp_path / "x.off", V, F, face_labels=good)
    assert not list(tmp_path.iterdir()), "nothing written"


# ---- numerical faults: finite results or a named error ----------------------------------


def sliver_grid(n=16, eps=1e-7):
    h = 1.0 / n
    V = [(i * h, j * h, 0.0) for j in range(n + 1) for i in range(n + 1)]
    F = []
    for j in range(n):
        for i in range(n):
            m = len(V)
            V.append(((i + 0.5) * h, (j + eps) * h, 0.0))
            a, b, c, d = j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i
            F += [(a, b, m), (b, c, m), (c, d, m), (d, a, m)]
    return np.array(V), np.array(F)


def fan(n=10_000):
    a = 2 * np.pi * np.arange(n) / n
    V = np.vstack([[0, 0, 0.5], np.stack([np.cos(a), np.sin(a), np.zeros(n)], 1)])
    F = np.stack([np.zeros(n, int), 1 + np.arange(n), 1 + (np.arange(n) + 1) % n], 1)
    return V, F


@pytest.mark.parametrize("mesh", [sliver_grid, fan], ids=["slivers", "fan"])
def test_numerical_faults_give_finite_values_or_a_named_error(mesh):
    V, F = mesh()
    try:
        s = imseg.spectrum(V, F, band=10)
    except imseg.ConvergenceError as e:
        assert "mesh" in str(e) or "decimation" in str(e)
        return
    except ValueError as e:
        assert "mesh" in str(e) or "decimation" in str(e)
        return
    assert np.isfinite(s.eigenvalues).all() and (np.diff(s.eigenvalues) >= 0).all()
    assert (s.residuals <= 1e-6).all() and s.report["n_converged"] == 10


def test_convergence_error_is_a_runtime_error():
    assert issubclass(imseg.ConvergenceError, RuntimeError)
    assert not issubclass(imseg.ConvergenceError, ValueError)
    assert imseg.ConvergenceError.__module__ == "imseg"
