"""The API as documented: signatures and docstrings of the type stub equal the runtime's,
the defaults are the library's, inputs of every dtype and layout are accepted, and the
results have the documented types."""

import ast
import inspect
import pickle
from pathlib import Path

import numpy as np
import pytest

import imseg
from imseg import _imseg
from conftest import icosphere, torus

STUB = Path(imseg.__file__).with_name("__init__.pyi")
FUNCTIONS = ["read", "write", "segment", "spectrum", "laplacian", "decimate", "clean", "evaluate"]


def stub_functions():
    tree = ast.parse(STUB.read_text())
    return {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}


def test_the_stub_documents_every_function_as_it_is():
    stub = stub_functions()
    assert sorted(stub) == sorted(FUNCTIONS)
    assert sorted(set(imseg.__all__) - {"__version__"}) == sorted(FUNCTIONS + ["ConvergenceError", "Level", "Segmentation", "Spectrum"])
    for name in FUNCTIONS:
        runtime = inspect.signature(getattr(imseg, name))
        node = stub[name]
        args = node.args
        names = [a.arg for a in args.args] + [a.arg for a in args.kwonlyargs]
        assert names == list(runtime.parameters), name
        defaults = dict(zip([a.arg for a in args.args][len(args.args) - len(args.defaults):], args.defaults))
        defaults.update({a.arg: d for a, d in zip(args.kwonlyargs, args.kw_defaults) if d is not None})
        for p in runtime.parameters.values():
            if p.default is inspect.Parameter.empty:
                assert p.name not in defaults, (name, p.name)
            else:
                assert ast.literal_eval(defaults[p.name]) == p.default, (name, p.name)
            kind = "keyword-only" if p.kind is inspect.Parameter.KEYWORD_ONLY else "positional"
            stub_kind = "keyword-only" if p.name in [a.arg for a in args.kwonlyargs] else "positional"
            assert kind == stub_kind, (name, p.name)
        assert inspect.getdoc(getattr(imseg, name)) == ast.get_docstring(node), name
    classes = {n.name: n for n in ast.parse(STUB.read_text()).body if isinstance(n, ast.ClassDef)}
    assert inspect.getdoc(imseg.ConvergenceError) == ast.get_docstring(classes["ConvergenceError"])


def test_the_signature_defaults_are_the_librarys():
    defaults = _imseg._defaults()
    for name in FUNCTIONS:
        for p in inspect.signature(getattr(imseg, name)).parameters.values():
            if p.name in defaults:
                assert p.default == defaults[p.name], (name, p.name)


def test_the_defaults_are_what_the_call_uses():
    # Passing every documented default gives what passing none gives (the Rust defaults
    # behind the signature are the ones it shows).
    V, F = torus()
    sig = inspect.signature(imseg.segment)
    given = {p.name: p.default for p in sig.parameters.values() if p.default is not inspect.Parameter.empty}
    a, b = imseg.segment(V, F), imseg.segment(V, F, **given)
    np.testing.assert_array_equal(a.face_labels, b.face_labels)
    assert a.report["levels"] == b.report["levels"]
    sig = inspect.signature(imseg.spectrum)
    given = {p.name: p.default for p in sig.parameters.values() if p.default is not inspect.Parameter.empty}
    np.testing.assert_array_equal(imseg.spectrum(V, F).eigenvalues, imseg.spectrum(V, F, **given).eigenvalues)


@pytest.mark.parametrize("convert", [
    lambda V, F: (V, F),
    lambda V, F: (V.astype(np.float32), F),
    lambda V, F: (np.asfortranarray(V), np.asfortranarray(F)),
    lambda V, F: (V, F.astype(np.int32)),
    lambda V, F: (V, F.astype(np.uint16)),
    lambda V, F: (V, F.astype(np.uint64)),
    lambda V, F: (V.tolist(), F.tolist()),
    lambda V, F: (np.ascontiguousarray(np.hstack([V, V])[:, ::2]), F),  # strided view
    lambda V, F: (np.ascontiguousarray(V[::-1])[::-1], F),  # negative strides
], ids=["float64", "float32", "fortran", "int32", "uint16", "uint64", "lists", "strided", "reversed"])
def test_any_array_like_of_the_right_shape(convert):
    V, F = icosphere(2)
    V2, F2 = convert(V, F)
    labels = imseg.segment(V2, F2, k=4).face_labels
    # float32 vertices are read as the float64 values they hold.
    reference = imseg.segment(np.asarray(V2, dtype=np.float64), F, k=4).face_labels
    np.testing.assert_array_equal(labels, reference)


def test_integer_vertices_are_converted():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    V2, F2, report = imseg.clean(V, F)
    assert V2.dtype == np.float64 and report["faces_flipped"] == 0


def test_results_have_the_documented_types():
    V, F = torus()
    s = imseg.segment(V, F, k=4, hierarchy=True)
    assert isinstance(s, imseg.Segmentation)
    assert s.face_labels.dtype == np.int32 and s.face_labels.shape == (len(F),)
    assert s.vertex_labels.dtype == np.int32 and s.vertex_labels.shape == (len(V),)
    assert isinstance(s.k, int) and s.k in [lv.k for lv in s.levels]
    assert all(isinstance(lv, imseg.Level) for lv in s.levels) and len(s.levels) >= 2
    assert [lv.k for lv in s.levels] == sorted(lv.k for lv in s.levels)
    assert s.eigenvalues.dtype == np.float64 and s.band.shape == (40,)
    assert all(isinstance(c, tuple) and len(c) == 3 for c in s.candidates)
    assert isinstance(s.report, dict) and s.report["method"] == "parts"
    # Dataclasses: they pickle (process pools) and print without dumping arrays.
    again = pickle.loads(pickle.dumps(s))
    np.testing.assert_array_equal(again.face_labels, s.face_labels)
    assert "face_labels" not in repr(s) and "k=" in repr(s)
    sp = imseg.spectrum(V, F, band=6)
    assert isinstance(sp, imseg.Spectrum) and sp.eigenvalues.shape == (6,) and sp.residuals.shape == (6,)
    assert pickle.loads(pickle.dumps(sp)).report == sp.report


def test_vertex_labels_are_the_majority_of_their_faces():
    V, F = torus()
    V = np.vstack([V, [[10.0, 10.0, 10.0]]])  # a vertex no face uses
    s = imseg.segment(V, F, k=3)
    assert s.vertex_labels[-1] == -1
    for v in (0, 17, 300):
        labels = s.face_labels[(F == v).any(axis=1)]
        counts = np.bincount(labels)
        assert s.vertex_labels[v] == np.argmax(counts)


def test_clean_reports_the_index_maps():
    V, F = torus()
    V1 = np.vstack([[[7.0, 7.0, 7.0]], V])
    F1 = np.vstack([F + 1, [[1, 1, 2]]])  # a face repeating a vertex
    V2, F2, r = imseg.clean(V1, F1)
    assert r["n_input_vertices"] == len(V1) and r["n_input_faces"] == len(F1)
    assert r["unreferenced_vertices"] == 1 and r["repeated_index_faces"] == 1 and r["degenerate_faces"] == 1
    assert r["input_vertex"][0] == -1 and r["input_vertex"].dtype == np.int64
    np.testing.assert_array_equal(V2, V1[r["vertex_origin"]])
    np.testing.assert_array_equal(r["face_origin"], np.arange(len(F)))
    np.testing.assert_array_equal(r["input_vertex"][F1[r["face_origin"]]], F2)


def test_evaluate_of_labels_against_themselves(cli, tmp_path):
    V, F = torus()
    s = imseg.segment(V, F, k=4)
    one = np.zeros(len(F), dtype=np.int64)
    e = imseg.evaluate(V, F, s.face_labels, [s.face_labels, one])
    assert e["faces"] == len(F) and e["component_split"] is True and e["pred_segments"] == s.n_segments
    assert e["truths"][0]["rand_index_error"] == 0.0 and e["truths"][0]["segments"] == s.n_segments
    assert e["truths"][1]["rand_index_error"] > 0.1 and e["truths"][1]["cut_discrepancy"] is None
    # The CLI's eval on the same files.
    mesh, pred, t0, t1 = (tmp_path / n for n in ("t.off", "p.seg", "t0.seg", "t1.seg"))
    imseg.write(mesh, V, F)
    for path, labels in ((pred, s.face_labels), (t0, s.face_labels), (t1, one)):
        path.write_text("".join(f"{x}\n" for x in labels))
    import json

    report = json.loads(cli("eval", "--mesh", mesh, pred, t0, t1, "--json"))
    for row in report["truths"]:
        del row["file"]
    del report["mesh"], report["pred"]
    assert report == e
    assert imseg.evaluate(V, F, s.face_labels, np.vstack([one, one]), component_split=False)["component_split"] is False
