/*
 * sort.c -- keep the particles ordered by position.
 *
 * After a streaming step of a fraction of a collision time each particle
 * has passed only a few neighbours, so insertion sort costs O(n + moves).
 * Only the (x, id) keys move; dsmc.c gathers the velocity arrays into the
 * sorted order every few steps.
 */
#include "dsmc/dsmc_impl.h"

size_t
ew_dsmc_sort_keys_(dsmc_key *key, size_t n)
{
    size_t i, moves = 0;

    for (i = 1; i < n; i++) {
        dsmc_key ki;
        size_t j;
        if (!(key[i].x < key[i - 1].x))
            continue;
        ki = key[i];
        j = i;
        do {
            key[j] = key[j - 1];
            j--;
        } while (j > 0 && ki.x < key[j - 1].x);
        key[j] = ki;
        moves += i - j;
    }
    return moves;
}
