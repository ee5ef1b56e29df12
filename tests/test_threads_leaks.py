"""Resource behaviour: no reference or memory leaks, no global state.

Extended as more of the API exists; each public function gets a repeated-
call check that the process RSS and (on debug builds) the total reference
count stay flat.
"""
import gc
import sys
import threading

import numpy as np
import pytest

import expwave


def _rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def _flat(fn, n, warm=200):
    """Run fn n times after a warm-up; return (RSS growth KiB, refcount growth)."""
    for _ in range(warm):
        fn()
    gc.collect()
    rss0 = _rss_kib()
    ref0 = getattr(sys, "gettotalrefcount", lambda: 0)()
    for _ in range(n):
        fn()
    gc.collect()
    return _rss_kib() - rss0, getattr(sys, "gettotalrefcount", lambda: 0)() - ref0


def _coeff_scalar():
    expwave.coefficients(0.9, 0.5)


_ARR = np.linspace(0.5, 1.0, 64)


def _coeff_array():
    expwave.coefficients(_ARR, 0.5)


def _coeff_error():
    try:
        expwave.coefficients(2.0, 0.5)
    except ValueError:
        pass


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("fn,n", [
    (_coeff_scalar, 100_000), (_coeff_array, 100_000), (_coeff_error, 100_000),
    (lambda: expwave.beta_min(0.9), 20_000),       # a root search per call: fewer calls
], ids=["coefficients", "coefficients-array", "coefficients-error", "beta_min"])
def test_repeated_calls_do_not_leak(fn, n):
    rss, refs = _flat(fn, n)
    assert rss < 2048, f"RSS grew by {rss} KiB over {n} calls"
    assert abs(refs) < 100


def test_closure_threads_agree_with_serial():
    e = np.linspace(0.5, 1.0, 20001)
    serial = expwave.coefficients(e, 0.3).gamma
    results = [None] * 4

    def work(i):
        results[i] = expwave.coefficients(e, 0.3).gamma

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, serial)
