"""Compatibility module: the navigation run now lives in the package `ncu.nav`
(navigator, measurement models, gate, smoother, evaluation); this name re-exports it
for existing callers."""

from ncu.linalg import gauss_jordan_inv  # noqa: F401  (the navigator's default inverse)
from ncu.nav import *  # noqa: F403
from ncu.nav import __all__  # noqa: F401
