"""Reproducible random streams for tasks, replicas and ensembles.

Every random number in expwave comes from a stream named by a seed and a
task index.  Task ``i`` of a study seeded with ``seed`` uses child ``i`` of
``numpy.random.SeedSequence(seed)``, which is
``SeedSequence(seed, spawn_key=(i,))`` -- the same object that
``SeedSequence(seed).spawn(n)[i]`` returns, built without spawning the first
``i`` children.  Its bits depend only on ``(seed, i)``: not on the worker, the
process, the machine or the order in which tasks finish, so a study gives the
same bits in serial, on threads, on processes and on a cluster (for the same
build of the C core).

``seed=None`` draws fresh entropy from the operating system once, through
:func:`resolve_seed`; a caller records the resolved integer so that the run
can be repeated bit for bit.
"""
from __future__ import annotations

import operator

import numpy as np

__all__ = ["resolve_seed", "child_sequence", "child_state", "child_seed"]


def resolve_seed(seed) -> int:
    """The non-negative integer behind ``seed`` (fresh entropy for ``None``).

    Raises
    ------
    TypeError
        ``seed`` is neither ``None`` nor an integer.
    ValueError
        ``seed`` is negative.
    """
    if seed is None:
        return int(np.random.SeedSequence().entropy)
    if isinstance(seed, (bool, np.bool_)):
        raise TypeError("seed must be None or a non-negative integer, not bool")
    try:
        value = operator.index(seed)
    except TypeError:
        raise TypeError("seed must be None or a non-negative integer, not "
                        f"{type(seed).__name__}") from None
    if value < 0:
        raise ValueError(f"seed must be a non-negative integer, got {value}")
    return value


def _check_index(index) -> int:
    try:
        value = operator.index(index)
    except TypeError:
        raise TypeError("index must be a non-negative integer, not "
                        f"{type(index).__name__}") from None
    if value < 0:
        raise ValueError(f"index must be a non-negative integer, got {value}")
    return value


def child_sequence(seed, index) -> np.random.SeedSequence:
    """Child ``index`` of ``SeedSequence(seed)``, as ``spawn`` would give it."""
    return np.random.SeedSequence(resolve_seed(seed), spawn_key=(_check_index(index),))


def child_state(seed, index, words: int = 4) -> np.ndarray:
    """``words`` 64-bit words of state for task ``index`` (uint64 array).

    Four words seed a xoshiro256-type generator in the C core.
    """
    return child_sequence(seed, index).generate_state(int(words), np.uint64)


def child_seed(seed, index) -> int:
    """A 64-bit integer seed for task ``index``: what a task's ``seed=`` receives."""
    return int(child_state(seed, index, 1)[0])
