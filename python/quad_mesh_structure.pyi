# Type stubs of the compiled module quad_mesh_structure (python/quad_mesh_structure_module.cpp).
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

# (n, 3) floating-point vertex positions.
Vertices = npt.ArrayLike
# (m, 4) integer vertex indices per face, or a list of index lists (non-quads are reported).
Faces = Union[npt.ArrayLike, Sequence[Sequence[int]]]

def read_mesh(path: str, repair: bool = False) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
    """Reads an all-quad OFF, OBJ or PLY file; raises ValueError for a file the reader refuses."""

def stats(V: Vertices, F: Faces, feature_angle: Optional[float] = None) -> Dict[str, Any]:
    """The figures of `quad_mesh_structure stats --json`."""

def base_complex(V: Vertices, F: Faces, feature_angle: Optional[float] = None) -> npt.NDArray[np.int64]:
    """The base-complex patch id of every face."""

def separatrix_edges(V: Vertices, F: Faces, feature_angle: Optional[float] = None) -> npt.NDArray[np.int64]:
    """The patch-border edges as (k, 2) vertex index pairs."""

def q_helices(V: Vertices, F: Faces) -> List[Dict[str, Any]]:
    """The minimal q-helices: pitch, turn_length, length, winding_number, faces."""

def optimize(
    V: Vertices,
    F: Faces,
    *,
    progress: Optional[Callable[[int, int, int], Optional[bool]]] = None,
    repair: Optional[bool] = None,
    feature_angle: Optional[float] = None,
    allow_singularity_merges: Optional[bool] = None,
    collapse_quad_loops: Optional[bool] = None,
    smoothing_iterations: Optional[int] = None,
    seed: Optional[int] = None,
    max_operations: Optional[int] = None,
    face_loss_weight: Optional[float] = None,
    min_faces: Optional[int] = None,
    threads: Optional[int] = None,
    no_coarsening: Optional[bool] = None,
    unbounded: Optional[bool] = None,
    max_size_growth: Optional[float] = None,
    max_hausdorff: Optional[float] = None,
    min_face_ratio: Optional[float] = None,
    starts: Optional[int] = None,
    time_limit: Optional[float] = None,
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int64], Dict[str, Any]]:
    """Optimizes the base complex; returns (V2, F2, report), report as `optimize --json`."""
