"""Figures of the paper and beyond, as matplotlib PNGs.

Each ``fig*`` function draws one figure into a new matplotlib Figure and
returns it; :func:`save` writes it as a PNG. Axes are labelled with the
paper's dimensionless variables (7) and their units.
"""
from __future__ import annotations

import os

import numpy as np

from .coefficients import beta_min, coefficients

#: the restitution coefficients of the paper's Figs. 4, 5 and 7
PAPER_E = (1.0, 0.9, 0.8, 0.7)


def _plt():
    import matplotlib
    if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
        try:
            matplotlib.use("Agg")
        except Exception:  # an interactive backend already in use
            pass
    import matplotlib.pyplot as plt
    return plt


def new_figure(ncols: int = 1, nrows: int = 1, width: float = 6.0, height: float = 4.2):
    """A figure with a grid of axes (constrained layout)."""
    plt = _plt()
    fig, ax = plt.subplots(nrows, ncols, figsize=(width * ncols, height * nrows),
                           constrained_layout=True, squeeze=False)
    return fig, ax


def save(fig, path: str, dpi: int = 130) -> str:
    """Write *fig* as a PNG to *path* (folders created) and close it."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=dpi)
    _plt().close(fig)
    return path


def beta_grid(e: float, n: int = 200, kappa: float = 0.4) -> np.ndarray:
    """Roughness values from beta_min(e) to 1 (the paper's plotting range)."""
    return np.linspace(beta_min(e, kappa), 1.0, n)


def fig4_escape_velocity(kappa: float = 0.4, es=PAPER_E):
    """Fig. 4: U_esc = 2/(gamma - 1) against beta; curves for e < 1 end at beta_min(e)."""
    fig, ax = new_figure()
    a = ax[0, 0]
    for e in es:
        b = beta_grid(e, kappa=kappa)
        line, = a.plot(b, coefficients(e, b, kappa).U_esc, label=f"e = {e:g}")
        a.plot([-1.0], [coefficients(e, -1.0, kappa).U_esc], "o", color=line.get_color(), ms=4)
    a.set_xlabel(r"roughness $\beta$ (-)")
    a.set_ylabel(r"escape velocity $U_{esc}$ (units of $a_0$)")
    a.set_title("Fig. 4: escape velocity (13e); dots: smooth spheres")
    a.set_xlim(-1.02, 1.02)
    a.legend()
    return fig
