/*
 * sort.c -- keep the particles ordered by position.
 *
 * After a streaming step of a fraction of a collision time each particle
 * has passed only a few neighbours, so insertion sort costs O(n + moves).
 * The seven arrays are moved together (structure of arrays).
 */
#include "dsmc/dsmc_impl.h"

size_t
ew_dsmc_sort_(double *x, double *vx, double *vy, double *vz,
              double *wx, double *wy, double *wz, size_t n)
{
    size_t i, moves = 0;

    for (i = 1; i < n; i++) {
        double xi, a, b, c, d, e, f;
        size_t j;
        if (!(x[i] < x[i - 1]))
            continue;
        xi = x[i]; a = vx[i]; b = vy[i]; c = vz[i]; d = wx[i]; e = wy[i]; f = wz[i];
        j = i;
        do {
            x[j] = x[j - 1];
            vx[j] = vx[j - 1]; vy[j] = vy[j - 1]; vz[j] = vz[j - 1];
            wx[j] = wx[j - 1]; wy[j] = wy[j - 1]; wz[j] = wz[j - 1];
            j--;
        } while (j > 0 && xi < x[j - 1]);
        x[j] = xi;
        vx[j] = a; vy[j] = b; vz[j] = c; wx[j] = d; wy[j] = e; wz[j] = f;
        moves += i - j;
    }
    return moves;
}
