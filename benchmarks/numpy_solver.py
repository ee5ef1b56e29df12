"""The solver's scheme written again in plain NumPy, for the benchmarks.

This is a straightforward transcription of ``csrc/solver/*.c``,
``csrc/solver/reconstruct.c`` and ``csrc/solver/riemann.c``: the same mesh (uniform or
graded h_i = H (i/N)^q with H at the last output or, for delta > 0, at
tau = 10 if that is earlier, the last cell repeated beyond H), the same start
(discontinuity, or cell averages of (13) at t0), the same Strang splitting
sink(dt/2) hydro(dt) sink(dt/2) with the exact sink and the time-averaged
flux pressure, the same MUSCL-Hancock reconstruction (MC, minmod or van Leer
limiter on the non-uniform grid, positive rational predictor, in the cell
next to the vacuum zero slopes until the fan covers it and the vacuum-edge
profile after that), the same acoustic Riemann solver with the
two-rarefaction fallback at strong rarefactions (P* = 0 where vacuum opens
between the fronts) and the two-shock correction at strong compressions, the same vacuum (the exact front law once the fan covers cell 0) and
undisturbed boundary fluxes,
the isentropic reset of the cell next to the vacuum, the dual-energy
switch (``dual_energy``; 0 turns it off, as in the C solver), the a posteriori
first-order repair of non-physical cells, the head-synchronised time step
and the growing active region.

Each part is a whole-array NumPy expression over the active cells (the
per-step control flow stays in Python, as it would in any NumPy code).
The only scalar Python loop is the repair, which touches a few cells in a
few steps.  The arithmetic is written in the C code's evaluation order, so
the two agree to round-off (pow and the summation order of the diagnostics
may differ in the last bits).

It keeps only what the benchmarks need: the fields, the kinetic energy and
the momentum at the output times, the dissipated energy, steps and cell
updates.
"""
from __future__ import annotations

import math

import numpy as np

_TOL = 1e-10                     # EW_SV_CLEAN_TOL of solver/boundary.c
_INF = math.inf


class NonPhysical(FloatingPointError):
    pass


def _minmod3(a, b, c):
    return np.where((a > 0) & (b > 0) & (c > 0), np.minimum(a, np.minimum(b, c)),
                    np.where((a < 0) & (b < 0) & (c < 0),
                             np.maximum(a, np.maximum(b, c)), 0.0))


def _limit_mc(dL, dR, wL, wR, bL, bR):
    return _minmod3(wL * dL + wR * dR, bL * dL, bR * dR)


def _limit_minmod(dL, dR, wL, wR, bL, bR):
    return np.where(dL * dR <= 0, 0.0,
                    np.where(dL > 0, np.minimum(dL, dR), np.maximum(dL, dR)))


def _limit_vanleer(dL, dR, wL, wR, bL, bR):
    p = dL * dR
    with np.errstate(divide="ignore", invalid="ignore"):
        hm = 2.0 * dL * dR / (dL + dR)
    return np.where(p <= 0, 0.0, _minmod3(hm, bL * dL, bR * dR))


_LIMITERS = {"mc": _limit_mc, "minmod": _limit_minmod, "vanleer": _limit_vanleer}
_STATE = ("V", "u", "e", "Vn", "un", "en", "rho", "P", "C", "Pf",
          "rL", "uL", "pL", "cL", "rR", "uR", "pR", "cR", "us", "ps", "pu")


class Solver:
    """One run of the scheme; see :func:`simulate`."""

    def __init__(self, gamma, delta, t_last, cells, order=2, mesh="graded",
                 cfl=1.0, t0=0.0, limiter="mc", riemann="acoustic",
                 grading=2.5, buffer=8, dual_energy=0.0):
        g = float(gamma)
        self.eta = float(dual_energy)
        self.entropy_cells = 0
        self.vacuum_faces = 0
        self.g, self.gm1, self.ig = g, g - 1.0, 1.0 / g
        self.ggm1 = g * (g - 1.0)
        self.esc = 2.0 / (g - 1.0)
        self.z = (g - 1.0) / (2.0 * g)
        self.iz = 1.0 / self.z
        self.delta = float(delta)
        self.order, self.graded = int(order), mesh == "graded"
        self.q = float(grading)
        self.cfl, self.t0 = float(cfl), float(t0)
        self.limit = _LIMITERS[limiter]
        self.two_rarefaction_only = riemann == "two-rarefaction"
        self.N, self.buffer = int(cells), int(buffer)
        # the designed span (solver/mesh.c): for delta > 0 at most H at tau = 10
        self.H = self.head_exact(t_last)
        if self.delta > 0:
            self.H = min(self.H, math.log(10.0) / self.delta)
        self.cap = self.N + self.buffer + max(self.N // 8, 64)
        for name in _STATE:
            setattr(self, name, np.zeros(self.cap + 4))
        self._mesh(self.cap)
        self.n = 0
        self.edge = False
        self.steps = self.cell_updates = self.repairs = 0
        self.dissipated = 0.0

    # -- geometry (solver/mesh.c) ------------------------------------------
    def head_exact(self, t):
        d = self.delta
        x = d * t
        if not d > 0:
            return t
        if x < 2.0 ** -30:              # ew_head_of: the series
            return t * (1.0 - x * (0.5 - x / 3.0))
        return math.log1p(x) / d

    def head_time(self, h):
        d = self.delta
        y = d * h
        if not d > 0:
            return h
        if y < 2.0 ** -30:              # ew_sv_head_time: the series
            return h * (1.0 + y * (0.5 + y / 6.0))
        return math.expm1(y) / d

    def face(self, i):
        N, H = self.N, self.H
        if i <= N:
            if i == N:
                return H
            s = i / N
            if self.graded:
                return H * s * s if self.q == 2.0 else H * math.pow(s, self.q)
            return H * s
        return H + (i - N) * (H - self.face(N - 1))

    def _mesh(self, cap):
        L = cap + 2
        hf = np.zeros(cap + 4)
        hf[:] = [self.face(i) for i in range(cap + 4)]
        dh = hf[1:L + 1] - hf[:L]
        h = 0.5 * (hf[:L] + hf[1:L + 1])
        DL = np.empty(L)
        DL[0] = h[0]
        DL[1:] = h[1:] - h[:-1]
        DR = 0.5 * (dh + (hf[2:L + 2] - hf[1:L + 1]))
        bL = np.zeros(L)
        bL[1:] = 1.0 + dh[:-1] / dh[1:]
        self.hf, self.dh, self.idh, self.h = hf, dh, 1.0 / dh, h
        self.gL, self.gR = 1.0 / DL, 1.0 / DR
        self.wL, self.wR = DR / (DL + DR), DL / (DL + DR)
        self.bL, self.bR = bL, 1.0 + (hf[2:L + 2] - hf[1:L + 1]) / dh

    def grow(self, n_new, t):
        if n_new > self.cap:
            cap = max(2 * self.cap, n_new)
            for name in _STATE:
                a = np.zeros(cap + 4)
                old = getattr(self, name)
                a[:old.size] = old
                setattr(self, name, a)
            self.cap = cap
            self._mesh(cap)
        n = self.n
        if n_new > n:
            P = self.Pinf(t)
            s = slice(n, n_new)
            self.V[s] = 1.0
            self.u[s] = 0.0
            self.e[s] = P / self.ggm1
            self.rho[s] = 1.0
            self.P[s] = P
            self.C[s] = math.sqrt(P)
            self.Pf[s] = P
        self.n = n_new

    def Pinf(self, t):
        tau = 1.0 + self.delta * t
        return 1.0 / (tau * tau)

    # -- start (solver/init.c) ---------------------------------------------
    def init_classical(self, t0):
        g, k, U = self.g, (self.g - 1.0) / (self.g + 1.0), self.esc
        n = self.n
        a, b = self.hf[:n], self.hf[1:n + 1]
        fan = a < t0
        a, b = a[fan], b[fan]
        m = b - a
        bf = np.minimum(b, t0)

        def I(lo, hi, mm):
            return t0 * ((hi / t0) ** (mm + 1.0) - (lo / t0) ** (mm + 1.0)) / (mm + 1.0)

        Ik, I2k, Iv = I(a, bf, k), I(a, bf, 2.0 * k), I(a, bf, -2.0 / (g + 1.0))
        w = bf - a
        IV, Iu = Iv, -U * (w - Ik)
        IE = 0.5 * U * U * (w - 2.0 * Ik + I2k) + I2k / self.ggm1
        rest = b - bf
        IV = IV + rest
        IE = IE + np.where(rest > 0, rest * self.Pinf(t0) / self.ggm1, 0.0)
        V, u, E = IV / m, Iu / m, IE / m
        e = E - 0.5 * u * u
        j = np.flatnonzero(fan)
        self.V[j], self.u[j], self.e[j] = V, u, e
        self.rho[j] = 1.0 / V
        self.P[j] = self.ggm1 * self.rho[j] * e
        self.C[j] = np.sqrt(self.rho[j] * self.P[j])
        self.Pf[j] = self.P[j]

    # -- the parts of one step ---------------------------------------------
    def sink(self, tau):
        n, x0 = self.n, self.delta * tau
        if x0 == 0.0:
            return
        C, e = self.C[:n], self.e[:n]
        x = x0 * C
        q = 1.0 / (1.0 + x)
        q2 = q * q
        self.dissipated += float(np.dot(e * x * (2.0 + x) * q2, self.dh[:n]))
        e *= q2
        self.P[:n] *= q2
        C *= q

    def flux_pressure(self, dt):
        n, a = self.n, 0.5 * self.delta * dt
        if a == 0.0:
            self.Pf[:n] = self.P[:n]
            return
        y = a * self.C[:n]
        self.Pf[:n] = self.P[:n] / (1.0 - y * y)

    def ghost(self, Pinf):
        n, C = self.n, math.sqrt(Pinf)
        self.V[n], self.u[n], self.e[n] = 1.0, 0.0, Pinf / self.ggm1
        self.rho[n], self.P[n], self.Pf[n], self.C[n] = 1.0, Pinf, Pinf, C
        self.rR[n], self.uR[n], self.pR[n], self.cR[n] = 1.0, 0.0, Pinf, C

    def reconstruct(self, dt):
        n = self.n
        rho, u, P, C = self.rho, self.u, self.Pf, self.C
        rL, uL, pL, cL = self.rL, self.uL, self.pL, self.cL
        rR, uR, pR, cR = self.rR, self.uR, self.pR, self.cR
        if self.order == 1:
            rR[:n] = rL[1:n + 1] = rho[:n]
            uR[:n] = uL[1:n + 1] = u[:n]
            pR[:n] = pL[1:n + 1] = P[:n]
            cR[:n] = cL[1:n + 1] = C[:n]
            return
        if n >= 1:                      # the cell next to the vacuum
            rR[0] = rL[1] = rho[0]
            uR[0] = uL[1] = u[0]
            pR[0] = pL[1] = P[0]
            cR[0] = cL[1] = C[0]
        if n < 2:
            return
        if self.edge:                   # the vacuum-edge profile of cell 0
            self._vacuum_edge(0.5 * dt)
        c, lo, hi = slice(1, n), slice(0, n - 1), slice(2, n + 1)
        f1 = slice(2, n + 1)
        gL, gR, wL, wR = self.gL[c], self.gR[c], self.wL[c], self.wR[c]
        bL, bR, lim = self.bL[c], self.bR[c], self.limit
        rc, uc, pc = rho[c], u[c], P[c]
        sr = lim((rc - rho[lo]) * gL, (rho[hi] - rc) * gR, wL, wR, bL, bR)
        su = lim((uc - u[lo]) * gL, (u[hi] - uc) * gR, wL, wR, bL, bR)
        sp = lim((pc - P[lo]) * gL, (P[hi] - pc) * gR, wL, wR, bL, bR)
        hdt, g = 0.5 * dt, self.g
        half = 0.5 * self.dh[c]
        x = hdt * rc * su
        xp, xm = np.maximum(x, 0.0), np.maximum(-x, 0.0)
        fr = (1.0 + xm) / (1.0 + xp)
        fp = (1.0 + g * xm) / (1.0 + g * xp)
        du = -hdt * self.ig * sp
        a = sr * half
        rR[c] = (rc - a) * fr
        rL[f1] = (rc + a) * fr
        a = su * half
        uR[c] = uc - a + du
        uL[f1] = uc + a + du
        a = sp * half
        pR[c] = (pc - a) * fp
        pL[f1] = (pc + a) * fp
        cR[c] = cL[f1] = C[c]

    def _two_rarefaction(self, f):
        rl, ul, pl = self.rL[f], self.uL[f], self.pL[f]
        rr, ur, pr = self.rR[f], self.uR[f], self.pR[f]
        al, ar = np.sqrt(pl / rl), np.sqrt(pr / rr)
        num = al + ar - 0.5 * self.gm1 * (ur - ul)
        if np.isnan(num).any():
            raise NonPhysical("non-finite face state")
        vac = ~(num > 0.0)              # vacuum between the two fronts
        with np.errstate(divide="ignore", invalid="ignore"):
            zl, zr = pl ** self.z, pr ** self.z
            zs = num / (al / zl + ar / zr)
            Ps = zs ** self.iz
            us = 0.5 * ((ul + self.esc * al * (1.0 - zs / zl))
                        + (ur - self.esc * ar * (1.0 - zs / zr)))
        ps = Ps * self.ig
        pu = ps * us
        if vac.any():
            self.vacuum_faces += int(vac.sum())
            usv = 0.5 * ((ul + self.esc * al) + (ur - self.esc * ar))
            if not np.all(np.abs(usv[vac]) < _INF):
                raise NonPhysical("non-finite face state")
            us = np.where(vac, usv, us)
            ps = np.where(vac, 0.0, ps)
            pu = np.where(vac, 0.0, pu)
        self.us[f], self.ps[f], self.pu[f] = us, ps, pu

    def _two_shock(self, f, P0):
        g, ig = self.g, self.ig
        b = 0.5 * (g + 1.0) * ig
        pl, pr, ul, ur = self.pL[f], self.pR[f], self.uL[f], self.uR[f]
        cl, cr = self.cL[f], self.cR[f]
        wl = cl * np.sqrt(1.0 + b * np.maximum(P0 / pl - 1.0, 0.0))
        wr = cr * np.sqrt(1.0 + b * np.maximum(P0 / pr - 1.0, 0.0))
        inv = 1.0 / (wl + wr)
        Ps = (wr * pl + wl * pr - g * wl * wr * (ur - ul)) * inv
        us = (wl * ul + wr * ur - ig * (pr - pl)) * inv
        keep = ~(Ps > 0.0)              # keep the (positive) acoustic value
        if keep.any():
            ic = 1.0 / (cl + cr)
            Ps = np.where(keep, P0, Ps)
            us = np.where(keep, (cl * ul + cr * ur - ig * (pr - pl)) * ic, us)
        ps = Ps * ig
        self.us[f], self.ps[f], self.pu[f] = us, ps, ps * us

    def riemann(self, f0, f1):
        if f1 <= f0:
            return
        f = slice(f0, f1)
        if self.two_rarefaction_only:
            self._two_rarefaction(f)
            return
        g, ig = self.g, self.ig
        cl, cr = self.cL[f], self.cR[f]
        uL, uR, pL, pR = self.uL[f], self.uR[f], self.pL[f], self.pR[f]
        inv = 1.0 / (cl + cr)
        Ps = (cr * pL + cl * pR - g * cl * cr * (uR - uL)) * inv
        u = (cl * uL + cr * uR - ig * (pR - pL)) * inv
        rare = (Ps < 0.5 * pL) | (Ps < 0.5 * pR)
        comp = ~rare & ((Ps > 1.5 * pL) | (Ps > 1.5 * pR))
        ps = Ps * ig
        self.us[f], self.ps[f], self.pu[f] = u, ps, ps * u
        if rare.any():
            self._two_rarefaction(np.flatnonzero(rare) + f0)
        if comp.any():
            j = np.flatnonzero(comp)
            self._two_shock(j + f0, Ps[j])

    def _vacuum_edge(self, hdt):
        g, U = self.g, self.esc
        beta, k = 2.0 / (g + 1.0), self.gm1 / (g + 1.0)
        b = self.hf[1]
        r = self.rho[0] / (1.0 - beta)
        u = -U + (1.0 + k) * (self.u[0] + U)
        P = (1.0 + 2.0 * k) * self.Pf[0] / (1.0 - beta)
        uh, Ph = k * (u + U) / b, beta * g * P / b
        x = hdt * r * uh
        xp, xm = max(x, 0.0), max(-x, 0.0)
        r *= (1.0 + xm) / (1.0 + xp)
        P *= (1.0 + g * xm) / (1.0 + g * xp)
        u -= hdt * self.ig * Ph
        self.rL[1], self.uL[1], self.pL[1] = r, u, P
        self.cL[1] = math.sqrt(r * P)

    def boundary_fluxes(self, Pinf):
        n = self.n
        if self.edge and self.order == 2:   # the exact front law
            us0 = -self.esc
        else:
            us0 = self.uR[0] - self.esc * math.sqrt(self.pR[0] / self.rR[0])
        self.us[0], self.ps[0], self.pu[0] = us0, 0.0, 0.0
        cl, cr = self.cL[n], self.cR[n]
        u = (cl * self.uL[n] - self.ig * (Pinf - self.pL[n])) / (cl + cr)
        self.us[n], self.ps[n] = u, Pinf * self.ig
        self.pu[n] = self.ps[n] * u

    def update(self, dt):
        n = self.n
        k = dt * self.idh[:n]
        ps, pu, us = self.ps, self.pu, self.us
        du = -k * (ps[1:n + 1] - ps[:n])
        dE = -k * (pu[1:n + 1] - pu[:n])
        u0 = self.u[:n]
        Vi = self.V[:n] + k * (us[1:n + 1] - us[:n])
        ei = self.e[:n] + dE - du * (u0 + 0.5 * du)
        if self.eta > 0.0:              # dual-energy switch (not in cell 0)
            w = np.maximum(np.abs(us[:n] - u0), np.abs(us[1:n + 1] - u0))
            sw = (ei < self.eta * w * w) & (Vi > 0) & (Vi < _INF)
            sw[:1] = False
            j = np.flatnonzero(sw)
            if j.size:
                ei[j] = self.e[j] * (self.V[j] / Vi[j]) ** self.gm1
                self.entropy_cells += j.size
        r = 1.0 / Vi
        Pi = self.ggm1 * r * ei
        ui = u0 + du
        self.Vn[:n], self.un[:n], self.en[:n] = Vi, ui, ei
        self.rho[:n], self.P[:n] = r, Pi
        with np.errstate(invalid="ignore"):
            self.C[:n] = np.sqrt(r * Pi)
        ok = (Vi > 0) & (Vi < _INF) & (ei > 0) & (ei < _INF) & (np.abs(ui) < _INF)
        return not ok.all()

    def update_cell(self, dt, i):
        k = dt * self.idh[i]
        du = -k * (self.ps[i + 1] - self.ps[i])
        dE = -k * (self.pu[i + 1] - self.pu[i])
        u0 = self.u[i]
        Vn = self.V[i] + k * (self.us[i + 1] - self.us[i])
        en = self.e[i] + dE - du * (u0 + 0.5 * du)
        if i > 0 and self.eta > 0.0:
            w = max(abs(self.us[i] - u0), abs(self.us[i + 1] - u0))
            if en < self.eta * w * w and 0.0 < Vn < _INF:
                en = self.e[i] * math.pow(self.V[i] / Vn, self.gm1)
        r = 1.0 / Vn
        Pn = self.ggm1 * r * en
        self.Vn[i], self.un[i], self.en[i] = Vn, u0 + du, en
        self.rho[i], self.P[i] = r, Pn
        self.C[i] = math.sqrt(r * Pn) if r * Pn >= 0 else math.nan

    def cell_ok(self, i):
        V, e, u = self.Vn[i], self.en[i], self.un[i]
        return 0.0 < V < _INF and 0.0 < e < _INF and abs(u) < _INF

    def donor_face(self, f):
        if f > 0:
            i = f - 1
            r = 1.0 / self.V[i]
            self.rL[f], self.uL[f], self.pL[f] = r, self.u[i], self.Pf[i]
            self.cL[f] = math.sqrt(r * self.Pf[i])
        if f < self.n:
            r = 1.0 / self.V[f]
            self.rR[f], self.uR[f], self.pR[f] = r, self.u[f], self.Pf[f]
            self.cR[f] = math.sqrt(r * self.Pf[f])

    def repair(self, dt, Pinf, rounds=4):
        n = self.n
        for _ in range(rounds):
            any_bad = False
            for i in range(n):
                if self.cell_ok(i):
                    continue
                any_bad = True
                for f in (i, i + 1):
                    self.donor_face(f)
                    if f == 0 or f == n:
                        self.boundary_fluxes(Pinf)
                    else:
                        self.riemann(f, f + 1)
                    self.repairs += 1
                for j in range(max(i - 1, 0), min(i + 2, n)):
                    self.update_cell(dt, j)
            if not any_bad:
                return -1
        for i in range(n):
            if not self.cell_ok(i):
                return i
        return -1

    def cfl_dt(self):
        n = self.n
        m = float(np.max(self.C[:n] * np.maximum(self.idh[:n] - 0.5 * self.delta, 0.0)))
        return 1.0 / m if m > 0.0 else _INF

    def last_disturbed(self, t):
        n, look = self.n, self.buffer
        lo = n - look if look < n else 0
        tau = 1.0 + self.delta * t
        einf = 1.0 / (tau * tau * self.ggm1)
        s = slice(lo, n)
        dist = ((np.abs(self.u[s]) * tau > _TOL) | (np.abs(self.V[s] - 1.0) > _TOL)
                | (np.abs(self.e[s] - einf) > _TOL * einf))
        j = np.flatnonzero(dist)
        return lo + int(j[-1]) if j.size else -1

    # -- the run (solver/driver.c) --------------------------------------------------
    def start(self):
        """The initial state; returns (t, head, kink offset, sync face)."""
        t = self.t0
        head = 0.0
        if t > 0.0:
            fan = 0
            while self.face(fan) < t:
                fan += 1
            self.grow(fan + self.buffer, t)
            self.init_classical(t)
            head = t
        else:
            self.grow(self.buffer, 0.0)
        kink = head - self.head_exact(t)
        sync = 1
        while self.hf[sync] <= head:
            sync += 1
        return t, kink, sync

    def step_size(self, t, t_k, kink, sync):
        """Step 1: the end t1 of the step, whether it is synchronised with
        the head, and the next sync face."""
        dt = self.cfl * self.cfl_dt()
        synced, t_sync = False, 0.0
        if self.cfl == 1.0:
            tf = self.head_time(self.hf[sync] - kink)
            while tf <= t:
                sync += 1
                tf = self.head_time(self.hf[sync] - kink)
            if tf - t <= dt:
                dt, t_sync, synced = tf - t, tf, True
        if not dt > 0.0:
            raise NonPhysical(f"time step not positive at t = {t}")
        last = False
        if dt >= t_k - t:
            dt, last = t_k - t, True
            synced = synced and t_sync == t_k
        elif not synced and dt > 0.5 * (t_k - t):
            dt = 0.5 * (t_k - t)
        return (t_k if last else (t_sync if synced else t + dt)), synced, sync

    def hydro(self, t, t1):
        """Step 3: the hydro step from the state after the first sink half."""
        g, dt = self.g, t1 - t
        Pinf = 1.0 / ((1.0 + self.delta * t) * (1.0 + self.delta * t1))
        self.flux_pressure(dt)
        self.ghost(Pinf)
        self.reconstruct(dt)
        self.riemann(1, self.n)
        self.boundary_fluxes(Pinf)
        K0 = self.P[0] * math.pow(self.V[0], g)
        bad = self.update(dt)
        V0 = self.Vn[0]
        if 0.0 < V0 < _INF:     # isentropic cell next to the vacuum
            P0 = K0 * math.pow(V0, -g)
            self.en[0] = P0 * V0 / self.ggm1
            self.P[0], self.rho[0] = P0, 1.0 / V0
            self.C[0] = math.sqrt(P0 / V0)
        if bad:
            i = self.repair(dt, Pinf)
            if i >= 0:
                raise NonPhysical(f"non-physical state at cell {i}, t = {t1}")
        self.V, self.Vn = self.Vn, self.V
        self.u, self.un = self.un, self.u
        self.e, self.en = self.en, self.e

    def frame(self, t_k):
        n = self.n
        u, dh = self.u[:n].copy(), self.dh[:n].copy()
        return {"t": t_k, "h": self.h[:n].copy(), "dh": dh, "u": u,
                "rho": self.rho[:n].copy(), "P": self.P[:n].copy(),
                "kinetic": float(np.sum(0.5 * u * u * dh)),
                "momentum": float(np.sum(np.abs(u) * dh)),
                "steps": self.steps, "cell_updates": self.cell_updates}

    def run(self, t_out):
        """The driver of the C solver (csrc/solver/driver.c): Strang steps to
        each output time, the active region kept `buffer` clean cells ahead."""
        out = []
        t, kink, sync = self.start()
        for t_k in t_out:
            while t < t_k:
                t1, synced, sync = self.step_size(t, t_k, kink, sync)
                dt = t1 - t
                # whether the fan covers cell 0 (the vacuum edge, MC only)
                self.edge = (self.order == 2 and self.limit is _limit_mc
                             and self.head_exact(t) + kink >= self.hf[1] * (1.0 - 1e-9))
                self.sink(0.5 * dt)                 # Step 2. sink, first half
                self.hydro(t, t1)                   # Step 3. hydro
                self.sink(0.5 * dt)                 # Step 4. sink, second half
                t = t1
                self.steps += 1
                if synced:
                    sync += 1
                self.cell_updates += self.n
                # Step 5. keep `buffer` clean cells ahead of the disturbance
                j = self.last_disturbed(t)
                if j >= 0:
                    self.grow(j + 1 + self.buffer, t)
            out.append(self.frame(t_k))
        return out

def simulate(gamma, delta, t, cells=200, order=2, mesh="graded", cfl=1.0,
             t0=0.0, limiter="mc", riemann="acoustic", grading=2.5, buffer=8,
             dual_energy=None):
    """Run the NumPy scheme; returns (list of output dicts, Solver).

    ``dual_energy=None`` takes the C solver's default (0 if the installed
    solver has no such switch)."""
    if dual_energy is None:
        dual_energy = c_dual_energy_default()
    tt = [float(x) for x in np.atleast_1d(t)]
    s = Solver(gamma, delta, tt[-1], cells, order, mesh, cfl, t0, limiter,
               riemann, grading, buffer, dual_energy)
    return s.run(tt), s


def c_dual_energy_default():
    """The default ``dual_energy`` of expwave.simulate (0.0 if it has none)."""
    import inspect

    import expwave
    par = inspect.signature(expwave.simulate).parameters.get("dual_energy")
    return 0.0 if par is None else float(par.default)
