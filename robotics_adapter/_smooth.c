/* Line-of-sight smoothing of a cell path, as robotics_adapter.planning.smooth_path does it (ctypes).
 *
 * From each anchor, every one of the next `horizon` path cells is tested with the samples
 * planning.segments_clear draws: the anchor's centre plus s_k times the way to the cell's centre, where
 * s_k = k / n as numpy's linspace makes it (k times 1 / n; the last exactly 1) and n is set by the longest
 * of the candidates (hypot is numpy's, the C library's); the farthest clear one becomes the next anchor.
 * Build with -ffp-contract=off. */
#include <math.h>
#include <stdint.h>

#include "_native.h"

/* path: length (row, column) pairs; blocked: rows x cols bytes. Writes the indices of the path cells kept as
 * waypoints (the first and the last included) to kept and returns how many. */
int64_t smooth_path(const int64_t *path, int64_t length, const unsigned char *blocked, int64_t rows, int64_t cols,
                    double cell, int64_t horizon, int64_t *kept) {
    int64_t count = 0, i = 0;
    if (length < 1 || horizon < 1) return 0; /* (the caller asks neither) */
    kept[count++] = 0;
    while (i < length - 1) {
        const double ax = ((double)path[2 * i + 1] + 0.5) * cell, ay = ((double)path[2 * i] + 0.5) * cell;
        const int64_t last = horizon < length - 1 - i ? i + horizon : length - 1; /* (no overflow) */
        double longest = 0.0;
        for (int64_t j = i + 1; j <= last; j++) {
            const double d = hypot(((double)path[2 * j + 1] + 0.5) * cell - ax, ((double)path[2 * j] + 0.5) * cell - ay);
            longest = d > longest ? d : longest;
        }
        const double steps = ceil(longest / (cell * 0.25));
        const int64_t n = steps > 1.0 ? (int64_t)steps : 1;
        const double inverse = 1.0 / (double)n;
        int64_t next = i + 1; /* (neighbouring cells of a path are always joined) */
        for (int64_t j = last; j > i + 1; j--) {
            const double dx = ((double)path[2 * j + 1] + 0.5) * cell - ax, dy = ((double)path[2 * j] + 0.5) * cell - ay;
            int clear = 1;
            for (int64_t k = 0; k <= n && clear; k++) {
                const double s = k == n ? 1.0 : (double)k * inverse;
                const int64_t col = clip((int64_t)floor((ax + s * dx) / cell), cols);
                const int64_t row = clip((int64_t)floor((ay + s * dy) / cell), rows);
                clear = !blocked[row * cols + col];
            }
            if (clear) {
                next = j;
                break;
            }
        }
        i = next;
        kept[count++] = i;
    }
    return count;
}
