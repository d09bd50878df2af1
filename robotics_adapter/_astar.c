/* The grid A* of robotics_adapter.planning in C, step for step (loaded with ctypes; no Python API).
 *
 * Exactly the Python search's answers: the open list pops the least (f, h, cell) triple, the costs
 * are the same sums of 1.0 and sqrt(2.0) in the same order, and the octile distance is the same
 * expression, so every tie falls the same way and every path is the same. Build with
 * -ffp-contract=off (no fused multiply-add: it would round differently). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    double f, h;
    int64_t cell;
} Entry;

static int before(const Entry *a, const Entry *b) {
    if (a->f != b->f) return a->f < b->f;
    if (a->h != b->h) return a->h < b->h;
    return a->cell < b->cell;
}

static int push(Entry **heap, int64_t *size, int64_t *capacity, Entry entry) {
    if (*size == *capacity) {
        Entry *grown = realloc(*heap, (size_t)(*capacity * 2) * sizeof(Entry));
        if (!grown) return 0;
        *heap = grown;
        *capacity *= 2;
    }
    Entry *h = *heap;
    int64_t i = (*size)++;
    h[i] = entry;
    while (i > 0) {
        int64_t parent = (i - 1) / 2;
        if (!before(&h[i], &h[parent])) break;
        Entry t = h[i]; h[i] = h[parent]; h[parent] = t;
        i = parent;
    }
    return 1;
}

static Entry pop(Entry *h, int64_t *size) {
    Entry top = h[0];
    h[0] = h[--(*size)];
    int64_t i = 0, n = *size;
    for (;;) {
        int64_t left = 2 * i + 1, right = left + 1, least = i;
        if (left < n && before(&h[left], &h[least])) least = left;
        if (right < n && before(&h[right], &h[least])) least = right;
        if (least == i) break;
        Entry t = h[i]; h[i] = h[least]; h[least] = t;
        i = least;
    }
    return top;
}

/* Whether the goal is reached from the start through open cells by straight steps (the start and the goal
 * count as open), as planning.joined settles it with scipy: a diagonal step needs both its sides open, so
 * the search reaches what straight steps do, and a breadth-first flood tells it at once. */
static int joined(const unsigned char *blk, int64_t n, int64_t width, int64_t s, int64_t g, int64_t *queue,
                  unsigned char *seen) {
    const int64_t step[4] = {1, -1, width, -width};
    int64_t head = 0, tail = 0;
    memset(seen, 0, (size_t)n);
    seen[s] = 1;
    queue[tail++] = s;
    while (head < tail) {
        const int64_t cur = queue[head++];
        if (cur == g) return 1;
        for (int m = 0; m < 4; m++) {
            const int64_t next = cur + step[m];
            if (!seen[next] && !blk[next]) {
                seen[next] = 1;
                queue[tail++] = next;
            }
        }
    }
    return 0;
}

/* blocked: rows * cols bytes (nonzero: blocked), row-major. Writes the path's cells (flat indices,
 * start first) to path (room for rows * cols) and returns its length; -1: no path; -2: out of memory. */
int64_t astar_search(const unsigned char *blocked, int64_t rows, int64_t cols, int64_t start_row,
                     int64_t start_col, int64_t goal_row, int64_t goal_col, int64_t *path) {
    const int64_t width = cols + 2, n = (rows + 2) * width;
    unsigned char *open_map = malloc((size_t)n), *shut = malloc((size_t)n);
    double *cost = malloc((size_t)n * sizeof(double));
    int64_t *came = malloc((size_t)n * sizeof(int64_t));
    int64_t size = 0, capacity = n + 16, found = -1;
    Entry *heap = malloc((size_t)capacity * sizeof(Entry));
    if (!open_map || !shut || !cost || !came || !heap) {
        found = -2;
        goto done;
    }
    unsigned char *blk = open_map; /* blocked cells of the grid inside a blocked border */
    memset(blk, 1, (size_t)n);
    for (int64_t r = 0; r < rows; r++)
        for (int64_t c = 0; c < cols; c++) blk[(r + 1) * width + c + 1] = blocked[r * cols + c] != 0;
    const int64_t s = (start_row + 1) * width + start_col + 1, g = (goal_row + 1) * width + goal_col + 1;
    blk[g] = 0;
    if (!joined(blk, n, width, s, g, came, shut)) /* (came and shut serve as the flood's queue and marks) */
        goto done;
    memcpy(shut, blk, (size_t)n); /* blocked or closed */
    for (int64_t i = 0; i < n; i++) {
        cost[i] = INFINITY;
        came[i] = -1;
    }
    const double sqrt2 = sqrt(2.0), k = sqrt2 - 2.0;
    const int64_t move[8] = {1, -1, width, -width, width + 1, width - 1, -width + 1, -width - 1};
    const double step[8] = {1.0, 1.0, 1.0, 1.0, sqrt2, sqrt2, sqrt2, sqrt2};
    const int64_t side_a[8] = {0, 0, 0, 0, 1, -1, 1, -1}; /* the two cells a diagonal must not cut */
    const int64_t side_b[8] = {0, 0, 0, 0, width, width, -width, -width};
    const int64_t goal_r = g / width, goal_c = g % width;
    cost[s] = 0.0;
    shut[s] = 0;
    Entry first = {0.0, 0.0, s};
    push(&heap, &size, &capacity, first);
    while (size > 0) {
        const int64_t cur = pop(heap, &size).cell;
        if (cur == g) {
            int64_t length = 0;
            for (int64_t q = cur;; q = came[q]) {
                path[length++] = q;
                if (q == s) break;
            }
            for (int64_t i = 0; i < length / 2; i++) {
                int64_t t = path[i]; path[i] = path[length - 1 - i]; path[length - 1 - i] = t;
            }
            for (int64_t i = 0; i < length; i++) path[i] = (path[i] / width - 1) * cols + path[i] % width - 1;
            found = length;
            break;
        }
        if (shut[cur]) continue;
        shut[cur] = 1;
        const double base = cost[cur];
        for (int m = 0; m < 8; m++) {
            const int64_t next = cur + move[m];
            if (shut[next] || (side_a[m] && (blk[cur + side_a[m]] || blk[cur + side_b[m]]))) continue;
            const double reached = base + step[m];
            if (reached >= cost[next]) continue;
            cost[next] = reached;
            came[next] = cur;
            int64_t dy = next / width - goal_r, dx = next % width - goal_c;
            if (dy < 0) dy = -dy;
            if (dx < 0) dx = -dx;
            const double h = (double)(dx + dy) + k * (double)(dx < dy ? dx : dy);
            Entry entry = {reached + h, h, next};
            if (!push(&heap, &size, &capacity, entry)) {
                found = -2;
                goto done;
            }
        }
    }
done:
    free(open_map);
    free(shut);
    free(cost);
    free(came);
    free(heap);
    return found;
}

/* The kernels' version (robotics_adapter.native.VERSION): a library from an older build is not called. */
int64_t native_version(void) { return 1; }
