"""The results of imseg.segment and imseg.spectrum: plain dataclasses, so that they print,
compare and pickle (a ProcessPoolExecutor sends them between processes)."""

from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np


@dataclass(frozen=True)
class Level:
    """One labelling: the only one, or one level of a hierarchy."""

    k: int
    """The number of segments asked (k-means clusters, or the level of the merges)."""
    n_segments: int
    """Segments found (after splitting labels across components and merging islands)."""
    face_labels: np.ndarray = field(repr=False)
    """int32, one label per input face, 0 .. n_segments - 1."""
    vertex_labels: np.ndarray = field(repr=False)
    """int32, one label per input vertex (the label most of its faces carry, ties to the
    smallest; -1 for a vertex no face uses)."""
    segment_sizes: List[int] = field(repr=False)
    """Faces per segment of the clean mesh."""


@dataclass(frozen=True)
class Segmentation:
    """What imseg.segment found."""

    face_labels: np.ndarray = field(repr=False)
    """int32, one label per input face (the first level's with hierarchy=True)."""
    vertex_labels: np.ndarray = field(repr=False)
    """int32, one label per input vertex, -1 for a vertex no face uses."""
    k: int
    """The k of face_labels."""
    n_segments: int
    """Segments in face_labels."""
    eigenvalues: np.ndarray = field(repr=False)
    """float64: the full-resolution eigenvalues behind the embedding, ascending."""
    band: np.ndarray = field(repr=False)
    """float64: the band's eigenvalues (on the proxy for large meshes), ascending."""
    candidates: List[Tuple[int, float, float]] = field(repr=False)
    """Gap candidates, best first: (k, gap, score)."""
    report: Dict[str, Any] = field(repr=False)
    """The dict ``imseg segment --json`` prints (file None)."""
    levels: List[Level] = field(repr=False)
    """One Level per hierarchy level (increasing k), or just the one."""


@dataclass(frozen=True)
class Spectrum:
    """What imseg.spectrum found."""

    eigenvalues: np.ndarray
    """float64, ascending."""
    residuals: np.ndarray = field(repr=False)
    """float64: each pair's residual on the mesh it was solved on."""
    candidates: List[Tuple[int, float, float]] = field(repr=False)
    """The ten best gap candidates for k in [2, 20]: (k, gap, score)."""
    report: Dict[str, Any] = field(repr=False)
    """The dict ``imseg spectrum --json`` prints (file None)."""
    eigenvectors: Optional[np.ndarray] = field(default=None, repr=False)
    """float64 (n, band) at full resolution in the input's vertex order, with vectors=True."""
