"""imseg.laplacian against scipy's eigsh, the operator identities, imseg.decimate's
prolongation, imseg.spectrum's vectors, and the ImportError without scipy."""

import sys

import numpy as np
import pytest

import imseg
from conftest import icosphere, torus

scipy = pytest.importorskip("scipy", reason="scipy is the optional dependency these tests are about")
import scipy.sparse  # noqa: E402
import scipy.sparse.linalg  # noqa: E402


@pytest.fixture(scope="module")
def sphere():
    return icosphere(3)  # 642 vertices


def test_laplacian_agrees_with_eigsh_on_a_sphere(sphere):
    V, F = sphere
    L, M = imseg.laplacian(V, F)
    assert isinstance(L, scipy.sparse.csr_matrix) and isinstance(M, scipy.sparse.csr_matrix)
    assert L.shape == M.shape == (len(V), len(V))
    # scipy's shift-invert Lanczos (ARPACK) on the same pencil, solved tightly.
    ref = np.sort(scipy.sparse.linalg.eigsh(L, k=12, M=M, sigma=-1e-3, which="LM", tol=1e-14)[0])
    ours = imseg.spectrum(V, F, band=12, full=True).eigenvalues
    assert abs(ours[0]) < 1e-8 and abs(ref[0]) < 1e-8, "the constants: eigenvalue 0"
    np.testing.assert_allclose(ours[1:], ref[1:], rtol=1e-8)
    # The sphere's spectrum l(l+1): 2 (three times), then 6 (five times), within the mesh's
    # discretization error.
    np.testing.assert_allclose(ours[1:4], 2.0, rtol=0.02)
    np.testing.assert_allclose(ours[4:9], 6.0, rtol=0.03)


def test_operator_identities(sphere):
    V, F = sphere
    for mass in ("voronoi", "barycentric"):
        L, M = imseg.laplacian(V, F, mass=mass)
        assert abs(L - L.T).max() < 1e-12, "symmetric"
        assert np.abs(L @ np.ones(len(V))).max() < 1e-10, "L 1 = 0"
        assert L.nnz == len(V) + 2 * (len(F) * 3 // 2), "nnz = V + 2E"
        assert (M.diagonal() > 0).all() and M.nnz == len(V), "diagonal, positive"
        area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1).sum()
        assert M.sum() == pytest.approx(area, rel=1e-12), "sum of masses = area"


def test_a_vertex_no_face_uses_is_refused_by_laplacian(sphere):
    V, F = sphere
    V = np.vstack([V, [[5.0, 5.0, 5.0]]])
    with pytest.raises(ValueError, match=r"vertex v642 has zero mass"):
        imseg.laplacian(V, F)


def test_decimate_gives_a_prolongation(sphere):
    V, F = torus(n=60, m=24)
    V2, F2, P = imseg.decimate(V, F, 300)
    assert len(V2) <= 300 and F2.dtype == np.int64 and V2.dtype == np.float64
    assert isinstance(P, scipy.sparse.csr_matrix) and P.shape == (len(V), len(V2))
    np.testing.assert_allclose(np.asarray(P.sum(axis=1)).ravel(), 1.0, atol=1e-12)
    assert (P.data >= -1e-12).all(), "barycentric coordinates"
    # A linear function on the coarse mesh carried to the fine one stays near it.
    err = np.abs(P @ V2[:, 2] - V[:, 2]).max()
    assert err < 0.1


def test_decimate_rows_follow_the_input_vertices():
    V, F = torus(n=60, m=24)
    # An unused vertex in front: cleaning drops it, its row of P is empty.
    V1 = np.vstack([[[9.0, 9.0, 9.0]], V])
    F1 = F + 1
    V2, F2, P = imseg.decimate(V1, F1, 300)
    assert P.shape == (len(V1), len(V2))
    assert P[0].nnz == 0
    _, _, Q = imseg.decimate(V, F, 300)
    assert abs(P[1:] - Q).max() == 0


def test_spectrum_vectors_at_full_resolution():
    V, F = torus(n=80, m=40)  # 3200 vertices: above the proxy threshold
    s = imseg.spectrum(V, F, band=8, vectors=True)
    assert s.report["proxy"] is not None
    X = s.eigenvectors
    assert X.shape == (len(V), 8) and X.dtype == np.float64
    _, M = imseg.laplacian(V, F)
    G = X.T @ (M @ X)
    # Prolongated from the proxy: close to M-orthonormal, not exactly.
    np.testing.assert_allclose(G, np.eye(8), atol=0.05)
    full = imseg.spectrum(V, F, band=8, full=True, vectors=True)
    G = full.eigenvectors.T @ (M @ full.eigenvectors)
    np.testing.assert_allclose(G, np.eye(8), atol=1e-8)
    assert imseg.spectrum(V, F, band=8).eigenvectors is None


def test_spectrum_vectors_have_nan_rows_for_dropped_vertices(sphere):
    V, F = sphere
    V1 = np.vstack([V, [[3.0, 0.0, 0.0]]])
    s = imseg.spectrum(V1, F, band=6, vectors=True)
    assert s.eigenvectors.shape == (len(V1), 6)
    assert np.isnan(s.eigenvectors[-1]).all() and np.isfinite(s.eigenvectors[:-1]).all()


def test_without_scipy_laplacian_says_what_to_install(sphere, monkeypatch):
    V, F = sphere
    # None in sys.modules makes `import scipy.sparse` fail, as when scipy is not installed.
    monkeypatch.setitem(sys.modules, "scipy.sparse", None)
    with pytest.raises(ImportError, match=r"imseg.laplacian needs scipy.*pip install scipy"):
        imseg.laplacian(V, F)
    with pytest.raises(ImportError, match=r"imseg.decimate needs scipy"):
        imseg.decimate(V, F, 100)
    # Everything else works without it.
    assert imseg.spectrum(V, F, band=4, full=True).eigenvalues.shape == (4,)
