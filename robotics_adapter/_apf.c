/* The potential field of robotics_adapter.control.apf_velocity in C, operation for operation (ctypes).
 *
 * The same doubles as the Python code: the pull towards the target over its distance, the pushes of the
 * known obstacle cells within the influence window summed in row-major order from 0.0 (as numpy sums the
 * rows of a (k, 2) array: one after another), hypot from the C library (numpy's), and the guard's turned and shortened
 * steps tried in the same order, each checked by the same sampled walk as geometry.segment_clear. Build with
 * -ffp-contract=off (a fused multiply-add would round differently). One number is not the Python code's own:
 * segment_clear counts its samples with math.hypot, which may differ from the C library's in the last bit, so
 * where that bit could change the count the C code declines and the caller runs the Python code. */
#include <math.h>
#include <stdint.h>

#include "_native.h"

/* geometry.segment_clear with its default step of a quarter cell: samples k / n of the way, truncated to
 * cells (and clipped to the grid, which leaves a sample inside it where it is). 1: clear, 0: blocked, -1: the
 * sample count is not certain (the length is within a few bits of a whole number of steps). */
static int segment_clear(const unsigned char *blocked, int64_t rows, int64_t cols, double cell, double ax,
                         double ay, double bx, double by) {
    const double dx = bx - ax, dy = by - ay, step = cell * 0.25, length = hypot(dx, dy);
    const double steps = ceil(length / step);
    if (ceil(nextafter(nextafter(length, INFINITY), INFINITY) / step) != steps ||
        ceil(nextafter(nextafter(length, 0.0), 0.0) / step) != steps)
        return -1;
    const int64_t n = steps > 1.0 ? (int64_t)steps : 1;
    const double inv = 1.0 / (double)n;
    for (int64_t k = 0; k <= n; k++) {
        const double t = (double)k * inv;
        const int64_t col = clip((int64_t)((ax + t * dx) / cell), cols);
        const int64_t row = clip((int64_t)((ay + t * dy) / cell), rows);
        if (blocked[row * cols + col]) return 0;
    }
    return 1;
}

/* occupied: rows x cols bytes (nonzero: a known obstacle); turns: the guard's 7 (cos, sin) pairs. Writes the
 * velocity command to out[0], out[1] and returns 0; 1: declined (see above), out is then not written. */
int64_t apf_velocity(const unsigned char *occupied, int64_t rows, int64_t cols, double cell, double px, double py,
                     double target_x, double target_y, double speed, double dt, double repulsion, double influence,
                     const double *turns, double *out) {
    const double tx = target_x - px, ty = target_y - py, dist = hypot(tx, ty);
    if (dist < 1e-9 || speed <= 0) {
        out[0] = out[1] = 0.0;
        return 0;
    }
    double fx = tx / dist, fy = ty / dist;
    /* control.obstacle_points: the window of ceil(influence / cell) cells around the robot's cell */
    const double reach = ceil(influence / cell); /* (clamped: a window past the grid is the grid) */
    const int64_t r = reach < (double)(rows + cols) ? (int64_t)reach : rows + cols;
    const int64_t iy = clip((int64_t)floor(py / cell), rows), ix = clip((int64_t)floor(px / cell), cols);
    const int64_t y0 = iy - r > 0 ? iy - r : 0, y1 = iy + r + 1 < rows ? iy + r + 1 : rows;
    const int64_t x0 = ix - r > 0 ? ix - r : 0, x1 = ix + r + 1 < cols ? ix + r + 1 : cols;
    double push_x = 0.0, push_y = 0.0;
    int any = 0;
    for (int64_t y = y0; y < y1; y++) {
        for (int64_t x = x0; x < x1; x++) {
            if (!occupied[y * cols + x]) continue;
            const double away_x = px - ((double)x + 0.5) * cell, away_y = py - ((double)y + 0.5) * cell;
            double d = hypot(away_x, away_y);
            d = d > 1e-3 ? d : 1e-3;
            any = 1;
            if (!(d < influence)) continue;
            const double gain = repulsion * (1.0 / d - 1.0 / influence) / (d * d);
            push_x = push_x + gain * away_x / d; /* (numpy's sum starts from 0.0 too: the same signed zeros) */
            push_y = push_y + gain * away_y / d;
        }
    }
    if (any) {
        fx = fx + push_x;
        fy = fy + push_y;
    }
    const double norm = hypot(fx, fy);
    out[0] = out[1] = 0.0;
    if (norm < 1e-9) return 0;
    const double pace = dist / dt < speed ? dist / dt : speed; /* (as Python's min(speed, dist / dt), NaN too) */
    const double vx = fx / norm * pace, vy = fy / norm * pace;
    const double scales[3] = {1.0, 0.5, 0.25};
    const double width = (double)cols * cell, height = (double)rows * cell;
    for (int s = 0; s < 3; s++) {
        for (int k = 0; k < 7; k++) {
            const double c = turns[2 * k], sn = turns[2 * k + 1];
            const double ux = scales[s] * (c * vx - sn * vy), uy = scales[s] * (sn * vx + c * vy);
            const double ex = px + ux * dt, ey = py + uy * dt;
            if (!(0 <= ex && ex < width && 0 <= ey && ey < height)) continue;
            const int clear = segment_clear(occupied, rows, cols, cell, px, py, ex, ey);
            if (clear < 0) return 1;
            if (clear) {
                out[0] = ux;
                out[1] = uy;
                return 0;
            }
        }
    }
    return 0;
}
