"""The whole public API is reachable from the two packages, and names do not collide."""

import del_core
import robotics_adapter
from robotics_adapter import allocation


def test_del_core_exports_resolve():
    for name in del_core.__all__:
        assert hasattr(del_core, name), name
    assert len(del_core.__all__) == len(set(del_core.__all__))


def test_robotics_adapter_exports_resolve_without_collisions():
    for name in robotics_adapter.__all__:
        assert hasattr(robotics_adapter, name), name
    assert len(robotics_adapter.__all__) == len(set(robotics_adapter.__all__))
    # the allocation entry points are the package's (the simulator's task type is MissionTask)
    for name in ("Robot", "Task", "AllocationProblem", "allocate", "solve_exact", "evaluate"):
        assert getattr(robotics_adapter, name) is getattr(allocation, name)
    assert robotics_adapter.MissionTask is not robotics_adapter.Task


def test_the_distribution_name_imports_and_runs():
    import subprocess
    import sys

    import epiplan

    assert epiplan.parse("B[a]{q} p") == epiplan.ConditionalBelief("a", epiplan.Atom("p"), epiplan.Atom("q"))
    assert epiplan.robotics_adapter.run_mission is not None
    done = subprocess.run([sys.executable, "-m", "epiplan", "--version"], capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout.startswith("epiplan ")
