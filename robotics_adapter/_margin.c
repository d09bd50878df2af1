/* The margin cells of a planned path, as robotics_adapter.navigation.Navigator._follow computes them (ctypes).
 *
 * The path is sampled as navigation._samples samples it (each segment from its start to its end in
 * max(ceil(hypot / step), 1) equal steps, the last sample the end itself; hypot is numpy's, the C library's),
 * its samples' cells (clipped to the grid) are taken once each, and every (cell, margin offset) pair is
 * written as a flat index clipped to the grid, with how many of those fall on a known obstacle: the same
 * pairs, so the same counts, as the numpy code. Build with -ffp-contract=off. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "_native.h"

static int ascending(const void *a, const void *b) {
    const int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

/* polyline: points (x, y) pairs, the robot first; offsets: m (row, column) pairs; occupied: rows x cols bytes.
 * Writes the margin's flat indices to margin (room for capacity) and the number on an obstacle to hits[0];
 * returns how many it wrote, or -(how many it needs) when capacity is too small, or 0 with hits[0] = -1 when
 * out of memory, or 0 with hits[0] = -2 when a segment is too long or not finite (the caller's numpy code runs). */
int64_t path_margin(const double *polyline, int64_t points, int64_t rows, int64_t cols, double cell, double step,
                    const int64_t *offsets, int64_t m, const unsigned char *occupied, int64_t *margin,
                    int64_t capacity, int64_t *hits) {
    int64_t samples = 0;
    for (int64_t i = 0; i + 1 < points; i++) {
        const double dx = polyline[2 * i + 2] - polyline[2 * i], dy = polyline[2 * i + 3] - polyline[2 * i + 1];
        const double n = ceil(hypot(dx, dy) / step);
        if (!(n < 1e9)) { /* (a segment of a billion samples, or not finite: left to the numpy code) */
            hits[0] = -2;
            return 0;
        }
        samples += (n > 1.0 ? (int64_t)n : 1) + 1;
    }
    int64_t *cells = malloc((size_t)(samples > 0 ? samples : 1) * sizeof(int64_t));
    if (!cells) {
        hits[0] = -1;
        return 0;
    }
    int64_t count = 0;
    for (int64_t i = 0; i + 1 < points; i++) {
        const double ax = polyline[2 * i], ay = polyline[2 * i + 1];
        const double dx = polyline[2 * i + 2] - ax, dy = polyline[2 * i + 3] - ay;
        const double steps = ceil(hypot(dx, dy) / step);
        const int64_t n = steps > 1.0 ? (int64_t)steps : 1;
        const double inverse = 1.0 / (double)n;
        for (int64_t k = 0; k <= n; k++) {
            const double t = k == n ? 1.0 : (double)k * inverse;
            const int64_t col = clip((int64_t)floor((ax + t * dx) / cell), cols);
            const int64_t row = clip((int64_t)floor((ay + t * dy) / cell), rows);
            cells[count++] = row * cols + col;
        }
    }
    qsort(cells, (size_t)count, sizeof(int64_t), ascending);
    int64_t unique = 0;
    for (int64_t i = 0; i < count; i++)
        if (i == 0 || cells[i] != cells[i - 1]) cells[unique++] = cells[i];
    if (unique * m > capacity) {
        free(cells);
        return -(unique * m);
    }
    int64_t written = 0, on_obstacles = 0;
    for (int64_t i = 0; i < unique; i++) {
        const int64_t row = cells[i] / cols, col = cells[i] % cols;
        for (int64_t j = 0; j < m; j++) {
            const int64_t flat = clip(row + offsets[2 * j], rows) * cols + clip(col + offsets[2 * j + 1], cols);
            margin[written++] = flat;
            on_obstacles += occupied[flat] != 0;
        }
    }
    free(cells);
    hits[0] = on_obstacles;
    return written;
}
