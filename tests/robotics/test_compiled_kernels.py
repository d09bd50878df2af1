"""The C kernels (``robotics_adapter/_lidar.c``, ``_apf.c``, ``_margin.c`` and ``_smooth.c``, built by
``hatch_build.py``) answer as their Python statements: the LiDAR marks the numpy cast's free and hit cells, in
the same order, with the same ranges; the potential field gives the same velocity, to the bit; a path's margin
is the same cells with the same hits; smoothing keeps the same waypoints; on every grid and cell size. (The A*:
``test_compiled_search.py``.)"""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robotics_adapter import control, native, planning
from robotics_adapter.config import MotionConfig, Scenario
from robotics_adapter.geometry import GridSpec
from robotics_adapter.navigation import Navigator
from robotics_adapter.sensing import Lidar, Scan
from robotics_adapter.world import generate_world

if not native.available():
    if os.environ.get("CI"):  # CI builds it: its absence there is a broken build, not a skip
        pytest.fail("the C kernels were not built (see hatch_build.py)", pytrace=False)
    pytest.skip("the C kernels were not built (no C compiler when epiplan was installed)", allow_module_level=True)


def _same(a: Scan, b: Scan) -> bool:
    return all(np.array_equal(x, y) and x.dtype.kind == y.dtype.kind
               for x, y in ((a.free, b.free), (a.hit, b.hit), (a.ranges, b.ranges)))


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 50), st.integers(1, 50), st.sampled_from([0.25, 0.5, 1.0, 0.3, 0.7]), st.floats(0.0, 0.6),
       st.sampled_from([0.5, 0.25, 1.0, 0.37]), st.integers(4, 120), st.integers(1, 8), st.booleans(),
       st.integers(0, 2**32 - 1), st.data())
def test_the_c_cast_marks_the_numpy_casts_cells(rows, cols, cell_m, density, step, rays, robots, on_edges, seed,
                                                 data):
    rng = np.random.default_rng(seed)
    grid = GridSpec(rows, cols, cell_m)
    lidar = Lidar(rng.random((rows, cols)) < density, grid,
                  data.draw(st.floats(step * cell_m, 8.0), label="range"), rays, step)
    origins = rng.random((robots, 2)) * [cols * cell_m, rows * cell_m]
    if on_edges:  # (samples on cell boundaries: the floor of an exact quotient)
        origins = np.floor(origins / cell_m) * cell_m
    compiled = lidar._cast_compiled(origins)
    assert compiled is not None and _same(compiled, lidar._cast(origins))


@pytest.mark.parametrize("seed", range(4))
def test_on_mission_worlds_every_scan_is_the_numpy_scan(seed):
    scenario = Scenario(seed=seed)
    world = generate_world(scenario, np.random.default_rng(seed), np.random.default_rng(seed + 1))
    lidar = Lidar(world.occupied, world.grid, scenario.sensing.lidar_range_m, scenario.sensing.rays)
    free = world.grid.centers(*np.nonzero(~world.occupied))
    rng = np.random.default_rng(seed)
    for _ in range(20):
        origins = free[rng.choice(len(free), size=8)] + rng.uniform(-0.2, 0.2, (8, 2))
        origins = np.clip(origins, 0.0, np.array(world.grid.size_m) - 1e-9)
        assert _same(lidar.scan(origins), lidar._cast(origins))


def test_an_origin_off_the_grid_is_cast_in_numpy():
    grid = GridSpec(10, 10, 0.5)
    lidar = Lidar(np.zeros(grid.shape, dtype=bool), grid, 3.0, 16)
    origins = np.array([[2.0, 2.0], [-1.0, 6.0]])
    assert _same(lidar.scan(origins), lidar._cast(origins))
    assert lidar.scan(origins).hit.size == 0  # (the world's edge stops rays but is not a cell)


def _same_velocity(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.array_equal(a, b) and (np.signbit(a) == np.signbit(b)).all())


@settings(max_examples=400, deadline=None)
@given(st.integers(1, 40), st.integers(1, 40), st.sampled_from([0.25, 0.5, 1.0, 0.3]), st.floats(0.0, 0.7),
       st.sampled_from(["anywhere", "centre", "corner"]), st.floats(-4.0, 4.0), st.floats(-4.0, 4.0),
       st.sampled_from([0.0, 0.5, 1.0, 2.0, 3.0]), st.sampled_from([0.1, 0.2, 0.5]), st.floats(0.0, 2.0),
       st.floats(0.2, 3.0), st.integers(0, 2**32 - 1))
def test_the_c_field_gives_the_python_fields_velocity(rows, cols, cell_m, density, where, ahead_x, ahead_y, speed,
                                                      dt, repulsion, influence_m, seed):
    rng = np.random.default_rng(seed)
    grid = GridSpec(rows, cols, cell_m)
    occupied = rng.random((rows, cols)) < density
    position = rng.random(2) * [cols * cell_m, rows * cell_m]
    if where != "anywhere":  # (obstacles straight across, samples on cell boundaries)
        position = (np.floor(position / cell_m) + (0.5 if where == "centre" else 0.0)) * cell_m
    target = position + [ahead_x, ahead_y]
    compiled = control.apf_velocity(position, target, occupied, grid, speed, dt, repulsion=repulsion,
                                    influence_m=influence_m)
    python = control._field(float(position[0]), float(position[1]), target, occupied, grid, speed, dt, repulsion,
                            influence_m, None)
    assert _same_velocity(compiled, python)


def test_where_a_step_is_a_whole_number_of_samples_the_c_field_leaves_it_to_python():
    grid = GridSpec(8, 8, 0.5)
    occupied = np.zeros(grid.shape, dtype=bool)
    position, target = np.array([1.0, 1.0]), np.array([3.0, 1.0])  # a step of 0.25 m: two samples exactly
    out = (control.ctypes.c_double * 2)()
    assert native.LIBRARY is not None
    assert native.LIBRARY.apf_velocity(occupied.ctypes.data, 8, 8, 0.5, 1.0, 1.0, 3.0, 1.0, 0.5, 0.5, 0.6, 1.2,
                                       control._TURNS_C, out) == 1  # (math.hypot's last bit could count 3)
    assert _same_velocity(control.apf_velocity(position, target, occupied, grid, 0.5, 0.5),
                          control._field(1.0, 1.0, target, occupied, grid, 0.5, 0.5, 0.6, 1.2, None))


@settings(max_examples=300, deadline=None)
@given(st.integers(2, 50), st.integers(2, 50), st.sampled_from([0.25, 0.5, 1.0, 0.3]), st.floats(0.0, 1.5),
       st.floats(0.0, 0.4), st.integers(2, 7), st.booleans(), st.integers(0, 2**32 - 1))
def test_the_c_margin_is_the_numpy_margin(rows, cols, cell_m, inflation_m, density, points, on_edges, seed):
    rng = np.random.default_rng(seed)
    navigator = Navigator(GridSpec(rows, cols, cell_m), MotionConfig(inflation_m=inflation_m))
    occupied = rng.random((rows, cols)) < density
    polyline = rng.random((points, 2)) * [cols * cell_m, rows * cell_m]
    if on_edges:
        polyline = np.floor(polyline / cell_m) * cell_m
    navigator._follow_compiled(polyline, occupied)
    compiled, compiled_hits = np.sort(navigator._margin), navigator._hits
    navigator._follow_python(polyline, occupied)
    assert np.array_equal(compiled, np.sort(navigator._margin)) and compiled_hits == navigator._hits


def test_a_path_longer_than_the_margins_room_gets_more_room():
    navigator = Navigator(GridSpec(400, 400, 0.25), MotionConfig(inflation_m=1.0))
    occupied = np.zeros((400, 400), dtype=bool)
    occupied[::7, ::5] = True
    polyline = np.array([[0.1, 0.1], [99.9, 99.9], [0.1, 99.9], [99.9, 0.1]])
    navigator._follow_compiled(polyline, occupied)
    compiled, hits = np.sort(navigator._margin), navigator._hits
    assert len(compiled) > 4096  # (the room it starts with)
    navigator._follow_python(polyline, occupied)
    assert np.array_equal(compiled, np.sort(navigator._margin)) and hits == navigator._hits > 0


@settings(max_examples=300, deadline=None)
@given(st.integers(2, 50), st.integers(2, 50), st.sampled_from([0.25, 0.5, 1.0, 0.3]), st.floats(0.0, 0.4),
       st.sampled_from([60, 8, 2, 1]), st.integers(0, 2**32 - 1))
def test_the_c_smoothing_keeps_the_numpy_smoothings_waypoints(rows, cols, cell_m, density, horizon, seed):
    rng = np.random.default_rng(seed)
    grid = GridSpec(rows, cols, cell_m)
    blocked = rng.random((rows, cols)) < density
    start, goal = (tuple(int(v) for v in rng.integers(0, [rows, cols])) for _ in range(2))
    path = planning.astar(blocked, start, goal) or [start]
    cells = np.array(path).reshape(-1, 2)
    assert np.array_equal(planning.smooth_path(path, blocked, grid, horizon),
                          planning._smooth_python(grid.centers(cells[:, 0], cells[:, 1]), blocked, grid, horizon))


# -- edge cases found in review: each is answered as the Python statement answers it ------------------

def _one_obstacle() -> tuple[GridSpec, np.ndarray]:
    grid = GridSpec(8, 8, 0.5)
    occupied = np.zeros(grid.shape, dtype=bool)
    occupied[0, 1] = True
    return grid, occupied


@pytest.mark.parametrize("position, target, speed, repulsion, influence_m", [
    ([0.0, 1.0], [-0.0, 3.0], 1.0, 0.0, 1.2),  # every push -0.0 and the pull's x -0.0: numpy's sum starts at 0.0
    ([1.0, 1.0], [3.0, 1.7], float("nan"), 0.6, 1.2),  # min(speed, dist / dt) with a NaN speed
    ([2.0, 2.0], [3.0, 2.0], 1.0, 0.6, 1e30),  # an influence window far past the grid
])
def test_odd_field_inputs_give_the_python_fields_velocity(position, target, speed, repulsion, influence_m):
    grid, occupied = _one_obstacle()
    position, target = np.array(position), np.array(target)
    assert _same_velocity(
        control.apf_velocity(position, target, occupied, grid, speed, 0.3, repulsion=repulsion,
                             influence_m=influence_m),
        control._field(float(position[0]), float(position[1]), target, occupied, grid, speed, 0.3, repulsion,
                       influence_m, None))


def test_odd_smoothing_inputs_are_answered_as_python_answers_them():
    grid = GridSpec(10, 10, 1.0)
    blocked = np.zeros(grid.shape, dtype=bool)
    blocked[0:8, 4] = True
    path = planning.astar(blocked, (0, 0), (0, 9))
    assert path is not None
    cells = np.array(path)
    centres = grid.centers(cells[:, 0], cells[:, 1])
    for horizon in (2**62, len(path), 1):
        assert np.array_equal(planning.smooth_path(path, blocked, grid, horizon),
                              planning._smooth_python(centres, blocked, grid, horizon))
    for bad_path, horizon in (([], 60), (path, 0)):
        with pytest.raises(IndexError):
            planning.smooth_path(bad_path, blocked, grid, horizon)


@pytest.mark.filterwarnings("ignore:invalid value encountered in cast:RuntimeWarning")  # (numpy's, at 1e300 m)
def test_a_margin_segment_too_long_for_c_is_left_to_numpy():
    navigator = Navigator(GridSpec(50, 50, 0.5), MotionConfig())
    occupied = np.zeros((50, 50), dtype=bool)
    polyline = np.array([[0.5, 0.5], [1e300, 0.5], [1e300, 20.0]])
    assert not navigator._follow_compiled(polyline, occupied)
    navigator._follow(polyline, occupied)
    margin, hits = np.sort(navigator._margin), navigator._hits
    navigator._follow_python(polyline, occupied)
    assert np.array_equal(margin, np.sort(navigator._margin)) and hits == navigator._hits


def test_a_library_of_another_version_is_not_called(monkeypatch):
    monkeypatch.setattr(native, "VERSION", native.VERSION + 1)
    assert native._load() is None


def test_scans_of_one_lidar_from_several_threads_are_the_scans_made_one_at_a_time():
    from concurrent.futures import ThreadPoolExecutor

    scenario = Scenario(seed=3)
    world = generate_world(scenario, np.random.default_rng(3), np.random.default_rng(4))
    lidar = Lidar(world.occupied, world.grid, scenario.sensing.lidar_range_m, scenario.sensing.rays)
    rng = np.random.default_rng(5)
    free = world.grid.centers(*np.nonzero(~world.occupied))
    batches = [free[rng.choice(len(free), size=8)] for _ in range(60)]
    with ThreadPoolExecutor(4) as pool:
        together = list(pool.map(lidar.scan, batches))
    assert all(_same(scan, lidar._cast(origins)) for scan, origins in zip(together, batches, strict=True))
