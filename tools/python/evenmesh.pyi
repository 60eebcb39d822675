"""evenmesh: parallel remeshing with every edge length inside [emin, emax] (type stub)."""

from typing import Any, Callable, Literal, Optional

import numpy as np
import numpy.typing as npt

__version__: str

class MeshError(ValueError):
    """The mesh is not an oriented 2-manifold. `defects`: counts and first ids of each defect."""

    defects: Optional[dict[str, Any]]

class Cancelled(Exception):
    """The progress callback returned False; nothing was returned."""

Positions = npt.NDArray[np.float64]  # (n, 3)
Faces = npt.NDArray[np.int32]  # (m, 3), 0-based vertex indices

def read(path: str) -> tuple[Positions, Faces]:
    """Reads an OBJ, PLY, OFF or STL file. OSError for a missing or malformed file."""

def write(path: str, V: npt.ArrayLike, F: npt.ArrayLike, *, binary: bool = True) -> None:
    """Writes a triangle mesh; the format follows the extension; never leaves half a file."""

def info(V: npt.ArrayLike, F: npt.ArrayLike) -> dict[str, Any]:
    """The keys of `evenmesh info --json`; describes non-manifold meshes instead of raising."""

def remesh(
    V: npt.ArrayLike,
    F: npt.ArrayLike,
    *,
    emin: float,
    emax: float,
    relative_to: Optional[Literal["mean-edge", "bbox-diagonal"]] = None,
    iterations: int = 100,
    max_extra_iterations: int = 50,
    rings: int = 2,
    relax_period: int = 0,
    threads: int = 0,
    feature_angle: Optional[float] = 60.0,  # None: detect no creases
    repair: bool = False,
    keep_narrow_components: bool = False,
    free_max_offset: float = 0.25,  # times emin; 0: the free mode unbounded
    valence_sectors: bool = False,
    max_vertices: int = 0,
    distance_samples: int = 100000,
    progress: Optional[Callable[[dict[str, Any]], Optional[bool]]] = None,
) -> tuple[Positions, Faces, dict[str, Any]]:
    """Remeshes so that every edge length lies in [emin, emax]; returns (V, F, report)."""

Offsets = npt.NDArray[np.int64]  # (polygons + 1,): polygon k is indices[offsets[k]:offsets[k + 1]]
Indices = npt.NDArray[np.uint32]

def dual(
    V: npt.ArrayLike,
    F: npt.ArrayLike,
    *,
    placement: Literal["centroid", "circumcenter"] = "centroid",
    boundary: Literal["omit", "close"] = "omit",
    lj: bool = False,
    epsilon: float = 10.1,
    sigma: float = 0.9,
    cutoff: float = 2.5,
    no_cutoff: bool = False,
    scale: Optional[float] = None,
    reference_mean_edge: Optional[float] = None,
    reference_edge: float = 2.25,
    threads: int = 0,
) -> tuple[Positions, tuple[Offsets, Indices], dict[str, Any]]:
    """The dual polygon mesh; with lj=True, report['lj']['potential'] holds the per-atom potential."""
