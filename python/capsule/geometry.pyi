"""Meshes of capsules in body axes B (docs/notation.md), metres."""
from typing import Any

import numpy as np
import numpy.typing as npt

PART_NAMES: tuple[str, ...]

class Mesh:
    """A triangle mesh in body axes B, metres (x_B forward out of the heat shield)."""
    def __init__(self, vertices: npt.ArrayLike, triangles: npt.ArrayLike, parts: Any = None) -> None: ...
    @property
    def vertices(self) -> npt.NDArray[np.float64]:
        """(n, 3) positions, m, body axes: a read-only view (no copy)."""
    @property
    def triangles(self) -> npt.NDArray[np.uint32]:
        """(m, 3) vertex indices, outward: a read-only view (no copy)."""
    @property
    def parts(self) -> npt.NDArray[np.uint8]:
        """(m,) part codes, indices into PART_NAMES: a read-only view (no copy)."""
    @property
    def part_names(self) -> list[str]:
        """The part of each triangle by name."""
    @property
    def normals(self) -> npt.NDArray[np.float64]:
        """(m, 3) unit outward normals, body axes."""
    @property
    def areas(self) -> npt.NDArray[np.float64]:
        """(m,) triangle areas, m^2."""
    @property
    def centroids(self) -> npt.NDArray[np.float64]:
        """(m, 3) triangle centroids, m, body axes."""
    @property
    def num_vertices(self) -> int: ...
    @property
    def num_triangles(self) -> int: ...
    def part_counts(self) -> dict[str, int]:
        """Triangles per part name."""
    def bounds(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """(min, max) of the vertices, m, body axes."""
    def max_diameter_m(self) -> float:
        """The largest diameter normal to x_B, m."""
    def area_m2(self) -> float:
        """Surface area, m^2."""
    def volume_m3(self) -> float:
        """Enclosed volume, m^3 (negative if inward)."""
    def check(self) -> dict[str, Any]:
        """The checks of `capsule mesh check --json` (closed, manifold, ..., valid_solid)."""
    def warnings(self) -> list[str]:
        """What aero warns of for this surface (open, inside out, zero-area triangles)."""
    def repair(self) -> tuple["Mesh", dict[str, Any]]:
        """(repaired mesh, report), as `capsule mesh check --repair`."""
    def mass_properties(self, *, mass_kg: float | None = None, density: float | None = None,
                        shell: bool = False) -> dict[str, Any]:
        """mass_kg, center_of_mass_m, inertia_kgm2 (about the centre of mass), principal_moments_kgm2,
        principal_axes_B, of a uniform solid (density kg/m^3) or shell (kg/m^2)."""
    def write(self, path: str) -> None:
        """Writes .stl, .ply, .obj or .glb (metres); a failed write leaves no file."""

def load_mesh(path: str, units: str = "m", *, retag_parts: bool = False) -> Mesh:
    """Reads a mesh file in `units` (m, cm, mm, in, ft) into body axes, metres."""

def shape(name: str, *, segments: int | None = None, max_edge_m: float | None = None, **params: float) -> Mesh:
    """The mesh of a shape preset with its parameters (metres; degrees for names ending in _deg)."""

def shapes() -> dict[str, dict[str, Any]]:
    """The shape presets: name -> {description, parameters: keyword -> {default, description}}."""
