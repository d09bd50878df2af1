/* What the simulator's C kernels share (robotics_adapter/_*.c, one library: robotics_adapter/native.py). */
#ifndef EPIPLAN_NATIVE_H
#define EPIPLAN_NATIVE_H
#include <stdint.h>

/* v clipped to the cells 0 .. high - 1 of a grid's row or column, as the Python code's min(max(v, 0), high - 1) */
static inline int64_t clip(int64_t v, int64_t high) { return v < 0 ? 0 : v < high ? v : high - 1; }

#endif
