"""DSMC cost per collision against the particle count, before and after.

One replica on one thread, e = 0.9 smooth, the column of the default run to
tau = 10 (mass 25.9, ``t = 51.75``), so n sets the particles per unit of h:
collisions per CPU second (the core's thread clock) at n = 1e4, 1e5, 4e5
to t = 51.75, and at 1e4 and 2e6 to a shorter ``--t-short`` (default 5.175,
tau = 1: a 2e6 run to tau = 10 takes minutes), with the ratio to 1e4 of the
same t and build (the runs of 1e4, a fraction of a second, are repeated
``--small-repeats`` times); the bytes per particle the core allocates
(``_core.dsmc_bytes``).  Each run is a child process, the builds and the
particle counts interleaved in each repeat; medians of the repeats.

``--threads-n N`` (default 2e6) adds a run of N particles to ``--t-short``
on 2 threads (``dsmc(..., replicas=1, threads=2)``: the cells of one
replica split between them), after the same run on one: the CPU seconds of
both threads and the wall time, whose ratio is the speed-up, and whether
the results are the same bits (they must be).

``--before DIR`` adds a second build, a checkout whose extension is built
in place (for example ``git worktree add /tmp/main main && make -C /tmp/main
ext``); its runs of more than ``--before-max`` particles (default 4e5) are
left out, since the insertion sort it may have costs O(n^2) per step.

``--alternate N:T ...`` (with ``--before``) instead runs each case
``--repeats`` times in each build, alternating the builds, and prints the
median CPU seconds, after/before and whether the bits agree.

``--numpy N`` instead runs the core and ``numpy_dsmc.py`` (the same
algorithm in whole-array NumPy) at N particles to t = 51.75, interleaved
``--repeats`` times: collisions per CPU second and their ratio
(``results/dsmc_numpy.txt``).

``--dt-factors F ...`` adds runs of this build at these ``dt_factor``
(the step in mean collision times; the default is 0.2): a larger step
changes the bits and, within the errors that ``make verify`` checks, not
the results (docs/dsmc.md, "Speed"), and the per-step passes over every
particle are then shared by more collisions.

``--statistics DIR`` instead compares the results of this build with those
of the build in DIR (a change of generator changes every bit, so the check
is statistical): the smooth and rough expansion (e = 0.9, beta = -1 and
0.5, tau = 2 and 10) and homogeneous boxes (e = 0.9 smooth, e = 0.85 with
beta = 0, e = 0.9 with beta = 0.5), ``--stat-replicas`` replicas each,
independent seeds for the two builds; prints each mean with its standard
error and z = (after - before) / sqrt(se_a^2 + se_b^2).  With
``--stat-dt-factor F`` the "after" runs use ``dt_factor=F`` (DIR may then
be this checkout: the same build at two steps).

Goals (docs/dsmc.md, "Cost per collision against N"): the rate at 4e5 and
2e6 at least 0.8 of that at 1e4, at least 5e6 collisions per second per
core and 15 times the NumPy version at 1e5, one replica of 2e6 on 2
threads 1.7 times faster than on 1, at most 80 bytes per particle.  Not a test.  Writes
``results/dsmc_scale.txt``.
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import subprocess
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
T_LONG, MASS = 51.75, 25.9
LONG = (10_000, 100_000, 400_000)
SHORT = (10_000, 2_000_000)


def child(n, t, mass, threads=1, dt_factor=None):
    """One run in this process; prints collisions, CPU seconds (of every
    thread), wall seconds, bytes and a hash of the results' bits."""
    import hashlib
    import time
    import expwave as ew
    from expwave import _core
    w0 = time.perf_counter()
    s = ew.dsmc(0.9, t=[t], particles=n, replicas=1, threads=threads, column=mass, seed=100,
                timers=threads > 1, dt_factor=dt_factor)
    wall = time.perf_counter() - w0
    # the calling thread's CPU time: the phases it timed (the critical
    # path when the other threads keep pace), or all of it on one thread
    caller = (sum(float(np.sum(s.profile[k]))
                  for k in ("move", "sort", "gather", "cells", "collide"))
              if threads > 1 else float(np.sum(s.seconds)))
    bits = hashlib.sha1(b"".join(np.ascontiguousarray(getattr(s, q)).tobytes()
                                 for q in ("rho", "u", "T_tr", "kinetic", "momentum")))
    print(json.dumps({"collisions": int(np.sum(s.collisions)),
                      "seconds": float(np.sum(s.seconds)), "wall": wall, "caller": caller,
                      "bytes": _core.dsmc_bytes(n) / n, "hash": bits.hexdigest()[:12]}))


#: (name, function, arguments, quantities) of the statistical comparison
STAT_CASES = [
    ("expansion e=0.9 smooth", "dsmc", dict(e=0.9, t=[10.35, 51.75]),
     ("kinetic", "momentum", "dissipated")),
    ("expansion e=0.9 beta=0.5", "dsmc", dict(e=0.9, beta=0.5, t=[10.35, 51.75]),
     ("kinetic", "momentum", "dissipated")),
    ("box e=0.9 smooth", "dsmc_homogeneous", dict(e=0.9, t=[5.0, 20.0], particles=20000),
     ("T_tr", "a2")),
    ("box e=0.85 beta=0", "dsmc_homogeneous",
     dict(e=0.85, beta=0.0, t=[5.0, 20.0], particles=20000), ("T_tr", "T_rot")),
    ("box e=0.9 beta=0.5", "dsmc_homogeneous",
     dict(e=0.9, beta=0.5, t=[5.0, 20.0], particles=20000), ("T_tr", "T_rot")),
]


def stat_child(replicas, seed, dt_factor=None):
    """The means and standard errors of STAT_CASES in this process."""
    import expwave as ew
    out = {}
    for name, fn, kw, qs in STAT_CASES:
        s = getattr(ew, fn)(**kw, replicas=replicas, seed=seed, threads=2, dt_factor=dt_factor)
        for q in qs:
            err = s.errors[q] if fn == "dsmc" else getattr(s, q + "_err")
            out[f"{name}|{q}"] = [np.asarray(getattr(s, q)).tolist(), np.asarray(err).tolist()]
    print(json.dumps(out))


def statistics(before, replicas, dt_factor=None):
    """After against before: one line per case, quantity and output time."""
    res = {}
    for name, root, seed in (("after", HERE.parent, 2), ("before", before, 1)):
        env = dict(os.environ, PYTHONPATH=str(root))
        extra = [str(dt_factor)] if name == "after" and dt_factor is not None else []
        out = subprocess.run([sys.executable, __file__, "--stat-child", str(replicas), str(seed)]
                             + extra,
                             env=env, capture_output=True, text=True, check=True, cwd=root)
        res[name] = json.loads(out.stdout.strip().splitlines()[-1])
    lines = [f"{replicas} replicas per build and case (seeds 1 before, 2 after"
             + (f"; after at dt_factor {dt_factor:g})" if dt_factor is not None else ")"),
             "| case | quantity | t | before | after | after/before - 1 | z |",
             "|---|---|---|---|---|---|---|"]
    for name, _, kw, qs in STAT_CASES:
        for q in qs:
            (mb, eb), (ma, ea) = res["before"][f"{name}|{q}"], res["after"][f"{name}|{q}"]
            for k, t in enumerate(kw["t"]):
                z = (ma[k] - mb[k]) / np.hypot(ea[k], eb[k])
                lines.append(f"| {name} | {q} | {t:g} | {mb[k]:.5g} +- {eb[k]:.2g} | "
                             f"{ma[k]:.5g} +- {ea[k]:.2g} | {ma[k] / mb[k] - 1:+.2%} | {z:+.2f} |")
    return lines


def run(root, n, t, mass, threads=1, dt_factor=None):
    env = dict(os.environ, PYTHONPATH=str(root))
    out = subprocess.run([sys.executable, __file__, "--child", str(n), str(t), str(mass),
                          str(threads)] + ([] if dt_factor is None else [str(dt_factor)]),
                         env=env, capture_output=True, text=True, check=True, cwd=root)
    return json.loads(out.stdout.strip().splitlines()[-1])


def table(builds, res, cases):
    lines = ["| build | n | t | collisions | CPU s | collisions/s | ratio to 1e4 | bytes/particle |",
             "|---|---|---|---|---|---|---|---|"]
    for name, *_ in builds:
        for n, t in cases:
            rr = res.get((name, n, t))
            if not rr:
                continue
            rate = np.median([r["collisions"] / r["seconds"] for r in rr])
            base = res.get((name, 10_000, t))
            ratio = rate / np.median([r["collisions"] / r["seconds"] for r in base]) if base else np.nan
            lines.append(f"| {name} | {n:.0e} | {t:g} | {rr[0]['collisions']:.4g} | "
                         f"{np.median([r['seconds'] for r in rr]):.3f} | {rate:.3g} | "
                         f"{ratio:.2f} | {rr[0]['bytes']:.1f} |")
    return lines


def threads_table(n, t, repeats):
    """One replica of n particles on 1 and 2 threads, interleaved repeats:
    medians of CPU and wall seconds, the wall-time ratio."""
    rr = {1: [], 2: []}
    for rep in range(repeats):
        for k in (1, 2):
            rr[k].append(run(HERE.parent, n, t, MASS, k))
            print(f"# repeat {rep}: n = {n} on {k} threads: {rr[k][-1]}", flush=True)
    same = len({r["hash"] for r in rr[1] + rr[2]}) == 1
    ratios = [a["wall"] / b["wall"] for a, b in zip(rr[1], rr[2])]
    lines = ["", f"One replica of {n:.0e} particles to t = {t:g}, medians of {repeats} "
             f"interleaved repeats, load {os.getloadavg()[0]:.1f} at the end; wall-time "
             f"ratios 1 thread / 2 of each repeat {', '.join(f'{q:.2f}' for q in ratios)}, "
             f"median {np.median(ratios):.2f}",
             "| threads | collisions | CPU s | calling thread's CPU s | wall s | "
             "collisions per CPU s | wall speed-up | CPU speed-up of the calling thread | "
             "same bits |", "|---|---|---|---|---|---|---|---|---|"]
    w1 = np.median([r["wall"] for r in rr[1]])
    c1 = np.median([r["caller"] for r in rr[1]])
    for k in (1, 2):
        cpu = np.median([r["seconds"] for r in rr[k]])
        wall = np.median([r["wall"] for r in rr[k]])
        caller = np.median([r["caller"] for r in rr[k]])
        lines.append(f"| {k} | {rr[k][0]['collisions']} | {cpu:.2f} | {caller:.2f} | "
                     f"{wall:.2f} | {rr[k][0]['collisions'] / cpu:.3g} | {w1 / wall:.2f} | "
                     f"{c1 / caller:.2f} | {same} |")
    return lines


def numpy_child(n, t, mass):
    """``numpy_dsmc.run`` of the same case in this process: collisions and
    CPU seconds."""
    import time
    sys.path.insert(0, str(HERE))
    import numpy_dsmc as nd
    import expwave as ew
    t0 = time.process_time()
    coll, _ = nd.run(0.9, 1.0 / ew.coefficients(0.9, -1.0).gamma, n, mass, t, seed=100)
    print(json.dumps({"collisions": int(coll), "seconds": time.process_time() - t0}))


def numpy_table(n, t, repeats):
    """The core (one replica, one thread) against the NumPy version of the
    same algorithm at n particles, interleaved repeats: collisions per CPU
    second, the ratio per repeat and of the medians."""
    env = dict(os.environ, PYTHONPATH=str(HERE.parent))
    core, nump = [], []
    for rep in range(repeats):
        core.append(run(HERE.parent, n, t, MASS))
        out = subprocess.run([sys.executable, __file__, "--numpy-child", str(n), str(t),
                              str(MASS)], env=env, capture_output=True, text=True, check=True)
        nump.append(json.loads(out.stdout.strip().splitlines()[-1]))
        print(f"# repeat {rep}: core {core[-1]}, numpy {nump[-1]}", flush=True)
    rc = [r["collisions"] / r["seconds"] for r in core]
    rn = [r["collisions"] / r["seconds"] for r in nump]
    return ["", f"The core against numpy_dsmc.py at {n:.0e} particles to t = {t:g}, "
            f"{repeats} interleaved repeats, load {os.getloadavg()[0]:.1f} at the end",
            "| version | collisions | median CPU s | collisions per CPU s |", "|---|---|---|---|",
            f"| core | {core[0]['collisions']} | {np.median([r['seconds'] for r in core]):.3f} "
            f"| {np.median(rc):.3g} |",
            f"| NumPy | {nump[0]['collisions']} | {np.median([r['seconds'] for r in nump]):.3f} "
            f"| {np.median(rn):.3g} |",
            f"core over NumPy: {np.median(rc) / np.median(rn):.1f} (per repeat "
            + ", ".join(f"{a / b:.1f}" for a, b in zip(rc, rn)) + ")"]


def alternate(before, cases, repeats):
    """Each case "n:t" run `repeats` times by this build and by `before`,
    alternating (after, before, before, after, ...): the median CPU seconds
    of each build, the collisions per CPU second and after/before, and
    whether the two gave the same bits."""
    lines = ["| n | t | runs | before, median CPU s | after | before, collisions/s | after "
             "| after/before (time) | same bits |", "|---|---|---|---|---|---|---|---|---|"]
    for case in cases:
        n, t = int(float(case.split(":")[0])), float(case.split(":")[1])
        got = {"after": [], "before": []}
        for rep in range(repeats):
            order = (("after", HERE.parent), ("before", before))
            for name, root in (order if rep % 2 == 0 else order[::-1]):
                got[name].append(run(root, n, t, MASS))
        med = {k: float(np.median([r["seconds"] for r in v])) for k, v in got.items()}
        coll = {k: v[0]["collisions"] for k, v in got.items()}
        same = {r["hash"] for v in got.values() for r in v}
        lines.append(f"| {n:.0e} | {t:g} | {repeats} | {med['before']:.3f} | {med['after']:.3f} "
                     f"| {coll['before'] / med['before']:.3g} | {coll['after'] / med['after']:.3g} "
                     f"| {med['after'] / med['before']:.3f} | {'yes' if len(same) == 1 else 'no'} |")
        print(lines[-1], flush=True)
    return lines


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=pathlib.Path, help="a second build to compare")
    ap.add_argument("--before-max", type=int, default=400_000)
    ap.add_argument("--t-short", type=float, default=5.175)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--small-repeats", type=int, default=5,
                    help="runs of n = 1e4 in each repeat (they take a fraction of a second)")
    ap.add_argument("--statistics", type=pathlib.Path,
                    help="compare the results (not the speed) with the build in this checkout")
    ap.add_argument("--stat-replicas", type=int, default=32)
    ap.add_argument("--stat-dt-factor", type=float,
                    help="the statistics' after runs at this dt_factor")
    ap.add_argument("--threads-n", type=int, default=2_000_000,
                    help="particles of the run on 1 and 2 threads (0: none)")
    ap.add_argument("--threads-only", action="store_true",
                    help="only the run on 1 and 2 threads")
    ap.add_argument("--alternate", nargs="+", metavar="N:T",
                    help="only alternating runs of this build and --before at these cases")
    ap.add_argument("--dt-factors", type=float, nargs="+", default=[],
                    help="also run this build at these dt_factor (bit-changing)")
    ap.add_argument("--numpy", type=int, default=0, metavar="N",
                    help="only the core against numpy_dsmc.py at N particles to t = 51.75")
    ap.add_argument("--child", nargs="+", help=argparse.SUPPRESS)
    ap.add_argument("--numpy-child", nargs=3, help=argparse.SUPPRESS)
    ap.add_argument("--stat-child", nargs="+", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.child:
        return child(int(a.child[0]), float(a.child[1]), float(a.child[2]), int(a.child[3]),
                     float(a.child[4]) if len(a.child) > 4 else None)
    if a.numpy_child:
        return numpy_child(int(a.numpy_child[0]), float(a.numpy_child[1]),
                           float(a.numpy_child[2]))
    if a.numpy:
        lines = numpy_table(a.numpy, T_LONG, a.repeats)
        print("\n".join(lines))
        (HERE / "results").mkdir(exist_ok=True)
        (HERE / "results" / "dsmc_numpy.txt").write_text("\n".join(lines) + "\n")
        return 0
    if a.stat_child:
        return stat_child(int(a.stat_child[0]), int(a.stat_child[1]),
                          float(a.stat_child[2]) if len(a.stat_child) > 2 else None)
    if a.statistics:
        lines = statistics(a.statistics.resolve(), a.stat_replicas, a.stat_dt_factor)
        print("\n".join(lines))
        (HERE / "results").mkdir(exist_ok=True)
        name = ("dsmc_statistics.txt" if a.stat_dt_factor is None
                else f"dsmc_statistics_dt{a.stat_dt_factor:g}.txt")
        (HERE / "results" / name).write_text("\n".join(lines) + "\n")
        return 0
    if a.alternate:
        lines = alternate(a.before.resolve(), a.alternate, a.repeats)
        (HERE / "results").mkdir(exist_ok=True)
        (HERE / "results" / "dsmc_alternate.txt").write_text("\n".join(lines) + "\n")
        return 0
    builds = ([("after", HERE.parent, None)]
              + ([("before", a.before.resolve(), None)] if a.before else [])
              + [(f"after, dt_factor {f:g}", HERE.parent, f) for f in a.dt_factors])
    cases = [] if a.threads_only else [(n, T_LONG) for n in LONG] + [(n, a.t_short) for n in SHORT]
    res = {}
    for rep in range(a.repeats):
        for n, t in cases:
            for name, root, dtf in builds:
                if name == "before" and n > a.before_max:
                    continue
                for _ in range(a.small_repeats if n <= 10_000 else 1):
                    r = run(root, n, t, MASS, dt_factor=dtf)
                    res.setdefault((name, n, t), []).append(r)
                    print(f"# repeat {rep}: {name} n = {n} t = {t}: {r['collisions']} "
                          f"collisions, {r['seconds']:.3f} s", flush=True)
    lines = [f"e = 0.9 smooth, column {MASS}, one replica, one thread, CPU time, "
             f"medians of {a.repeats} interleaved repeats ({a.small_repeats} runs each "
             f"for n = 1e4), load {os.getloadavg()[0]:.1f} at the end"] + table(builds, res, cases)
    if a.threads_n:
        lines += threads_table(a.threads_n, a.t_short, a.repeats)
    print("\n".join(lines))
    (HERE / "results").mkdir(exist_ok=True)
    name = "dsmc_threads.txt" if a.threads_only else "dsmc_scale.txt"
    (HERE / "results" / name).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
