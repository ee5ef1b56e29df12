"""Figures of the paper and beyond, as matplotlib PNGs.

Each ``fig*`` function draws one figure into a new matplotlib Figure and
returns it; :func:`save` writes it as a PNG. Axes are labelled with the
paper's dimensionless variables (7) and their units.
"""
from __future__ import annotations

import math
import os

import numpy as np

from . import analytic as an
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


# ---------------------------------------------------------------------------
# Figures that hold the composite formula against the solver
# ---------------------------------------------------------------------------
SOLVER_STYLE = dict(color="k", lw=2.2, alpha=0.55)
COMPOSITE_STYLE = dict(lw=1.3)
CLASSICAL_STYLE = dict(ls="--", lw=1.0, color="0.45")


def _solver_grid(sol, ks, name, x):
    """Field `name` of the solver at outputs ks, interpolated onto x (delta = 1)."""
    out = np.empty((len(ks), len(x)))
    for i, k in enumerate(ks):
        xs = sol.x(k)
        f = getattr(sol, name)[k]
        if name == "u":
            f = np.abs(f)
        # beyond the active cells the state is undisturbed
        out[i] = np.interp(x, xs, f, right=(1.0 if name == "rho" else 0.0))
    return out


def _finish_xtau(a, x_end, tau_end, classical_label, title):
    """Legend entries, limits and labels of a panel in the (x, tau) plane."""
    a.plot([], [], **SOLVER_STYLE, label="model (8), solver")
    a.plot([], [], **CLASSICAL_STYLE, label=classical_label)
    a.set_xlim(0, x_end)
    a.set_ylim(1, tau_end)
    a.set_xlabel(r"$x = \delta h$ (mass coordinate, scaled)")
    a.set_ylabel(r"$\tau = 1 + \delta t$ (time, scaled)")
    a.set_title(title)
    a.legend(fontsize=7, loc="upper left")


def fig3_characteristics(sol, gamma=5.0 / 3.0, levels=(1.0, 2.0 / 3.0, 1.0 / 3.0),
                         x_end=3.0, tau_end=31.0):
    """Fig. 3: curves of constant density (a) and speed (b) in the (x, tau) plane.

    Composite: (43) as a contour of the full density and (50) from the
    simplified (45); speed from (42), with its asymptotes x_max. Classical
    lines (48), (13c): dashed. Solver: thick grey contours.
    """
    fig, ax = new_figure(2)
    x = np.linspace(0.0, x_end, 400)
    ks = [k for k in range(len(sol.t)) if sol.tau[k] <= tau_end]
    tau_s = sol.tau[ks]
    rho_s = _solver_grid(sol, ks, "rho", x)
    u_s = _solver_grid(sol, ks, "u", x)
    Uesc = 2.0 / (gamma - 1.0)
    tt = np.linspace(1.0 + 1e-6, tau_end, 400)
    X, T = np.meshgrid(x, tt)
    rho43 = an.density(T - 1.0, X, gamma, 1.0)
    a = ax[0, 0]
    for i, C in enumerate(levels):
        col = f"C{i}"
        if C == 1.0:
            a.plot(x, np.exp(x), color=col, label="head x = ln tau (C = 1)")
            continue
        a.plot(x, an.density_curve(C, x, gamma), color=col, ls="-.", lw=1.0)
        a.contour(X, T, rho43, levels=[C], colors=[col], linewidths=1.3)
        a.plot(x, an.density_curve(C, x, gamma, classical=True), **CLASSICAL_STYLE)
        a.contour(x, tau_s, rho_s, levels=[C], colors=["k"], linewidths=2.2, alpha=0.55)
        a.plot([], [], color=col, label=f"C_rho = {C:.3g}: composite (43); dash-dot (50)")
    _finish_xtau(a, x_end, tau_end, "classical (48), e = 1",
                 r"(a) curves of constant density $\rho = C_\rho$")

    b = ax[0, 1]
    for i, C in enumerate(levels):
        col = f"C{i}"
        Cu = Uesc * (1.0 - C ** ((gamma - 1.0) / 2.0))            # (49)
        if Cu == 0.0:
            b.plot(x, np.exp(x), color=col, label="head, C_u = 0")
            continue
        xm = an.x_max(Cu, gamma)
        xx = x[x < xm]
        b.plot(xx, an.velocity_curve(Cu, xx, gamma), color=col,
               label=f"C_u = {Cu:.3g}: composite (42), asymptote x_max = {xm:.3f}")
        b.axvline(xm, color=col, lw=0.6, ls=":")
        b.plot(x, an.density_curve(C, x, gamma, classical=True), **CLASSICAL_STYLE)
        b.contour(x, tau_s, u_s, levels=[Cu], colors=["k"], linewidths=2.2, alpha=0.55)
    _finish_xtau(b, x_end, tau_end, "classical (13c), e = 1",
                 r"(b) curves of constant speed $|u| = C_u$ (units of $a_0$)")
    fig.suptitle(f"Fig. 3: smooth spheres (gamma = {gamma:.4g}), any e; solver at delta = 1")
    return fig


def fig5_escape_coefficients(curves, smooth):
    """Fig. 5: k_E (a) and k_M (b) against beta, composite and solver.

    ``curves``: {e: dict(beta, kE_c, kM_c, kE_s, kE_s_err, kM_s)};
    ``smooth``: {e: dict(kE_c, kM_c, kE_s, kM_s)} at beta = -1.
    """
    fig, ax = new_figure(2)
    for j, (key, title) in enumerate((("kE", r"(a) $k_E = E^\infty / U_{esc}^2$"),
                                      ("kM", r"(b) $k_M = M^\infty / U_{esc}$"))):
        a = ax[0, j]
        for i, (e, c) in enumerate(curves.items()):
            col = f"C{i}"
            a.plot(c["beta"], c[key + "_c"], color=col, label=f"e = {e:g}: composite (41)")
            a.plot(c["beta"], c[key + "_s"], color=col, ls="--", lw=2.0,
                   label=f"e = {e:g}: model (8), solver" if key == "kE" else
                   f"e = {e:g}: model (8), exact 1/(gamma delta U_esc)")
            if e in smooth:
                s = smooth[e]
                a.plot([-1.0], [s[key + "_c"]], "s", color=col, ms=5)
                a.plot([-1.0], [s[key + "_s"]], "D", color=col, ms=5, mfc="none")
        a.set_yscale("log")
        a.set_xlabel(r"roughness $\beta$ (-)")
        a.set_ylabel(title.split(" ", 1)[1] + " (-)")
        a.set_title(title + ("; points: smooth spheres" if key == "kE" else
                             "; dashed: exact 1/(gamma delta U_esc) of (8)"))
        a.set_xlim(-1.05, 1.05)
    ax[0, 0].legend(fontsize=7)
    fig.suptitle("Fig. 5: ultimate escape energy and momentum (filled: composite, open: model)")
    return fig


def fig6_escape_energy(e, curves):
    """Fig. 6: E_inf against e for beta = -1 and +1, composite and solver.

    ``curves``: {beta: dict(E_c, E_s, E_s_err)} on the e grid.
    """
    fig, ax = new_figure()
    a = ax[0, 0]
    for i, (beta, c) in enumerate(curves.items()):
        col = f"C{i}"
        name = "smooth" if beta == -1 else "rough"
        a.plot(e, c["E_c"], color=col, label=f"beta = {beta:+g} ({name}): composite (54a)")
        a.plot(e, c["E_s"], color=col, ls="--", lw=2.0, label=f"beta = {beta:+g}: model (8), solver")
    a.set_yscale("log")
    a.set_xlabel("restitution coefficient e (-)")
    a.set_ylabel(r"$E^\infty = \frac{1}{2}\int u^2\, dh$ (units of $a_0^2$ per unit h)")
    a.set_title(r"Fig. 6: ultimate escape energy $E^\infty$")
    a.legend(fontsize=8)
    return fig


def fig7_escape_mass(curves, smooth, paper_marks=((-1.0, 6.0), (1.0, 12.0))):
    """Fig. 7: effective escaping mass h_m against beta, composite and solver."""
    fig, ax = new_figure()
    a = ax[0, 0]
    for i, (e, c) in enumerate(curves.items()):
        col = f"C{i}"
        a.plot(c["beta"], c["hm_c"], color=col, label=f"e = {e:g}: composite (56)")
        a.plot(c["beta"], c["hm_s"], color=col, ls="--", lw=2.0, label=f"e = {e:g}: model (8), solver")
        if e in smooth:
            a.plot([-1.0], [smooth[e]["hm_c"]], "s", color=col, ms=5)
            a.plot([-1.0], [smooth[e]["hm_s"]], "D", color=col, ms=5, mfc="none")
    for b, v in paper_marks:
        a.plot([b], [v], marker="*", color="m", ms=13, ls="none")
    a.plot([], [], marker="*", color="m", ms=10, ls="none",
           label="paper, e = 0.9: 'six' (smooth), 'twelve' (rough) monolayers")
    a.set_yscale("log")
    a.set_xlabel(r"roughness $\beta$ (-)")
    a.set_ylabel(r"$h_m = (M^\infty)^2 / 2E^\infty$ (monolayers)")
    a.set_title("Fig. 7: effective escaping mass; points: smooth spheres")
    a.set_xlim(-1.05, 1.05)
    a.legend(fontsize=7)
    return fig


def fig8_energy(tau, E_comp, E_a, E_solver, tau_cross):
    """Fig. 8: E(tau) delta and E_a(tau) delta for smooth spheres, with the solver."""
    fig, ax = new_figure()
    a = ax[0, 0]
    a.plot(tau, E_a, color="C1", label=r"$E_a$ of (58): instant conversion; also the bound every solution of (8) obeys")
    a.plot(tau, E_comp, color="C0", label=r"$E$ of (60), the composite solution")
    a.plot(tau, E_solver, **SOLVER_STYLE, label=r"$E$ of the model (8), solver")
    if np.isfinite(tau_cross):
        a.axvline(tau_cross, color="0.5", lw=0.7, ls=":")
        a.annotate(f"composite crosses\nthe bound at\ntau = {tau_cross:.3f}",
                   (tau_cross * 1.15, 0.02), fontsize=8, va="bottom", ha="left")
    a.set_xscale("log")
    a.set_xlabel(r"$\tau = 1 + \delta t$ (-)")
    a.set_ylabel(r"$E\,\delta$ (units of the initial random energy $\tilde E_0$)")
    a.set_title("Fig. 8: escape energy of smooth spheres")
    a.legend(fontsize=7, loc="upper left")
    return fig


def fig_profiles(sol, ks, fields):
    """u, rho and P against x at several tau: composite against solver."""
    fig, ax = new_figure(3, width=4.6)
    names = (("u", "u (units of $a_0$)", "u"), ("rho", r"$\rho$ (units of $\rho_0$)", "rho"),
             ("P", r"$P$ (units of $P_0$)", "P"))
    for j, (key, label, comp) in enumerate(names):
        a = ax[0, j]
        for i, k in enumerate(ks):
            col = f"C{i}"
            x = sol.x(k)
            a.plot(x, getattr(sol, key)[k], **{**SOLVER_STYLE, "lw": 2.4})
            a.plot(x, fields[i][comp], color=col, lw=1.2, label=f"tau = {sol.tau[k]:.3g}")
            if key == "rho":
                a.plot(x, fields[i]["rho_simple"], color=col, lw=0.9, ls="-.")
        a.set_xlabel(r"$x = \delta h$")
        a.set_ylabel(label)
        if key == "P":
            a.set_yscale("log")
        a.set_xlim(0.0, 1.05 * math.log(sol.tau[ks[-1]]))
    ax[0, 0].plot([], [], **SOLVER_STYLE, label="model (8), solver")
    ax[0, 1].plot([], [], color="0.3", ls="-.", lw=0.9, label="simplified (45)")
    ax[0, 0].legend(fontsize=7)
    ax[0, 1].legend(fontsize=7)
    fig.suptitle("Profiles: composite (42), (43), (46)-(47) (thin) against the solver (thick grey), gamma = 5/3")
    return fig


def fig_composite_error(err):
    """Relative L1 error of the composite fields against the solver, against tau."""
    fig, ax = new_figure()
    a = ax[0, 0]
    for key, label in (("u", "u, (42)"), ("rho", "rho, (43)"), ("rho_simple", "rho, (45)"),
                       ("P", "P, (46)-(47)")):
        a.plot(err["tau"], err[key], label=label)
    a.set_xscale("log")
    a.set_yscale("log")
    a.set_xlabel(r"$\tau = 1 + \delta t$ (-)")
    a.set_ylabel(r"$\int |f_s - f|\,dh / \int |f|\,dh$ over $0<h<H$ (-)")
    a.set_title("Composite solution against the model (8): relative L1 error, gamma = 5/3")
    a.legend(fontsize=8)
    return fig


def fig_energy_budget(sol):
    """The solver's energy budget against time: swept = kinetic + internal + dissipated."""
    fig, ax = new_figure(2)
    a = ax[0, 0]
    tau = sol.tau
    a.plot(tau, sol.swept, label="swept in by the head")
    a.plot(tau, sol.kinetic, label="kinetic")
    a.plot(tau, sol.internal, label="internal")
    a.plot(tau, sol.dissipated, label="dissipated by the sink")
    g = sol.gamma
    a.plot(tau, (1 - tau ** -2.0) / (2 * g * (g - 1)), "k:", lw=1, label="exact swept, (1 - tau^-2)/(2 gamma (gamma - 1))")
    a.set_xscale("log")
    a.set_xlabel(r"$\tau$ (-)")
    a.set_ylabel(r"energy, $\delta$ = 1 (units of $a_0^2$ per unit h)")
    a.set_title("energy budget of the solver, disturbed region")
    a.legend(fontsize=7)
    b = ax[0, 1]
    fix = getattr(sol, "entropy_fix", np.zeros_like(sol.residual))
    sw = np.maximum(sol.swept, 1e-300)
    resid = np.abs(sol.residual - sol.vacuum_fix - fix) / sw
    b.plot(tau, np.maximum(resid, 1e-18), label="|swept - KE - IE - dissipated - fixes| / swept")
    b.plot(tau, np.maximum(np.abs(sol.vacuum_fix) / sw, 1e-18),
           label="|vacuum-cell fix| / swept (energy not conserved by design)")
    b.plot(tau, np.maximum(np.abs(fix) / sw, 1e-18),
           label="|dual-energy fix| / swept (energy not conserved by design)")
    M = (1 - 1 / tau) / g
    b.plot(tau[1:], np.maximum(np.abs(sol.momentum[1:] - M[1:]) / M[1:], 1e-18),
           label="|momentum - (1 - 1/tau)/gamma| / exact")
    b.set_xscale("log")
    b.set_yscale("log")
    b.set_xlabel(r"$\tau$ (-)")
    b.set_ylabel("relative size (-)")
    b.set_title("budget closure and exact momentum")
    b.legend(fontsize=7)
    return fig


def fig_tail_expansion(rows):
    """Velocity deviation from the classical solution (13) near the tail.

    ``rows``: list of dict(t, h, du_solver, du_tail, du_solver_coarse);
    the solver at two resolutions against the printed correction (17b).
    """
    fig, ax = new_figure()
    a = ax[0, 0]
    for i, r in enumerate(rows):
        col = f"C{i}"
        a.plot(r["h"], r["du_solver"], color=col, lw=2.2, alpha=0.6,
               label=f"t = {r['t']:g}: model (8), solver, u - u_c")
        a.plot(r["h_coarse"], r["du_solver_coarse"], color=col, lw=0.8, ls=":",
               label=f"t = {r['t']:g}: solver at half the resolution")
        a.plot(r["h"], r["du_tail"], color=col, ls="--", lw=1.2,
               label=f"t = {r['t']:g}: tail correction (17b), as printed")
    a.axhline(0.0, color="0.6", lw=0.6)
    a.set_xlabel(r"mass coordinate $h$ (delta = 1)")
    a.set_ylabel(r"$u - u_c$ (units of $a_0$; > 0: slower than classical)")
    a.set_title("Tail expansion (14)-(18) against the model, gamma = 5/3")
    a.legend(fontsize=7)
    return fig
