"""The ensemble statistics: mean and standard error over replicas.

One definition for the whole package: :func:`expwave.ensemble`,
:func:`expwave.ensemble_stats` and the particle simulations' ``replicas=``
all reduce their replicas here, so the same per-replica results give the
same bits whichever of them ran the replicas.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["mean_sem"]


def mean_sem(stack):
    """Mean and standard error of the mean over the first axis.

    ``stack`` holds one row per replica (R rows).  The mean is the sum in
    replica order over R; the standard error is the sample standard
    deviation (ddof = 1) over sqrt(R), NaN for R = 1.  Integer input is
    reduced in float64, complex input keeps its dtype for the mean and gives
    a real standard error.
    """
    x = np.asarray(stack)
    x = x.astype(np.result_type(x.dtype, np.float64), copy=False)
    R = x.shape[0]
    mean = x.mean(axis=0)
    if R > 1:
        sem = x.std(axis=0, ddof=1) / math.sqrt(R)
    else:
        sem = np.full(np.shape(mean), np.nan)
    return mean, sem
