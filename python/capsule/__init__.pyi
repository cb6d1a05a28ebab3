from . import aero as aero, flight as flight, geometry as geometry, stability as stability, studies as studies
from ._results import Results as Results
from .aero import AeroTable as AeroTable, Solver as Solver
from .geometry import PART_NAMES as PART_NAMES, Mesh as Mesh, load_mesh as load_mesh, shape as shape, shapes as shapes

__version__: str

class InputError(ValueError):
    """Invalid input; the message names the value or file and what is wrong."""
