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
simulate, Solution, load
    The Lagrangian finite-volume solver of (8), the reference solution.
dsmc, dsmc_homogeneous, ParticleSolution, HomogeneousCooling
    The particle simulation (DSMC) of the same gas, the test of the model.
md, MDSolution, md_homogeneous, MDHomogeneous
    Event-driven molecular dynamics of inelastic rough hard spheres: the
    expanding column and the periodic box (module ``md``), the particles
    without the Boltzmann assumptions.
coefficients(..., solid_fraction=), g0, dense_eos, dense_isentrope,
dense_escape_speed, dense_rarefaction
    The dense (Enskog) gas: contact value, equation of state, sound speed,
    sink, the isentrope and the centred rarefaction (module ``dense``).
transport, Transport
    Navier-Stokes transport coefficients of the dilute gas of smooth and
    of rough inelastic hard spheres (module ``transport``).
rough_hcs, RoughHCS
    The homogeneous cooling state of rough spheres in the leading Sonine
    (cumulant) approximation (module ``rough``).
rotation_exchange, two_temperature_cooling
    Two temperatures: the exchange of energy between translation and
    rotation and its dissipation, pointwise and in the homogeneous gas
    (module ``rotation``).
velocity, density, density_simple, pressure, terminal_velocity, classical,
head, tail, wave_head
    The paper's analytic solution as NumPy ufuncs (module ``analytic``).
Scene, SceneResult
    A scene in SI units, answered by the cheapest model that meets rtol.
density_curve, velocity_curve, x_max, escape, composite_energy, ...
    Its characteristic curves and integral quantities (the composite
    formula's, at delta = 1).
terminal, terminal_history, Terminal, History
    The model's own terminal quantities and energy history for any
    (gamma, delta), from a shipped table of solver runs.
sweep, ensemble, ensemble_stats, SweepError
    A callable over a grid of parameters on threads, processes or Dask;
    mean and standard error over seeded replicas (module ``sweep``).

Not imported here: the subpackage ``expwave.report`` (``python -m expwave
report``, ``make report``): the paper's formulas held against the solver
(``expwave.report.analyses``), the figures, their style and captions, and the
particle and finite-layer studies. It alone needs Matplotlib.
"""
from . import _core
from .coefficients import KAPPA_SOLID_SPHERE, Coefficients, beta_min, coefficients
from .coefficients import DenseCoefficients
from . import dense
from .dense import (G0_FORMS, SOLID_FRACTION_MAX, DenseEOS, DenseState, dense_eos,
                    dense_escape_speed, dense_isentrope, dense_rarefaction, g0)
from ._archive import load
from .solver import Solution, simulate
from .errors import AccuracyWarning, ClosureWarning, errstate, geterr
from .errors import DensityWarning, GravityWarning, KnudsenWarning
from .dsmc import HomogeneousCooling, ParticleSolution, dsmc, dsmc_homogeneous
from .hybrid import HybridSolution, hybrid
from .md import MDHomogeneous, MDSolution, md, md_homogeneous
from . import analytic
from .analytic import (ENERGY_FACTOR_SMOOTH, Escape, approx_energy, classical,
                       composite_energy, composite_momentum, density,
                       density_curve, density_simple, energy_factor, escape,
                       head, paper_energy, pressure, swept_energy, tail,
                       terminal_velocity, velocity, velocity_curve, wave_head,
                       x_max)
from .sweep import SweepError, ensemble, ensemble_stats, sweep

from .tables import History, Terminal, terminal, terminal_history
from .transport import Transport, transport
from .rough import ROUGH_HCS_CUMULANT_MAX, RoughHCS, rough_hcs
from .rotation import (ROTATION_G, ROTATION_RELAX_MAX, RotationExchange,
                       TwoTemperatureCooling, rotation_exchange, two_temperature_cooling)

__version__ = _core.version

__all__ = ["__version__", "Coefficients", "coefficients", "beta_min",
           "KAPPA_SOLID_SPHERE"]
__all__ += ["DenseCoefficients", "dense"] + list(dense.__all__)
__all__ += ["simulate", "Solution", "load"]
__all__ += ["errstate", "geterr", "ClosureWarning", "AccuracyWarning"]
__all__ += ["dsmc", "dsmc_homogeneous", "ParticleSolution", "HomogeneousCooling"]
__all__ += ["hybrid", "HybridSolution"]
__all__ += ["analytic"] + list(analytic.__all__)
from .scene import Scene, SceneResult
__all__ += ["Scene", "SceneResult", "GravityWarning", "KnudsenWarning", "DensityWarning"]
__all__ += ["terminal", "Terminal", "terminal_history", "History"]
__all__ += ["sweep", "ensemble", "ensemble_stats", "SweepError"]
__all__ += ["transport", "Transport", "md_homogeneous", "MDHomogeneous", "md", "MDSolution"]
__all__ += ["rough_hcs", "RoughHCS", "ROUGH_HCS_CUMULANT_MAX"]
__all__ += ["rotation_exchange", "RotationExchange", "two_temperature_cooling",
            "TwoTemperatureCooling", "ROTATION_G", "ROTATION_RELAX_MAX"]
