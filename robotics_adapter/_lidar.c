/* The LiDAR ray casting of robotics_adapter.sensing.Lidar.scan in C, sample for sample (loaded with ctypes).
 *
 * Each sample's cell is floor((origin + offset) / cell) as numpy computes it (an addition, then a division:
 * build with -ffp-contract=off), a ray stops at its first blocked sample of the bordered grid, the samples
 * before the stop are seen free, each origin's own cell too, and the stopping cell is a hit when it lies on
 * the grid (a hit wins over a pass-through). So the cells marked are the numpy scan's, in the same order.
 * (Where the cell size is a power of two, dividing by it is multiplying by its reciprocal, exactly.) */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "_native.h"

/* floor of a double that fits an int64_t, as an integer (floor() without the libm call) */
static inline int64_t floor_to_int(double v) {
    const int64_t t = (int64_t)v; /* (rounds towards zero) */
    return t - ((double)t > v);
}

typedef struct {
    double size, inverse; /* the cell size, and 1 / size where that is exact (a power of two), else 0 */
} Cell;

/* floor(v / size): v * inverse is the same double where the inverse is exact (both round the same value) */
static inline int64_t cell_of(Cell c, double v) { return floor_to_int(c.inverse != 0.0 ? v * c.inverse : v / c.size); }

/* walled: the occupancy grid inside a blocked border of `border` cells, (rows + 2 border) x wide bytes
 * (wide = cols + 2 border); on_grid: the same shape, nonzero on the grid's own cells. dx, dy: every ray's
 * sample offsets (n_rays x samples). origins: n (x, y) pairs, each on the grid.
 * Writes each ray's first blocked sample (samples if none) to first (n x n_rays), the flat indices
 * robot * rows * cols + row * cols + col of the cells seen free to free_out and of the cells hit to hit_out
 * (each in increasing order; room for every sample and origin, and for every ray) and their counts to
 * counts[0], counts[1]. Returns 0; -1: a sample left the bordered grid (the caller casts in numpy); -2: out
 * of memory. */
int64_t lidar_cast(const unsigned char *walled, const unsigned char *on_grid, int64_t rows, int64_t cols,
                   int64_t border, double cell_m, const double *dx, const double *dy, int64_t n_rays,
                   int64_t samples, const double *origins, int64_t n, int64_t *first, int64_t *free_out,
                   int64_t *hit_out, int64_t *counts) {
    const int64_t cells = rows * cols, wide = cols + 2 * border, tall = rows + 2 * border;
    int exponent;
    const Cell c = {cell_m, frexp(cell_m, &exponent) == 0.5 ? 1.0 / cell_m : 0.0};
    double low_x = 0.0, high_x = 0.0, low_y = 0.0, high_y = 0.0; /* the offsets' reach (0: the origin) */
    for (int64_t i = 0; i < n_rays * samples; i++) {
        low_x = dx[i] < low_x ? dx[i] : low_x;
        high_x = dx[i] > high_x ? dx[i] : high_x;
        low_y = dy[i] < low_y ? dy[i] : low_y;
        high_y = dy[i] > high_y ? dy[i] : high_y;
    }
    int64_t free_count = 0, hit_count = 0, status = 0;
    unsigned char *seen = NULL;
    for (int64_t r = 0; r < n; r++) {
        const double ox = origins[2 * r], oy = origins[2 * r + 1];
        /* every cell a sample of this robot can mark lies in this box (floor and division are monotone) */
        const int64_t x0 = clip(cell_of(c, ox + low_x), cols);
        const int64_t x1 = clip(cell_of(c, ox + high_x), cols);
        const int64_t y0 = clip(cell_of(c, oy + low_y), rows);
        const int64_t y1 = clip(cell_of(c, oy + high_y), rows);
        const int64_t box = x1 - x0 + 1;
        unsigned char *grown = realloc(seen, (size_t)((y1 - y0 + 1) * box));
        if (!grown) {
            status = -2;
            goto done;
        }
        seen = grown;
        memset(seen, 0, (size_t)((y1 - y0 + 1) * box));
        for (int64_t k = 0; k < n_rays; k++) {
            const double *rx = dx + k * samples, *ry = dy + k * samples;
            int64_t stop = samples;
            for (int64_t s = 0; s < samples; s++) {
                const int64_t ix = cell_of(c, ox + rx[s]), iy = cell_of(c, oy + ry[s]);
                if (iy + border < 0 || iy + border >= tall || ix + border < 0 || ix + border >= wide) {
                    status = -1;
                    goto done;
                }
                if (walled[(iy + border) * wide + ix + border]) {
                    stop = s;
                    break;
                }
                seen[(iy - y0) * box + ix - x0] = 1; /* (unblocked: on the grid, in the box) */
            }
            first[r * n_rays + k] = stop;
        }
        const int64_t oy_cell = clip(cell_of(c, oy), rows), ox_cell = clip(cell_of(c, ox), cols);
        seen[(oy_cell - y0) * box + ox_cell - x0] = 1; /* the origin's own cell */
        for (int64_t k = 0; k < n_rays; k++) { /* the hits last: a hit wins over a pass-through */
            const int64_t s = first[r * n_rays + k];
            if (s == samples) continue;
            const int64_t ix = cell_of(c, ox + dx[k * samples + s]);
            const int64_t iy = cell_of(c, oy + dy[k * samples + s]);
            if (on_grid[(iy + border) * wide + ix + border]) seen[(iy - y0) * box + ix - x0] = 2;
        }
        for (int64_t y = y0; y <= y1; y++) {
            const unsigned char *row = seen + (y - y0) * box;
            for (int64_t x = x0; x <= x1; x++) {
                if (row[x - x0] == 1) free_out[free_count++] = r * cells + y * cols + x;
                else if (row[x - x0] == 2) hit_out[hit_count++] = r * cells + y * cols + x;
            }
        }
    }
    counts[0] = free_count;
    counts[1] = hit_count;
done:
    free(seen);
    return status;
}
