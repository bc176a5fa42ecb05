"""imseg.segment gives the labels and the report of `imseg segment`, face for face."""

import json

import numpy as np
import pytest

import imseg
from conftest import CAT, psb_models, require_psb


def cli_labels(cli, tmp_path, mesh, *flags):
    seg = tmp_path / "cli.seg"
    cli("segment", mesh, "--seg", seg, *flags)
    return np.array(seg.read_text().split(), dtype=np.int64)


def without_times(report):
    """The report less what differs between two runs (wall times) and the file name."""
    if isinstance(report, dict):
        return {
            k: without_times(v)
            for k, v in report.items()
            if "seconds" not in k and k not in ("timings", "file")
        }
    if isinstance(report, list):
        return [without_times(v) for v in report]
    return report


# (Python keywords, the same as command-line flags)
CAT_VARIANTS = [
    ({}, []),
    ({"k": 5}, ["-k", "5"]),
    ({"method": "kmeans"}, ["--method", "kmeans"]),
    ({"paper": True, "k": 5}, ["--paper", "-k", "5"]),
    ({"gap_rule": "relative", "method": "kmeans", "embedding": "scaled"},
     ["--gap-rule", "relative", "--method", "kmeans", "--embedding", "scaled"]),
    ({"mass": "barycentric", "band": 30, "proxy_tol": 1e-9}, ["--mass", "barycentric", "--band", "30", "--proxy-tol", "1e-9"]),
    ({"proxy": 1500, "proxy_threshold": 2000, "k": 6}, ["--proxy", "1500", "--proxy-threshold", "2000", "-k", "6"]),
    ({"full": True, "k": 4, "tol": 1e-8}, ["--full", "-k", "4", "--tol", "1e-8"]),
    ({"prolongated_band": True}, ["--prolongated-band"]),
    ({"weld": True, "reject_non_manifold": True}, ["--weld", "--reject-non-manifold"]),
]


@pytest.mark.parametrize("kwargs,flags", CAT_VARIANTS, ids=[" ".join(f) or "defaults" for _, f in CAT_VARIANTS])
def test_cat_labels_equal_the_cli(cli, tmp_path, cat, kwargs, flags):
    V, F = cat
    s = imseg.segment(V, F, **kwargs)
    expected = cli_labels(cli, tmp_path, CAT, *flags)
    assert s.face_labels.dtype == np.int32
    assert s.face_labels.shape == (len(F),)
    np.testing.assert_array_equal(s.face_labels, expected)


def test_the_report_is_the_cli_json(cli, cat):
    V, F = cat
    s = imseg.segment(V, F)
    report = json.loads(cli("segment", CAT, "--json"))
    assert s.report["file"] is None
    assert list(s.report) == list(report), "same keys in the same order"
    assert without_times(s.report) == without_times(report)
    assert s.k == report["chosen_k"]
    assert s.n_segments == report["levels"][0]["segments"]
    np.testing.assert_array_equal(s.band, report["band"])
    np.testing.assert_array_equal(s.eigenvalues, report["eigenvalues"])
    assert s.candidates == [(c["k"], c["gap"], c["score"]) for c in report["candidates"]]


def test_hierarchy_levels_equal_the_cli_files(cli, tmp_path, cat):
    V, F = cat
    s = imseg.segment(V, F, hierarchy=True)
    out = tmp_path / "levels"
    cli("segment", CAT, "--hierarchy", "--out", out)
    files = sorted(out.glob("cat.k*.seg"), key=lambda p: int(p.name.split(".k")[1].split(".")[0]))
    assert [lv.k for lv in s.levels] == [int(p.name.split(".k")[1].split(".")[0]) for p in files]
    for level, path in zip(s.levels, files):
        np.testing.assert_array_equal(level.face_labels, np.array(path.read_text().split(), dtype=np.int64))
    np.testing.assert_array_equal(s.face_labels, s.levels[0].face_labels)


def test_vertex_labels_equal_the_cli_vertex_labels(cli, tmp_path, cat):
    V, F = cat
    s = imseg.segment(V, F)
    path = tmp_path / "cat.vlabels"
    cli("segment", CAT, "--vertex-labels", path)
    expected = np.array(path.read_text().split(), dtype=np.int64)
    np.testing.assert_array_equal(s.vertex_labels, expected)


@pytest.mark.parametrize("mesh", psb_models() or [None], ids=lambda p: p.stem if p else "no-data")
def test_psb_dev_labels_equal_the_cli(cli, tmp_path, mesh):
    if mesh is None:
        require_psb()
    V, F = imseg.read(mesh)
    s = imseg.segment(V, F)
    np.testing.assert_array_equal(s.face_labels, cli_labels(cli, tmp_path, mesh))


def test_psb_kmeans_labels_and_report_equal_the_cli(cli, tmp_path):
    require_psb()
    mesh = psb_models()[0]
    V, F = imseg.read(mesh)
    s = imseg.segment(V, F, method="kmeans", k=6)
    np.testing.assert_array_equal(s.face_labels, cli_labels(cli, tmp_path, mesh, "--method", "kmeans", "-k", "6"))
    report = json.loads(cli("segment", mesh, "--json", "--method", "kmeans", "-k", "6"))
    assert without_times(s.report) == without_times(report)


def test_an_stl_file_needs_weld_as_the_cli_welds_it(cli, tmp_path, cat):
    import warnings

    V, F = cat
    stl = tmp_path / "cat.stl"
    imseg.write(stl, V, F)
    V2, F2 = imseg.read(stl)  # three corners per triangle, as the file holds them
    with pytest.warns(UserWarning, match=r"in several pieces; \d+ of \d+ vertices share their position .* weld=True joins them"):
        imseg.segment(V2, F2, k=4, band=12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = imseg.segment(V2, F2, weld=True)
    np.testing.assert_array_equal(s.face_labels, cli_labels(cli, tmp_path, stl))
