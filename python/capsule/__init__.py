"""capsule: hypersonic aerodynamics and flight dynamics of blunt re-entry capsules.

The library of the `capsule` program, from Python, with numpy arrays in and out (docs/python.md).
SI units inside and in every keyword (alpha_deg and other names ending in _deg are degrees, as
on the command line); body axes B: origin at the heat-shield apex, x_B forward out of the heat
shield, moments positive nose-up (docs/notation.md).

Areas: capsule.geometry (meshes), capsule.aero (static aerodynamics), capsule.stability
(afterbody models, dynamic derivatives, the virtual wind tunnel), capsule.flight (atmospheres,
trajectories, pitch motion) and capsule.studies (database and what-if runs from a case). The
names used most are here at the top level:

    >>> import capsule
    >>> mesh = capsule.shape("gemini")
    >>> solver = capsule.Solver(mesh)
    >>> r = solver.coefficients(range(0, 31, 5), case="gemini", mach=20)
    >>> r["Cm"]
"""
from . import _capsule
from . import aero, flight, geometry, stability, studies
from ._capsule import InputError, __version__
from ._results import Results
from .aero import AeroTable, Solver
from .geometry import PART_NAMES, Mesh, load_mesh, shape, shapes

__all__ = ["InputError", "Results", "Mesh", "PART_NAMES", "load_mesh", "shape", "shapes", "Solver", "AeroTable",
           "geometry", "aero", "stability", "flight", "studies", "__version__"]
