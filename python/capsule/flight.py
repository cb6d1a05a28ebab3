"""capsule.flight: see help(capsule.flight) and docs/python.md."""
from . import _capsule

_ext = _capsule.flight
__doc__ = _ext.__doc__
__all__ = [n for n in dir(_ext) if not n.startswith("_")]
globals().update({n: getattr(_ext, n) for n in __all__})
