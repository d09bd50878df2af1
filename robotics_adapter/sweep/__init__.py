"""Many missions: the paper's comparison of methods over random teams, worlds and faults (Table I).

* :mod:`.plan`: the grid of missions (team size x world x fault count x method) and each one's scenario;
* :mod:`.store`: ``missions.jsonl``, one finished mission per line, resumable after a crash;
* :mod:`.runner`: runs the missing ones in a process pool or on a ``dask.distributed`` cluster;
* :mod:`.report`: Table I (mean mission time per method and fault count) and the box plot of Fig. 8.
"""

from robotics_adapter.sweep.plan import MissionKey, SweepSpec, sweep_scenario
from robotics_adapter.sweep.report import report
from robotics_adapter.sweep.runner import run_sweep

__all__ = ["MissionKey", "SweepSpec", "sweep_scenario", "run_sweep", "report"]
