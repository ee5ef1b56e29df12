"""expwave: expansion of a granular gas into vacuum.

Goldshtein, Shapiro & Gutfinger, "Mechanics of collisional motion of granular
materials. Part 4. Expansion wave", J. Fluid Mech. (1996).

Variables are the paper's dimensionless ones, (7): density in units of the
initial density, pressure in units of the initial pressure, velocity in units
of the initial sound speed (u < 0 is motion toward the vacuum), h the
Lagrangian mass coordinate, t time. x = delta h and tau = 1 + delta t, (20).

Parts
-----
coefficients, beta_min
    The collision closure: (e, beta, kappa) -> gamma, delta, ...
"""
from . import _core
from .coefficients import KAPPA_SOLID_SPHERE, Coefficients, beta_min, coefficients

__version__ = _core.version

__all__ = ["__version__", "Coefficients", "coefficients", "beta_min",
           "KAPPA_SOLID_SPHERE"]
