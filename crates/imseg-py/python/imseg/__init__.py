"""Segment triangle meshes into parts with Laplace-Beltrami eigenfunctions.

numpy arrays in and out, over the same Rust libraries as the ``imseg`` command line, which
give the same labels. The type stub (``__init__.pyi``) documents every function.
"""

from ._imseg import (
    ConvergenceError,
    __version__,
    clean,
    decimate,
    evaluate,
    laplacian,
    read,
    segment,
    spectrum,
    write,
)
from ._types import Level, Segmentation, Spectrum

__all__ = [
    "ConvergenceError",
    "Level",
    "Segmentation",
    "Spectrum",
    "__version__",
    "clean",
    "decimate",
    "evaluate",
    "laplacian",
    "read",
    "segment",
    "spectrum",
    "write",
]
