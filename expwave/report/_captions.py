"""Captions of the report's figures: what is plotted and what to conclude.

Numbers in the captions come from the run that drew the figure (``facts``).
"""
from __future__ import annotations

import numpy as np

from .figures import PRESSURE_DECADES

STYLE = ("Colour: {what}; solid: the model (8) (the solver); dotted: the "
         "composite formula")


def _fig6(f):
    if not f:
        return ""
    return (
        "E_inf against e for smooth (beta = -1) and perfectly rough (beta = +1) spheres, energy per "
        "unit area in m a_0^2/sigma^2; the band around the model is its error estimate (at most "
        f"{f['err_model']:.0e} relative). {STYLE.format(what='beta')}. The composite beta = +1 curve "
        f"has a minimum at e = {f['e_min']:.2f} (gamma = {f['gamma']:.4f}), {100 * f['depth_comp']:.0f} % "
        "below its value at e = 0.05. It is not a numerical artefact (the quadrature is good to "
        "1e-10 and the curve is smooth on 200 points); it comes from the composite formula acting on "
        "the closure. Along beta = +1, E_inf = E(gamma(e))/delta(e), and as e falls both factors "
        f"change: 1/delta falls (d ln(1/delta)/de = {f['dln_inv_delta_de']:+.2f} at the minimum) "
        f"while gamma falls too (dgamma/de = {f['dgamma_de']:+.3f}) and E(gamma) grows as gamma -> 1. "
        f"For the composite formula d ln E/d gamma = {f['dlnE_dgamma_comp']:.1f}, i.e. "
        f"{f['dlnE_dgamma_comp'] * f['dgamma_de']:+.2f} per unit e, which cancels the first slope "
        "there. The closure's gamma(e) and delta(e) are smooth and monotone; the model's E(gamma) "
        f"is {abs(f['dlnE_dgamma_comp'] / f['dlnE_dgamma_model']):.1f} times less steep "
        f"(d ln E/d gamma = {f['dlnE_dgamma_model']:.1f}), so the same competition leaves the model "
        f"only a shallow minimum, {100 * f['depth_model']:.2f} % deep, at e = {f['e_min_model']:.2f}. "
        "For smooth spheres gamma = 5/3 at every e, so E_inf = E(5/3)/delta(e) has no minimum.")


def _tail(f):
    rows = f.get("tail") if f else None
    if not rows:
        return ""
    r = rows[0]
    fine, coarse = r["du_solver"][:2], r["du_solver_coarse"][:2]
    return (
        "The velocity deviation u - u_c of the model from the classical solution (13) next to "
        "the vacuum, at two times, against the tail correction (17b) as the paper prints it (dotted). "
        "(a) The model is slower than classical (u - u_c > 0) by an amount that grows with t: a "
        "first-order effect of the dissipation, of the opposite sign to (17b). The two cells next to "
        f"the vacuum (crosses; plus signs at half the resolution) deviate by {fine[0]:+.3f} and "
        f"{fine[1]:+.3f} at t = {r['t']:g} ({coarse[0]:+.3f} and {coarse[1]:+.3f} at half the "
        f"resolution) while their mass falls like N^-2.5 (h = {r['h'][0]:.2g} and "
        f"{r['h_coarse'][0]:.2g}): this dip is a two-cell layer of the discretisation at the "
        "vacuum boundary, of the same size at every resolution (docs/figures.md), not a property "
        "of the flow; it holds a mass of order H (2/N)^2.5 and vanishes in any integral. (b) The difference between the two resolutions beyond those "
        "cells: the model's curve in (a) is converged to that size.")


def _row(facts, key, col):
    r = facts.get("rows", {}).get(key)
    return getattr(r, col) if r is not None else "?"


def _errors(f):
    e = f.get("err") if f else None
    if e is None:
        return ""
    tau, u = np.asarray(e["tau"]), np.asarray(e["u"])
    k = np.flatnonzero(u >= 1.0)
    late = tau >= 2.0
    passes = f"passes 100 % at tau = {tau[k[0]]:.3g}" if k.size else "stays below 100 %"
    return (f"The composite solution is accurate only early: its velocity error is "
            f"{100 * u[0]:.1f} % at tau = {tau[0]:.3g}, {passes} and reaches {100 * u[-1]:.0f} % at "
            f"tau = {tau[-1]:.3g}. For tau >= 2 the density (43) is off by at most "
            f"{100 * np.max(np.asarray(e['rho'])[late]):.0f} %, the simplified (45) by "
            f"{100 * np.max(np.asarray(e['rho_simple'])[late]):.0f} % and the pressure by "
            f"{100 * np.max(np.asarray(e['P'])[late]):.0f} %.")


def _budget(f):
    run = f.get("run") if f else None
    if run is None:
        return ""
    sw = np.maximum(run.swept, 1e-300)
    fix = getattr(run, "entropy_fix", np.zeros_like(run.residual))
    res = np.abs(run.residual - run.vacuum_fix - fix) / sw
    M = (1 - 1 / run.tau[1:]) / run.gamma
    return (f"Conclusion: the budget closes to round-off (residual at most {np.max(res):.1e} of the "
            f"swept energy), the vacuum-cell fix is at most {np.max(np.abs(run.vacuum_fix) / sw):.1e} "
            f"of it and the dual-energy fix at most {np.max(np.abs(fix) / sw):.1e}; the momentum "
            f"equals (1 - 1/tau)/gamma to {np.max(np.abs(run.momentum[1:] - M) / M):.1e}.")


def captions(facts: dict) -> dict:
    study = facts.get("study")
    cells = getattr(study, "cells", "?")
    fr = (facts.get("fig8_energy.png") or {}).get("run")
    ke_end = f"{fr.kinetic[-1]:.4f} at tau = {fr.tau[-1]:.3g}" if fr is not None else "?"
    return {
        "fig3_characteristics.png":
            "Curves of constant density (a) and constant speed (b) for smooth spheres in the "
            "scaled plane (x = delta h, tau = 1 + delta t), which holds for every e. "
            f"{STYLE.format(what='the level')} (43) and (42), dotted with open triangles the simplified (50), "
            "thin dash-dot-dot in (b) the composite's asymptotes x_max of (42); "
            f"dashed: the classical solution (48), (13c); black: the head x = ln tau (12), exact. "
            f"The solver ran at delta = 1 with {cells} cells. All curves leave the classical lines "
            "together at tau -> 1. Later the model's curves lie at smaller x than the composite's: "
            "at a given mass coordinate the model's gas is denser and slower, and its speed curves "
            "turn vertical well inside the composite asymptotes x_max, i.e. the model's terminal "
            "speed profile lies below U(x) of (41a), in line with its smaller E_inf.",
        "fig4_escape_velocity.png":
            "The escape velocity U_esc = 2/(gamma - 1) of the closure against the roughness beta "
            "for four e (kappa stated in the title). Curves for e < 1 start at beta_min(e); the "
            "bars along the bottom mark -1 < beta < beta_min(e), where the closure is invalid. "
            "Smooth spheres (beta = -1) have gamma = 5/3 and U_esc = 3 for every e: one point. "
            "A closure property (13e); no solver is involved.",
        "fig5_escape_coefficients.png":
            "The escape coefficients k_E = E_inf/U_esc^2 (a) and k_M = M_inf/U_esc (b) against beta. "
            f"{STYLE.format(what='e')} (54)-(55); squares at beta = -1: smooth spheres (filled: model, "
            "open: composite); bars: the invalid range. In (b) the model's curve is exact, "
            "M_inf = 1/(gamma delta), not a solver result. The composite coefficients lie above the "
            "model's for every e and beta, by a factor that grows as gamma -> 1. At e = 1 the "
            "minimum of k_E lies at beta = " + _row(facts, "beta of the minimum of k_E at e = 1 (Fig. 5)", "composite")
            + " for the composite formula (the paper: about 0.2) and at beta = "
            + _row(facts, "beta of the minimum of k_E at e = 1 (Fig. 5)", "model") + " for the model.",
        "fig6_escape_energy.png": _fig6(facts.get("fig6_escape_energy.png")),
        "fig7_escape_mass.png":
            "The effective escaping mass h_m = M_inf^2/(2 E_inf) of (56), in monolayers (one particle "
            "per sigma^2 of area). (a) smooth spheres against e, (b) rough spheres against beta. "
            f"{STYLE.format(what='e')} (56); open stars: the paper's 'six' and 'twelve' monolayers "
            "at e = 0.9. At e = 0.9 the composite formula gives "
            + _row(facts, "h_m at e = 0.9, smooth (Fig. 7)", "composite") + " (smooth) and "
            + _row(facts, "h_m at e = 0.9, rough, beta = 1 (Fig. 7)", "composite")
            + " (rough) monolayers, near the paper's values; the model gives "
            + _row(facts, "h_m at e = 0.9, smooth (Fig. 7)", "model") + " and "
            + _row(facts, "h_m at e = 0.9, rough, beta = 1 (Fig. 7)", "model")
            + ". Rough spheres lose more mass than smooth ones in both, by less in the model.",
        "fig8_energy.png":
            "The kinetic energy of smooth spheres, E delta, against tau, in m a_0^2/sigma^2 (the "
            "paper's Fig. 8 plots it in units of the initial random energy E_0 = (9/10) m a_0^2; "
            "multiply by 10/9 to compare). Dash-dot: E_a of (58), which for smooth spheres equals "
            "the energy the head sweeps in, a bound for every solution of (8). The composite "
            "energy crosses the bound at tau = "
            + _row(facts, "tau at which E = E_a, smooth (Fig. 8)", "composite")
            + " (the paper: 7) and keeps growing; the model's stays below it ("
            + _row(facts, "tau at which E = E_a, smooth (Fig. 8)", "model")
            + f") and levels off ({ke_end}).",
        "profiles.png":
            "Velocity (a), density (b) and pressure (c) against x = delta h at tau = 2, 5, 20 and "
            f"100. {STYLE.format(what='the time')} (42), (43), (46)-(47); dotted with open triangles in (b): the "
            "simplified density (45). At tau = 2 composite and model nearly agree; later the "
            "composite gas is too fast toward the vacuum (a), too thin at a given x (b), and its "
            "pressure next to the vacuum too low (c). Panel (c) ends at "
            f"{PRESSURE_DECADES:g} of the smallest undisturbed pressure drawn (that of the last "
            "time); below it is only the approach P -> 0 at the vacuum. composite_error.png "
            "measures the differences.",
        "composite_error.png":
            "Relative L1 error of the composite fields against the model over the disturbed region "
            "0 < h < H(t), against tau; colour: the quantity, dotted with open triangles: the simplified density (45). "
            + _errors(facts.get("composite_error.png")),
        "energy_budget.png":
            "(a) The model's energy budget in m a_0^2/sigma^2: the energy swept in by the head equals "
            "kinetic + internal + dissipated; dash-dot: the exact swept energy. (b) Relative sizes on a "
            "log scale: the budget residual after the two reported fixes (vacuum cell, dual energy), the "
            "fixes themselves, and the momentum error against the exact (1 - 1/tau)/gamma. Values that "
            "are exactly zero are not drawn (gaps), so no line rests on an artificial floor. "
            + _budget(facts.get("energy_budget.png")),
        "tail_expansion.png": _tail(facts.get("tail_expansion.png")),
    }


def md_caption(res) -> str:
    """The caption of md_answer.png from the runs of
    :func:`expwave.report.md.md_answer` that drew it."""
    rows = res["rows"]
    lo, hi = rows[0], rows[-1]
    ratio = [r["KE"] / r["KE_dense"] for r in rows]
    pn = [r["pair_normal"][-1] for r in rows]
    return (
        f"Molecular dynamics of the column (docs/md.md) at e = {res['e']:g}, "
        + ("smooth" if res["beta"] == -1.0 else f"beta = {res['beta']:g}")
        + f", against the initial solid fraction phi0: (a) the kinetic energy and (b) the "
        f"escaping mass h_m = M^2/(2 E) at tau = {res['tau'][-1]:g}, markers with one "
        f"standard error over {res['replicas']} replicas of a small column ({res['width']:g} "
        f"sigma wide, {lo['particles']} spheres); solid: the dense model (the solver's Enskog "
        "half space); grey band: the dilute DSMC; dashed: the dilute model (8). MD's KE is "
        f"{min(ratio):.2f}-{max(ratio):.2f} of the dense model's; h_m grows from "
        f"{lo['h_m']:.1f} +- {lo['h_m_err']:.1f} at phi0 = {lo['phi']:g} to {hi['h_m']:.1f} +- "
        f"{hi['h_m_err']:.1f} at {hi['phi']:g} monolayers. (c) The clustering index (1 for "
        "independent positions, below 1 from excluded volume, above 1 in clusters) at "
        f"tau = {res['tau'][0]:g} and {res['tau'][-1]:g}, and pair_normal, the colliding "
        "pairs' <(g.n)^2> over its molecular-chaos value (1): from "
        f"{min(pn):.3f} to {max(pn):.3f}. The long runs (width 10, 8 replicas, tau = 10) "
        "are in docs/md.md.")


def transport_caption(facts, cells) -> str:
    """The caption of transport.png (expwave.report.transport): one fact
    dict per closure with the particles' KE and the models' ratios at
    tau = 100 (None where the solver refused the model)."""
    parts = []
    for f in facts:
        ratios = ", ".join(f"{k[0]}/{k[1]} {v:.3f}" if v is not None else f"{k[0]}/{k[1]} refused"
                           for k, v in f["ratio_100"].items())
        kind = "smooth" if f["beta"] == -1.0 else f"beta = {f['beta']:g}"
        parts.append(f"e = {f['e']:g} {kind}: particles ({f['replicas']} replicas) "
                     f"{f['ke'][-1]:.3f} +- {2 * f['ke_err'][-1]:.3f} at tau = 100; "
                     f"model/particles {ratios}")
    return ("Kinetic energy of the expansion against tau = 1 + delta t: small particle runs "
            "(the default density; error bars two standard errors, which a few replicas give "
            "only roughly, and the particle-number bias of about 1 % comes on top) and every "
            "model column "
            f"(transport/rotation) at {cells} cells, the solver's refusals asked of it at run "
            "time. " + "; ".join(parts) + ". The full table with its errors is docs/solver.md, "
            "section 13.")


def dense_caption(facts) -> str:
    """The caption of dense_answer.png from the shipped numbers that drew it
    (:func:`expwave.report.dense.report_figure`)."""
    parts = []
    for f in facts["closures"]:
        kind = "smooth" if f["beta"] == -1.0 else f"beta = {f['beta']:g}"
        parts.append(f"e = {f['e']:g} {kind}: E_inf {100 * f['E_gain']:+.0f} % at phi0 = "
                     f"{f['phi_max']:g}, particles/model {f['ratio_lo']:.3f}-{f['ratio_hi']:.3f} "
                     f"at phi0 = 0-{f['phi_particles']:g}"
                     + (f", particles' E_inf {100 * f['E_gain_particles']:+.0f} +- "
                        f"{100 * f['E_gain_particles_err']:.0f} % at phi0 = {f['phi_terminal']:g}"
                        if "E_gain_particles" in f else ""))
    return (
        "The dense gas and the paper's \"upper bound\": (a) the escaped energy E_inf and (b) the "
        "escaped mass h_m = M_inf^2/(2 E_inf) (monolayers) of the dense (Enskog) model against the "
        "initial solid fraction phi0, at the same initial density and temperature (units of (7), "
        "the dilute a_0), with their stated errors (at most 1e-4 relative, smaller than the "
        "markers); squares: the dense particles' (dsmc(..., solid_fraction=phi0) to tau = 100 "
        "plus the remainder of the last decade, one error: statistical plus remainder's); "
        "dashed: the dilute value (phi0 = 0). (c) The kinetic energy at tau = 10 of the "
        "dense particles (dsmc(..., solid_fraction=phi0), squares, one standard error over 8 "
        "replicas) beside the dense model's (line). " + "; ".join(parts) + ". At equal density "
        "and temperature the dilute values are not upper bounds; per unit of the initial "
        "pressure they are (docs/solver.md, \"The dense gas\"). No runs here: the shipped "
        "numbers expwave/data/dense_answer.npz, from " + facts["source"] + ".")
