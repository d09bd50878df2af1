"""Random bounded mission files either run or exit 2 with one line: never a traceback (issue 25).

Worlds are small and time limits short so that each mission that is accepted runs in well under a
second with the ``ideal`` method; values are drawn from valid ones, bad ones and wrong types alike.
"""

from __future__ import annotations

import tomli_w
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from epiplan.cli import main

_NUMBERS = st.one_of(st.floats(-5, 30, allow_nan=False), st.integers(-3, 30), st.just(1e-6), st.just(1e9))
_JUNK = st.one_of(st.text(max_size=4), st.booleans(), st.lists(st.integers(0, 3), max_size=3))
_VALUES = st.one_of(_NUMBERS, _JUNK)
_POINT = st.lists(st.floats(-5, 25, allow_nan=False), min_size=2, max_size=2)

_WORLD = st.fixed_dictionaries({}, optional={
    "width_m": st.one_of(st.floats(8, 20), _VALUES), "height_m": st.one_of(st.floats(8, 20), _VALUES),
    "cell_m": st.one_of(st.just(0.5), _VALUES), "obstacles_min": st.one_of(st.integers(0, 2), _VALUES),
    "obstacles_max": st.one_of(st.integers(0, 3), _VALUES),
    "obstacles": st.lists(st.lists(_POINT, min_size=0, max_size=4), max_size=2),
    "base_xy_m": st.one_of(_POINT, _VALUES), "nonsense": _VALUES,
})
_PLACED = st.fixed_dictionaries({"position": _POINT, "requires": st.dictionaries(
    st.sampled_from(["aerial", "ground", "swimming"]), st.one_of(st.integers(-1, 4), _JUNK), max_size=2)},
    optional={"duration_s": _VALUES})
_TASKS = st.fixed_dictionaries({}, optional={
    "count": st.one_of(st.integers(0, 2), _VALUES), "placed": st.lists(_PLACED, max_size=2),
    "min_base_distance_m": st.one_of(st.floats(0, 4), _VALUES),
})
MISSIONS = st.fixed_dictionaries(
    {"time_limit_s": st.one_of(st.floats(0.5, 8), st.just(1e9)), "world": _WORLD, "tasks": _TASKS},
    optional={"dt_s": st.one_of(st.just(0.2), _VALUES), "team": st.lists(st.sampled_from(["uav", "ugv", "tank"]),
                                                                          max_size=3),
              "seed": st.one_of(st.integers(0, 5), _VALUES), "comms": st.fixed_dictionaries(
                  {}, optional={"range_m": _VALUES, "global": st.one_of(st.booleans(), _VALUES)})},
)


@settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                                 HealthCheck.data_too_large])  # capsys is read out after every example
@given(MISSIONS)
def test_a_random_mission_runs_or_is_refused_in_one_line(tmp_path_factory, capsys, mission):
    path = tmp_path_factory.mktemp("mission") / "m.toml"
    path.write_text(tomli_w.dumps(mission), encoding="utf-8")
    status = main(["sim", "run", str(path), "--method", "ideal", "--no-progress", "--seed", "0"])
    err = capsys.readouterr().err
    event(f"exit status {status}")  # --hypothesis-show-statistics: how many ran, how many were refused
    assert "Traceback" not in err
    if status == 2:
        assert len(err.strip().splitlines()) == 1 and err.startswith("epiplan sim: error: "), err
    else:
        assert status in (0, 1), err
