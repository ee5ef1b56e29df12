"""The report: closure table of one scene (figures follow in later parts)."""
from __future__ import annotations

import os

from .coefficients import beta_min, coefficients


def coefficient_table(e: float, beta: float, kappa: float) -> str:
    """A Markdown table of the closure at (e, beta, kappa)."""
    c = coefficients(e, beta, kappa)
    rows = [("e", c.e), ("beta", c.beta), ("kappa", c.kappa), ("theta_0", c.theta),
            ("alpha_t", c.alpha_t), ("C_0", c.C0), ("C_1", c.C1), ("gamma", c.gamma),
            ("delta", c.delta), ("U_esc", c.U_esc), ("relax_ratio", c.relax_ratio),
            ("valid", c.valid), ("beta_min(e)", beta_min(e, kappa))]
    lines = ["| quantity | value |", "| --- | --- |"]
    for name, value in rows:
        v = value if isinstance(value, bool) else f"{value:.12g}"
        lines.append(f"| {name} | {v} |")
    return "\n".join(lines)


def run_report(e: float = 0.9, beta: float = -1.0, kappa: float = 0.4,
               out: str = "report") -> None:
    """Write the report for one scene into *out* and print its summary."""
    table = coefficient_table(e, beta, kappa)
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "summary.md")
    with open(path, "w") as f:
        f.write(f"# expwave report: e = {e}, beta = {beta}, kappa = {kappa}\n\n")
        f.write("## Closure\n\n" + table + "\n")
    print("Closure coefficients\n" + table)
    print(f"\nwritten: {path}")
