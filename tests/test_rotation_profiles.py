"""T_rot/T_tr inside the rough-sphere wave: the relaxing Navier-Stokes model
against the particles (docs/solver.md, section 13.3)."""
import numpy as np

import expwave

SEED = 20261228          # benchmarks/model_table.py's seed of the (0.9, 0.5) row


def test_relaxing_navier_stokes_meets_the_particles_ratio_inside_the_wave():
    """At (0.9, 0.5), tau = 10, the mass-weighted mean of theta_model -
    theta_particles over 1 < h < H(t) is within 0.02.  With the heat flux
    split in equal halves of kappa between grad T_tr and grad T_rot (and
    all of mu in T_tr) it was +0.033 with these particles (+0.026 with
    another seed); split by the theory's parts X_rot, Y_rot it is +0.012
    (+0.005).  96 replicas: the seed-to-seed spread of the mean is about
    0.005.  The euler/relaxing model, without heat flux, is far outside."""
    c = expwave.coefficients(0.9, 0.5)
    t = [9.0 / c.delta]
    head = float(expwave.wave_head(t[0], float(c.delta)))
    part = expwave.dsmc(c, t=t, replicas=96, seed=SEED)
    h = np.asarray(part.h, float)
    h = h[0] if h.ndim == 2 else h
    dh = np.broadcast_to(np.asarray(part.dh, float), np.shape(part.u))[0]
    m = (h > 1.0) & (h < head)
    tp = part.T_rot[0][m] / part.T_tr[0][m]
    w = dh[m] / np.sum(dh[m])

    def signed(transport):
        sol = expwave.simulate(c, t, cells=200, transport=transport, rotation="relaxing")
        return float(np.sum((np.interp(h[m], sol.h[0], sol.theta(0)) - tp) * w))

    assert abs(signed("navier-stokes")) < 0.02
    assert signed("euler") > 0.04
