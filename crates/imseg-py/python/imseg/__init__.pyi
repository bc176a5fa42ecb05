"""Segment triangle meshes into parts with Laplace-Beltrami eigenfunctions.

numpy arrays in and out, over the same Rust libraries as the ``imseg`` command line, which
give the same labels. Vertices are any (n, 3) float32/float64 array-like, faces any (m, 3)
integer array-like (C or Fortran order): a trimesh ``Trimesh``'s ``.vertices`` and
``.faces`` work as they are. Every function releases the GIL while it computes.
"""

import os
from typing import Any, Dict, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import scipy.sparse
from numpy.typing import ArrayLike, NDArray

from ._types import Level as Level
from ._types import Segmentation as Segmentation
from ._types import Spectrum as Spectrum

__version__: str

Mass = Literal["voronoi", "barycentric"]
Decimator = Literal["qem", "meshopt"]

class ConvergenceError(RuntimeError):
    """A numerical computation failed: an eigen-solve did not converge or a factorization
    broke down. The input was valid; the message names the stage and the mesh (proxy or
    full).
    """

def read(path: Union[str, "os.PathLike[str]"]) -> Tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Reads a triangle mesh: OBJ, OFF, PLY (ASCII or binary) or STL, optionally gzip-compressed
    (`.gz`), the format told by the file name as `imseg` does.

    Returns `(vertices, faces)`: an `(n, 3)` float64 array of positions and an `(m, 3)` int64
    array of vertex indices, polygons fan-triangulated, everything in file order and nothing
    cleaned (STL files repeat every corner: pass `weld=True` to `segment`, as the command
    line does for STL). Raises `FileNotFoundError` or `OSError` when the file cannot be read,
    `ValueError` naming the file and line (or byte offset) when it is not a valid mesh.
    """
    ...

def write(
    path: Union[str, "os.PathLike[str]"],
    vertices: ArrayLike,
    faces: ArrayLike,
    face_labels: Optional[ArrayLike] = None,
) -> None:
    """Writes a triangle mesh in the format its file name says (`.obj`, `.off`, `.ply`, `.stl`,
    optionally followed by `.gz`), atomically: the file appears complete or not at all.

    With `face_labels` (one integer per face), a `.ply` file gets per-face colours and an
    integer `label` property (as `imseg segment --ply` writes) and an `.obj` file one group
    `segment_<label>` per label (as `--obj-groups`); OFF and STL hold no labels. Raises
    `ValueError` for bad arrays or an unknown extension, `OSError` when the file cannot be
    written.
    """
    ...

def segment(
    vertices: ArrayLike,
    faces: ArrayLike,
    k: Union[int, Literal["auto"]] = "auto",
    *,
    proxy: int = 2000,
    proxy_threshold: int = 3000,
    band: int = 40,
    mass: Mass = "voronoi",
    paper: bool = False,
    hierarchy: bool = False,
    method: Literal["parts", "kmeans"] = "parts",
    prolongated_band: bool = False,
    full: bool = False,
    decimator: Decimator = "qem",
    proxy_tol: float = 1e-07,
    gap_rule: Literal["default", "absolute", "relative"] = "default",
    embedding: Literal["paper", "scaled"] = "paper",
    tol: float = 1e-06,
    weld: bool = False,
    reject_non_manifold: bool = False,
) -> Segmentation:
    """Segments a triangle mesh into parts, as `imseg segment` does.

    vertices: (n, 3) float array; faces: (m, 3) integer array (any array-like, e.g. a
    trimesh Trimesh's .vertices and .faces). The mesh is cleaned first as the command line
    cleans a file (degenerate and duplicate faces dropped, non-manifold edges and vertices
    split unless reject_non_manifold, orientation made consistent; weld=True also joins
    vertices with equal coordinates), and the labels come back in the input's numbering.

    k is "auto" or the number of segments. The other keywords are the options of
    `imseg segment` under the same names (underscores for dashes): method ("parts" or
    "kmeans"), paper, prolongated_band, hierarchy, band, mass ("voronoi" or "barycentric"),
    proxy, proxy_threshold, full, decimator ("qem" or "meshopt"), proxy_tol, gap_rule
    ("default", "absolute" or "relative"), embedding ("paper" or "scaled"), tol, weld and
    reject_non_manifold.

    Returns a Segmentation: face_labels and vertex_labels (int32, one per input face and
    vertex; -1 for a vertex no face uses), k, n_segments, eigenvalues, band, candidates
    (a list of (k, gap, score)), report (the dict `imseg segment --json` prints) and levels
    (one Level per hierarchy level, the first being face_labels').

    Raises ValueError for bad arrays, options or meshes (naming the face, vertex or edge)
    and ConvergenceError when an eigen-solve fails. The GIL is released while it runs.
    """
    ...

def spectrum(
    vertices: ArrayLike,
    faces: ArrayLike,
    band: int = 40,
    *,
    full: bool = False,
    mass: Mass = "voronoi",
    operator: Literal["generalized", "paper", "combinatorial"] = "generalized",
    vectors: bool = False,
    proxy: int = 2000,
    proxy_threshold: int = 3000,
    proxy_tol: float = 1e-07,
    decimator: Decimator = "qem",
    weld: bool = False,
    reject_non_manifold: bool = False,
) -> Spectrum:
    """The lowest eigenvalues of the Laplace-Beltrami operator, L x = lambda M x, as
    `imseg spectrum` computes them: on a proxy decimated to `proxy` vertices for meshes of
    more than `proxy_threshold` vertices (full=True: on the mesh itself). The mesh is
    cleaned first, as for segment.

    band is the number of eigenvalues; mass is "voronoi" or "barycentric"; operator is
    "generalized" (L x = lambda M x), "paper" (the paper's symmetrized M^-1 L) or
    "combinatorial" (D - A); proxy_tol, decimator, weld and reject_non_manifold are as for
    segment.

    Returns a Spectrum: eigenvalues and residuals (float64, ascending), candidates (a list
    of (k, gap, score)), report (the dict `imseg spectrum --json` prints) and, with
    vectors=True, eigenvectors: an (n, band) float64 array at full resolution in the input's
    vertex order (carried from the proxy by the prolongation when one was used; NaN rows for
    vertices cleaning dropped), else None.
    """
    ...

def laplacian(
    vertices: ArrayLike, faces: ArrayLike, mass: Mass = "voronoi"
) -> Tuple["scipy.sparse.csr_matrix", "scipy.sparse.csr_matrix"]:
    """The cotangent stiffness matrix L and the lumped mass matrix M of the mesh as given
    (no cleaning: rows and columns are the input's vertices), both n by n
    scipy.sparse.csr_matrix.

    L is symmetric positive semi-definite with L @ 1 = 0: L_ij = -(cot a + cot b) / 2 on an
    edge, the negated row sum on the diagonal (minus libigl's cotmatrix). M is diagonal with
    the mixed Voronoi (mass="voronoi", libigl's MASSMATRIX_TYPE_VORONOI) or barycentric
    areas. The band of `spectrum` solves L x = lambda M x.

    Raises ImportError when scipy is missing and ValueError for bad arrays or a vertex no
    face uses (its mass would be zero).
    """
    ...

def decimate(
    vertices: ArrayLike,
    faces: ArrayLike,
    target: int,
    *,
    decimator: Decimator = "qem",
    weld: bool = False,
    reject_non_manifold: bool = False,
) -> Tuple[NDArray[np.float64], NDArray[np.int64], "scipy.sparse.csr_matrix"]:
    """Decimates the mesh to at most `target` vertices with the proxy decimator of `segment`
    (Garland-Heckbert quadric edge collapse, or decimator="meshopt"), after cleaning it as
    segment does.

    Returns (vertices, faces, P): the coarse (n2, 3) float64 positions, (m2, 3) int64 faces
    and the prolongation P, an n by n2 scipy.sparse.csr_matrix whose row i holds the
    barycentric coordinates of input vertex i's closest point on the coarse surface (an empty
    row for a vertex cleaning dropped): a coarse function f becomes P @ f on the input.
    A target that cannot be met is not an error: the result is as small as the mesh allows.

    Raises ImportError when scipy is missing and ValueError for bad arrays or meshes.
    """
    ...

def clean(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    weld: bool = False,
    reject_non_manifold: bool = False,
) -> Tuple[NDArray[np.float64], NDArray[np.int64], Dict[str, Any]]:
    """Cleans a triangle mesh as segment, spectrum and decimate do before they start: faces
    that repeat a vertex or have (near) zero area and duplicate faces are dropped, edges of
    more than two faces and vertices whose faces form several fans are split (or, with
    reject_non_manifold=True, refused with a ValueError naming the edge or vertex), every
    component is oriented consistently (closed ones outwards), unreferenced vertices are
    dropped; weld=True first joins vertices with exactly equal coordinates.

    Returns (vertices, faces, report): the clean (n2, 3) float64 positions and (m2, 3)
    int64 faces, and a dict counting every repair (n_input_vertices, n_input_faces,
    welded_vertices, degenerate_faces, repeated_index_faces, zero_area_faces,
    duplicate_faces, unreferenced_vertices, non_manifold_edges_split,
    non_manifold_vertices_split, vertices_added, faces_flipped, components_reversed) with
    the index maps as int64 arrays: vertex_origin (the input vertex of each clean vertex),
    input_vertex (the clean vertex of each input vertex, -1 when dropped) and face_origin
    (the input face of each clean face).

    Raises ValueError for bad arrays, a non-orientable component (a Moebius strip) or a mesh
    with no face left.
    """
    ...

def evaluate(
    vertices: ArrayLike,
    faces: ArrayLike,
    pred: ArrayLike,
    truths: Union[Sequence[ArrayLike], ArrayLike],
    *,
    component_split: bool = True,
) -> Dict[str, Any]:
    """The Princeton Segmentation Benchmark metrics of predicted face labels against one or
    more ground truths, as `imseg eval` computes them: 1 - Rand Index, Hamming distance (with
    its missing and false-alarm rates Rm, Rf), GCE, LCE and Cut Discrepancy.

    vertices and faces are the mesh as the labels number its faces (no cleaning: a PSB .seg
    file has one label per face of the .off); pred is one integer label per face and truths
    a list of such label arrays (or a 2-D array, one truth per row). With component_split
    (the benchmark's preprocessing), each predicted segment is first split into its
    face-connected pieces.

    Returns the dict `imseg eval --json` prints, without file names: faces, pred_segments,
    component_split, truths (per truth: the seven metrics and its segment count) and mean
    (Cut Discrepancy None where undefined). Raises ValueError for bad arrays or labels.
    """
    ...
