"""The DSMC algorithm of ``csrc/dsmc/`` in whole-array NumPy, for timing.

Same method as the C core: particles of mass w on a line, a symmetric step
(move dt/2, sort, collide, move dt/2), cells of Nc consecutive particles with
a random first-cell size, density (k - 2) w / span, no-time-counter
candidates with the bound g_max = 2 max |v - vbar| and stochastic rounding,
pairs drawn uniformly in the cell and accepted with g/g_max, impact normals
with density (g.n) on the hemisphere, the rough-sphere collision rule, a
specular wall at x = mass, dt = dt_factor / (largest collision frequency
over blocks of 256 particles).

The candidates of a step are drawn for all cells at once; accepted pairs
that share a particle are applied in successive waves so that every
collision sees the velocities the earlier ones left (the order differs from
the C loop, so results agree statistically, not bit for bit).  Smooth
spheres only (beta = -1), which is what the benchmark times.
"""
from __future__ import annotations

import math

import numpy as np


def run(e, T0, particles, mass, t_end, cell=10, dt_factor=0.2, seed=1):
    """Run to t_end; returns (collisions, kinetic energy of the bins of 25)."""
    rng = np.random.default_rng(seed)
    n = particles
    w = mass / n
    x = np.sort(rng.uniform(0.0, mass, n))
    v = rng.normal(0.0, math.sqrt(T0), (n, 3))
    eta_n = 0.5 * (1.0 + e)
    block = 256
    t = 0.0
    collisions = 0

    def cell_bounds():
        kmin = max(3, (cell + 1) // 2)
        first = kmin + int(rng.integers(cell))
        starts = np.arange(first, n, cell)
        starts = np.concatenate([[0], starts])
        if n - starts[-1] < kmin:
            starts = starts[:-1]
        ends = np.append(starts[1:], n)
        return starts, ends

    def nu_max():
        nb = n // block
        if nb == 0:
            return 1.0
        xs = x[: nb * block].reshape(nb, block)
        vs = v[: nb * block].reshape(nb, block, 3)
        span = xs[:, -1] - xs[:, 0]
        T = np.sum(np.var(vs, axis=1, ddof=1), axis=1) / 3.0
        dens = (block - 2) * w / span
        return float(np.max(dens * 4.0 * np.sqrt(np.pi * T)))

    def move(dt):
        x[:] += v[:, 0] * dt
        out = x > mass
        x[out] = 2.0 * mass - x[out]
        v[out, 0] = -v[out, 0]

    nu = nu_max()
    while t < t_end:
        dt = min(dt_factor / nu, t_end - t)
        move(0.5 * dt)
        order = np.argsort(x, kind="stable")
        x[:] = x[order]
        v[:] = v[order]
        starts, ends = cell_bounds()
        k = ends - starts
        cid = np.repeat(np.arange(len(k)), k)
        vbar = np.add.reduceat(v, starts, axis=0) / k[:, None]
        dev2 = np.sum((v - vbar[cid]) ** 2, axis=1)
        gmax = 2.0 * np.sqrt(np.maximum.reduceat(dev2, starts))
        span = x[ends - 1] - x[starts]
        with np.errstate(divide="ignore", invalid="ignore"):
            M = np.where((k >= 3) & (span > 0),
                         0.5 * k * (k - 2) * w * np.pi * gmax * dt / span, 0.0)
        m = np.floor(M).astype(np.int64)
        m += rng.random(len(M)) < (M - m)
        cc = np.repeat(np.arange(len(k)), m)
        if cc.size:
            kk = k[cc]
            a = rng.integers(0, kk)
            b = rng.integers(0, kk - 1)
            b = np.where(b >= a, b + 1, b)
            a = a + starts[cc]
            b = b + starts[cc]
            g = v[a] - v[b]
            g2 = np.sum(g * g, axis=1)
            u = rng.random(cc.size) * gmax[cc]
            acc = u * u < g2
            a, b = a[acc], b[acc]
            while a.size:
                # one wave: the pairs in which both particles appear for
                # the first time in the list (the first pair always does)
                ids = np.stack([a, b], axis=1).ravel()
                _, idx = np.unique(ids, return_index=True)
                mark = np.zeros(ids.size, dtype=bool)
                mark[idx] = True
                keep = np.flatnonzero(mark[0::2] & mark[1::2])
                ia, ib = a[keep], b[keep]
                g = v[ia] - v[ib]
                gn = np.linalg.norm(g, axis=1)
                gh = g / gn[:, None]
                r = rng.normal(size=(keep.size, 3))
                r /= np.linalg.norm(r, axis=1)[:, None]
                nrm = gh + r
                nrm /= np.linalg.norm(nrm, axis=1)[:, None]
                J = -eta_n * np.sum(g * nrm, axis=1)[:, None] * nrm
                v[ia] += J
                v[ib] -= J
                collisions += keep.size
                rest = np.ones(a.size, dtype=bool)
                rest[keep] = False
                a, b = a[rest], b[rest]
        move(0.5 * dt)
        nu = nu_max()
        t += dt
    order = np.argsort(x, kind="stable")
    v = v[order]
    nb = n // 25
    vb = v[: nb * 25, 0].reshape(nb, 25)
    ke = 0.5 * 25 * w * np.sum(vb.mean(1) ** 2 - vb.var(1, ddof=1) / 25)
    return collisions, float(ke)
