"""Table I and Fig. 8 of a sweep: mean mission time per method and fault count, next to the paper's.

``report(out)`` writes ``out/table.md`` and ``out/comparison.png`` (box plots of mission time per fault
count and method) and returns the table's text. A mission's time is the simulator's: until every task
is done and every robot that can move is back at base. The report also gives the time until the work
is done (the last task finished and the map covered as far as it ever got), because the paper's
simulations end at "all robots route to base" and its Table I times (28-180 s) are closer to that.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from del_core.atomic import atomic_path, atomic_write_text
from robotics_adapter.sweep.solvers import solver_table
from robotics_adapter.sweep.store import read_records

__all__ = ["report", "PAPER_TABLE_I", "summarise"]

PAPER_TABLE_I: dict[str, tuple[float, float, float]] = {  # mean mission time (s) for 0, 1, 2 faults
    "ideal": (27.968, 30.432, 32.884),
    "proposed": (40.158, 48.63, 53.097),
    "flock": (113.4, 156.79, 179.31),
}
ORDER = ("ideal", "proposed", "flock", "reference")


def work_time(record: dict[str, Any]) -> float:
    """When the work was done: the last task finished and the coverage at its final value."""
    coverage = record.get("coverage") or [[record["mission_time_s"], 1.0]]
    final = max(c for _, c in coverage)
    covered = next(t for t, c in coverage if c >= final - 1e-4)
    finished = [t["completed_at_s"] for t in record.get("tasks", []) if t["completed_at_s"] is not None]
    return float(max([covered, *finished]))


def _interval(values: Sequence[float]) -> float:
    if len(values) < 2:
        return math.nan
    return float(stats.t.ppf(0.975, len(values) - 1) * np.std(values, ddof=1) / math.sqrt(len(values)))


def summarise(records: list[dict[str, Any]]) -> dict[tuple[str, int], dict[str, Any]]:
    """Per (method, fault count): missions, completed share, mean and 95% CI of the mission time
    (completed missions), mean work time, and the failures' errors."""
    cells: dict[tuple[str, int], dict[str, Any]] = {}
    for record in records:
        key = record["key"]
        cell = cells.setdefault((key["method"], key["faults"]), {"n": 0, "times": [], "work": [], "failed": []})
        cell["n"] += 1
        if record.get("failed"):
            cell["failed"].append(record["error"])
        elif record["completed"]:
            cell["times"].append(record["mission_time_s"])
            cell["work"].append(work_time(record))
        else:
            cell["failed"].append(f"not completed in {record['time_limit_s']:g} s")
    for cell in cells.values():
        cell["completed"] = len(cell["times"]) / cell["n"]
        cell["mean"] = float(np.mean(cell["times"])) if cell["times"] else math.nan
        cell["ci"] = _interval(cell["times"])
        cell["mean_work"] = float(np.mean(cell["work"])) if cell["work"] else math.nan
    return cells


def _methods(cells: dict[tuple[str, int], Any]) -> list[str]:
    found = {m for m, _ in cells}
    return [m for m in ORDER if m in found] + sorted(found - set(ORDER))


def _ratio_row(cells: dict[tuple[str, int], dict[str, Any]], top: str, bottom: str, faults: list[int]) -> str:
    """``top``'s mean mission time over ``bottom``'s per fault count (``-`` without both means), and the paper's."""
    ours = []
    for f in faults:
        a, b = (cells.get((m, f), {}).get("mean", math.nan) for m in (top, bottom))
        ours.append("-" if math.isnan(a) or math.isnan(b) else f"{a / b:.2f}")
    theirs = [PAPER_TABLE_I[top][f] / PAPER_TABLE_I[bottom][f] for f in faults]
    return f"| {top}/{bottom} | " + " | ".join(ours) + f" | {min(theirs):.2f}-{max(theirs):.2f} |"


def report(out: Path, *, picture: bool = True) -> str:
    """Write ``table.md`` (and ``comparison.png``) for the sweep in ``out``; return the table text."""
    records = read_records(out)
    cells = summarise(records)
    methods = _methods(cells)
    faults = sorted({f for _, f in cells})
    lines = [f"# Table I: mean mission time (s), {len(records)} missions", "",
             "Mission time = until every task is done and every robot that can move is back at base; mean "
             "over completed missions +- 95% confidence interval (missions, share completed). "
             "Paper: Bramblett and Bezzo, Table I.", "",
             "| method | " + " | ".join(f"{f} fault{'s' if f != 1 else ''}" for f in faults) + " |",
             "|---|" + "---|" * len(faults)]
    for method in methods:
        row = []
        for f in faults:
            cell = cells.get((method, f))
            if cell is None:
                row.append("-")
            else:
                mean = f"{cell['mean']:.1f}" if cell["times"] else "-"
                ci = f" +- {cell['ci']:.1f}" if len(cell["times"]) > 1 else ""
                row.append(f"{mean}{ci} ({cell['n']}, {cell['completed']:.0%})")
        lines.append(f"| {method} | " + " | ".join(row) + " |")
        if method in PAPER_TABLE_I:
            values = PAPER_TABLE_I[method]
            lines.append(f"| {method} (paper) | " + " | ".join(f"{values[f]:.1f}" for f in faults) + " |")
    ratios = [_ratio_row(cells, top, bottom, faults) for top, bottom in (("proposed", "ideal"), ("flock", "proposed"))
              if top in methods and bottom in methods]  # a method not swept: no row
    if ratios:
        lines += ["", "| ratio | " + " | ".join(str(f) for f in faults) + " | paper |",
                  "|---|" + "---|" * (len(faults) + 1), *ratios]
    lines += ["", "Mean time until the work is done (last task finished, map covered as far as it got), s:", "",
              "| method | " + " | ".join(str(f) for f in faults) + " |", "|---|" + "---|" * len(faults)]
    for method in methods:
        lines.append(f"| {method} | " + " | ".join(
            f"{cells[(method, f)]['mean_work']:.1f}" if (method, f) in cells else "-" for f in faults) + " |")
    lines += solver_table(records)
    failures = [(m, f, e) for (m, f), c in sorted(cells.items()) for e in c["failed"]]
    if failures:
        lines += ["", f"Missions not completed ({len(failures)}):", ""]
        counts: dict[tuple[str, int, str], int] = {}
        for m, f, e in failures:
            counts[(m, f, e)] = counts.get((m, f, e), 0) + 1
        lines += [f"* {m}, {f} faults: {e} (x{k})" for (m, f, e), k in sorted(counts.items())]
    text = "\n".join(lines) + "\n"
    atomic_write_text(out / "table.md", text)
    if picture:
        _box_plot(cells, methods, faults, out / "comparison.png")
    return text


def _box_plot(cells: dict[tuple[str, int], Any], methods: list[str], faults: list[int], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
    width = 0.8 / max(len(methods), 1)
    colours = plt.get_cmap("tab10")
    for k, method in enumerate(methods):
        data = [cells.get((method, f), {}).get("times") or [math.nan] for f in faults]
        places = [i + (k - (len(methods) - 1) / 2) * width for i in range(len(faults))]
        parts = ax.boxplot(data, positions=places, widths=width * 0.9, patch_artist=True, showfliers=True,
                           medianprops={"color": "black", "linewidth": 1.5})
        for box in parts["boxes"]:
            box.set_facecolor(colours(k))
            box.set_alpha(0.7)
        ax.plot([], [], color=colours(k), linewidth=8, alpha=0.7, label=method)
    ax.set_xticks(range(len(faults)), [f"{f} fault{'s' if f != 1 else ''}" for f in faults])
    ax.set_ylabel("mission time (s)")
    ax.set_title("Mission time per method (Fig. 8)")
    ax.legend(loc="upper left")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    with atomic_path(path) as temporary:
        fig.savefig(temporary)
    plt.close(fig)
