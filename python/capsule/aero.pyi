"""Static hypersonic aerodynamics by the modified-Newtonian panel method."""
from typing import Any

import numpy as np
import numpy.typing as npt

from ._results import Results
from .geometry import Mesh

class AeroTable:
    """An aerodynamic table over (Mach, alpha, beta), multilinear between grid points."""
    @staticmethod
    def read(path: str) -> "AeroTable":
        """Reads the CSV of `capsule aero --table`, or DAVE-ML."""
    def write(self, path: str) -> None:
        """Writes the documented CSV."""
    @property
    def mach(self) -> npt.NDArray[np.float64]: ...
    @property
    def alpha_deg(self) -> npt.NDArray[np.float64]: ...
    @property
    def beta_deg(self) -> npt.NDArray[np.float64]: ...
    @property
    def ref_area_m2(self) -> float: ...
    @property
    def ref_length_m(self) -> float: ...
    @property
    def cg_m(self) -> npt.NDArray[np.float64]: ...
    def values(self, coefficient: str, part: str = "total") -> npt.NDArray[np.float64]:
        """The grid values of one coefficient: an array (mach, alpha, beta)."""
    def lookup(self, mach: float, alpha_deg: float, beta_deg: float = 0.0) -> dict[str, Any]:
        """The total's coefficients interpolated at one point."""

class Solver:
    """The modified-Newtonian panel solver of one mesh: built once, queried many times."""
    def __init__(self, mesh: Mesh, shadow: str = "centroid") -> None: ...
    @property
    def num_panels(self) -> int: ...
    @property
    def panels(self) -> dict[str, npt.NDArray[Any]]:
        """centroid_B, normal_B, area_m2, part, triangle: read-only views (no copy)."""
    def coefficients(self, alpha_deg: npt.ArrayLike, beta_deg: npt.ArrayLike = 0.0, *,
                     mach: npt.ArrayLike | None = None, cg_m: npt.ArrayLike | None = None,
                     ref_area_m2: float | None = None, ref_length_m: float | None = None,
                     case: str | None = None, gamma: float | None = None, cp_max: str | None = None,
                     leeward: str = "zero") -> Results:
        """Coefficients over attitudes (x Mach numbers x CGs), keyed as `capsule aero --json`."""
    def panel_cp(self, alpha_deg: float, beta_deg: float = 0.0, *, mach: float | None = None,
                 case: str | None = None, gamma: float | None = None, cp_max: str | None = None,
                 leeward: str = "zero") -> dict[str, Any]:
        """Per-triangle cp and wetted_fraction at one attitude, in the mesh's order."""
    def trim(self, *, mach: float | None = None, cg_m: npt.ArrayLike | None = None,
             ref_area_m2: float | None = None, ref_length_m: float | None = None, case: str | None = None,
             beta_deg: float = 0.0, alpha_range_deg: tuple[float, float] = (-60.0, 60.0),
             gamma: float | None = None, cp_max: str | None = None, leeward: str = "zero") -> list[dict[str, Any]]:
        """Every trim in alpha_range_deg, with the keys of `capsule trim --json`'s trims."""
    def derivatives(self, alpha_deg: npt.ArrayLike, beta_deg: npt.ArrayLike = 0.0, *, mach: float | None = None,
                    cg_m: npt.ArrayLike | None = None, ref_area_m2: float | None = None,
                    ref_length_m: float | None = None, case: str | None = None, step_deg: float = 0.5,
                    gamma: float | None = None, cp_max: str | None = None, leeward: str = "zero") -> Results:
        """Static derivatives per rad at each attitude, as `capsule aero --derivatives`."""
    def table(self, mach: npt.ArrayLike, alpha_deg: npt.ArrayLike, beta_deg: npt.ArrayLike = 0.0, *,
              cg_m: npt.ArrayLike | None = None, ref_area_m2: float | None = None,
              ref_length_m: float | None = None, case: str | None = None, gamma: float | None = None,
              cp_max: str | None = None, leeward: str = "zero") -> AeroTable:
        """The aerodynamic table over the given axes, as `capsule aero --table`."""

def cases() -> list[str]:
    """The named cases."""

def case(name: str) -> dict[str, Any]:
    """A named case's mach, gamma, cp_max_law, ref_area_m2, ref_length_m, cg_m."""

def cp_max(mach: float, gamma: float = 1.4, law: str = "modified") -> float:
    """Cp_max of the (modified) Newtonian law."""
