"""The expwave command line."""
from __future__ import annotations

import argparse
import sys


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m expwave",
                                description="Expansion of a granular gas into vacuum.")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("report", help="the main job: closure, figures and summary "
                                       "for one scene (default: smooth spheres, e = 0.9)")
    r.add_argument("--e", type=float, default=0.9, help="normal restitution, (0, 1] (default 0.9)")
    r.add_argument("--beta", type=float, default=-1.0,
                   help="roughness, [-1, 1] (default -1: smooth)")
    r.add_argument("--kappa", type=float, default=0.4,
                   help="reduced moment of inertia, (0, 2/3] (default 0.4)")
    r.add_argument("--out", default="report", help="output folder (default report/)")
    r.add_argument("--verbose", action="store_true",
                   help="also print the closure and the whole summary table")
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "report":
        from .report import run_report
        try:
            run_report(e=args.e, beta=args.beta, kappa=args.kappa, out=args.out,
                       verbose=args.verbose)
        except (ValueError, TypeError) as exc:
            print(f"expwave report: {exc}", file=sys.stderr)
            return 2
    return 0
