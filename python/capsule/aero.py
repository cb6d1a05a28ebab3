"""capsule.aero: see help(capsule.aero) and docs/python.md."""
from . import _capsule

_ext = _capsule.aero
__doc__ = _ext.__doc__
__all__ = [n for n in dir(_ext) if not n.startswith("_")]
globals().update({n: getattr(_ext, n) for n in __all__})
