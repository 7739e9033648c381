"""dpdesign: certified control design for dynamically positioned ships.

Built from K.-P. W. Lindegaard, *Acceleration Feedback in Dynamic Positioning*,
PhD thesis, NTNU, 2003.  Equation numbers in docstrings refer to that thesis.

The library functions of :mod:`dpdesign.api` (``load_gains``, ``load_spec``, ``synthesise``,
``closed_loop_ss``, ``observer_ss``, ``export``, ...) are attributes of the package, loaded on
first use (PEP 562), so that ``import dpdesign`` (and the command line) loads no numerics.
"""

# first, before anything loads numpy: the same BLAS kernel and numpy SIMD paths on every x86-64 machine, so
# that a certificate decided at a borderline point is decided alike everywhere (dpdesign.core.kernels)
from dpdesign.core.kernels import pin_kernels

pin_kernels()

from dpdesign.core.lazy import lazy_attributes  # noqa: E402

__version__ = "0.1.0"

#: the names :mod:`dpdesign.api` offers as attributes of the package
API = ("load_gains", "load_spec", "synthesise", "closed_loop_ss", "observer_ss", "closed_loop_system",
       "observer_system", "export")


# imported by name at first use: every module imports ``dpdesign`` (for __version__), the API imports
# the pipelines, which only the top layer may do (pyproject.toml)
__getattr__, __dir__ = lazy_attributes(__name__, dict.fromkeys(API, "api"), globals())
