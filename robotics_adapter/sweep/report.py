"""Table I and Fig. 8 of a sweep: mean time per method and fault count, next to the paper's.

``report(out)`` writes ``out/table.md`` and ``out/comparison.png`` (box plots per fault count and method)
and returns the table's text. Table I is in the **work time**: until every task is done and the map is
covered (:data:`~robotics_adapter.results.COVERED` of the free cells known), the metric closest to the
paper's, whose missions end as "all robots route to base" and whose text compares "coverage time". Beside
it: the paired comparisons (same team size and world), the time until every robot is home (the
simulator's mission time), and each cell's coverage lower bound with the ratio of each method to it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from del_core.io.atomic import atomic_path, atomic_write_text
from robotics_adapter.results import COVERED
from robotics_adapter.sweep.solvers import solver_table
from robotics_adapter.sweep.store import read_records

__all__ = ["report", "PAPER_TABLE_I", "summarise"]

PAPER_TABLE_I: dict[str, tuple[float, float, float]] = {  # mean mission time (s) for 0, 1, 2 faults
    "ideal": (27.968, 30.432, 32.884),
    "proposed": (40.158, 48.63, 53.097),
    "flock": (113.4, 156.79, 179.31),
}
ORDER = ("ideal", "proposed", "flock", "reference")


def _interval(values: Sequence[float]) -> float:
    if len(values) < 2:
        return math.nan
    from scipy import stats  # scipy.stats takes about 0.7 s to load: only when an interval is computed

    return float(stats.t.ppf(0.975, len(values) - 1) * np.std(values, ddof=1) / math.sqrt(len(values)))


def _mean(values: Sequence[float]) -> float:
    return float(np.mean(values)) if values else math.nan


def summarise(records: list[dict[str, Any]]) -> dict[tuple[str, int], dict[str, Any]]:
    """Per (method, fault count): missions, completed share, the work time (every task done and the map
    covered, the table's metric) and the mission time (until everyone is home) of completed missions with
    their means and 95% CI, the coverage and work bounds' means, the failures' errors, and each completed mission's
    work time by (team size, world) for pairing (``parts``: with the times its tasks were done and its map
    covered)."""
    cells: dict[tuple[str, int], dict[str, Any]] = {}
    for record in records:
        key = record["key"]
        cell = cells.setdefault((key["method"], key["faults"]), {
            "n": 0, "work": [], "home": [], "bound": [], "work_bound": [], "failed": [], "paired": {}, "parts": {}})
        cell["n"] += 1
        times = record.get("times") or {}
        if record.get("failed"):
            cell["failed"].append(record["error"])
        elif not record["completed"]:
            cell["failed"].append(f"not completed in {record['time_limit_s']:g} s")
        elif times.get("work_s") is None:
            cell["failed"].append("no work time (map never covered, or a record from before times were kept)")
        else:
            cell["work"].append(times["work_s"])
            cell["home"].append(record["mission_time_s"])
            cell["bound"].append(times["coverage_bound_s"])
            cell["work_bound"].append(times.get("work_bound_s"))  # (records before 2026-12-24: none)
            cell["paired"][(key["team_size"], key["world"])] = times["work_s"]
            found = {tuple(t["position"]): t["discovered_at_s"] for t in record.get("tasks", ())}
            last = max(record.get("tasks", ()), key=lambda t: t["completed_at_s"] or -1.0, default=None)
            cell["parts"][(key["team_size"], key["world"])] = (
                times["work_s"], times.get("tasks_done_s"), times.get("covered_s"),
                tuple(last["position"]) if last else None, found)
    for cell in cells.values():
        cell["completed"] = len(cell["work"]) / cell["n"]
        cell["mean"], cell["ci"] = _mean(cell["work"]), _interval(cell["work"])
        cell["mean_home"], cell["mean_bound"] = _mean(cell["home"]), _mean(cell["bound"])
        known = [b for b in cell["work_bound"] if b is not None]
        cell["mean_work_bound"] = _mean(known) if known and len(known) == len(cell["work_bound"]) else None
    return cells


def _methods(cells: dict[tuple[str, int], Any]) -> list[str]:
    found = {m for m, _ in cells}
    return [m for m in ORDER if m in found] + sorted(found - set(ORDER))


def _ratio_row(cells: dict[tuple[str, int], dict[str, Any]], top: str, bottom: str, faults: list[int]) -> str:
    """``top``'s mean work time over ``bottom``'s per fault count (``-`` without both means), and the paper's."""
    ours = []
    for f in faults:
        a, b = (cells.get((m, f), {}).get("mean", math.nan) for m in (top, bottom))
        ours.append("-" if math.isnan(a) or math.isnan(b) else f"{a / b:.2f}")
    theirs = [PAPER_TABLE_I[top][f] / PAPER_TABLE_I[bottom][f] for f in faults]
    return f"| {top}/{bottom} | " + " | ".join(ours) + f" | {min(theirs):.2f}-{max(theirs):.2f} |"


def _paired_row(cells: dict[tuple[str, int], dict[str, Any]], low: str, high: str, faults: list[int]) -> str:
    """In how many missions both completed (same team size and world) ``low`` took no longer than ``high``."""
    row = []
    for f in faults:
        a, b = (cells.get((m, f), {}).get("paired", {}) for m in (low, high))
        both = sorted(set(a) & set(b))
        row.append(f"{sum(a[k] <= b[k] + 1e-9 for k in both)}/{len(both)}" if both else "-")
    return f"| {low} <= {high} | " + " | ".join(row) + " |"


def _upsets(cells: dict[tuple[str, int], dict[str, Any]], low: str, high: str, faults: list[int]) -> list[str]:
    """The paired missions where ``high`` (e.g. proposed) took less work time than ``low`` (ideal), each with
    why: which of ``low``'s parts ended its work (its last task, or the map's cover) and how far it came
    behind ``high``'s same part."""
    rows = []
    for f in faults:
        a, b = (cells.get((m, f), {}).get("parts", {}) for m in (low, high))
        for key in sorted(set(a) & set(b)):
            (work_a, tasks_a, cover_a, last, found_a), (work_b, tasks_b, cover_b, _, found_b) = a[key], b[key]
            if work_b < work_a - 1e-9:
                late = "last task" if tasks_a is not None and tasks_a >= (cover_a or 0.0) else "map covered"
                seen = f"{_part(found_a.get(last))} / {_part(found_b.get(last))}" if last else "-"
                rows.append(f"| {f} | {key[0]} | {key[1]} | {work_a:.1f} | {work_b:.1f} | {late} | "
                            f"{_part(tasks_a)} / {_part(tasks_b)} | {seen} | {_part(cover_a)} / {_part(cover_b)} |")
    if not rows:
        return []
    late_tasks = sum("| last task |" in r for r in rows)
    return ["", f"Missions where {high} took less work time than {low} ({len(rows)}; {low}'s work ended with its "
            f"last task in {late_tasks}, with the map's cover in {len(rows) - late_tasks}; \"found\" is when that "
            f"last task was discovered):", "",
            f"| faults | robots | world | {low} s | {high} s | {low} ended by | tasks done s ({low} / {high}) | "
            f"last task found s | map covered s ({low} / {high}) |", "|---|---|---|---|---|---|---|---|---|", *rows]


def _by_team(records: list[dict[str, Any]], methods: list[str], faults: list[int]) -> list[str]:
    """Mean work time per method, team size and fault count (completed missions), the last fault count
    over none, and each mean over the mean work bound of the same missions: where faults or the bound
    weigh, by team size."""
    found: dict[tuple[str, int, int], list[tuple[float, float | None]]] = {}
    for r in records:
        times, key = r.get("times") or {}, r["key"]
        if not r.get("failed") and r.get("completed") and times.get("work_s") is not None:
            found.setdefault((key["method"], key["team_size"], key["faults"]), []).append(
                (times["work_s"], times.get("work_bound_s")))
    sizes = sorted({n for _, n, _ in found})
    if not sizes or len(faults) < 2:
        return []
    header = ("| method | robots | " + " | ".join(str(f) for f in faults) + f" | {faults[-1]} / {faults[0]} | "
              + " | ".join(f"over bound, {f}" for f in faults) + " |")
    lines = ["", f"By team size: mean work time (s), {faults[-1]} faults over {faults[0]}, and over the mean work "
             "bound:", "", header, "|---|---|" + "---|" * (2 * len(faults) + 1)]
    for method in methods:
        for n in sizes:
            cells = [found.get((method, n, f), []) for f in faults]
            means = [_mean([w for w, _ in c]) if c else None for c in cells]
            bound = [_mean([b or 0.0 for _, b in c]) if c and all(b for _, b in c) else None for c in cells]
            trend = f"{means[-1] / means[0]:.2f}" if means[0] and means[-1] else "-"
            over = [f"{m / b:.2f}" if m and b else "-" for m, b in zip(means, bound, strict=True)]
            lines.append(f"| {method} | {n} | " + " | ".join(_part(m) for m in means) + f" | {trend} | "
                         + " | ".join(over) + " |")
    return lines


def _part(value: float | None) -> str:
    return "-" if value is None else f"{value:.1f}"


def _table(title: str, cells: dict[tuple[str, int], dict[str, Any]], methods: list[str], faults: list[int],
           value: Any) -> list[str]:
    lines = ["", title, "", "| method | " + " | ".join(str(f) for f in faults) + " |", "|---|" + "---|" * len(faults)]
    for method in methods:
        lines.append(f"| {method} | " + " | ".join(
            value(cells[(method, f)]) if (method, f) in cells else "-" for f in faults) + " |")
    return lines


def report(out: Path, *, picture: bool = True) -> str:
    """Write ``table.md`` (and ``comparison.png``) for the sweep in ``out``; return the table text."""
    records = read_records(out)
    cells = summarise(records)
    methods = _methods(cells)
    faults = sorted({f for _, f in cells})
    lines = [f"# Table I: mean work time (s), {len(records)} missions", "",
             f"Work time = until every task is done and {COVERED:.0%} of the free cells are known (the paper's "
             "\"coverage time\": its missions end as all robots route to base); mean over completed missions +- "
             "95% confidence interval (missions, share completed). Paper: Bramblett and Bezzo, Table I.", "",
             "| method | " + " | ".join(f"{f} fault{'s' if f != 1 else ''}" for f in faults) + " |",
             "|---|" + "---|" * len(faults)]
    for method in methods:
        row = []
        for f in faults:
            cell = cells.get((method, f))
            if cell is None:
                row.append("-")
            else:
                mean = f"{cell['mean']:.1f}" if cell["work"] else "-"
                ci = f" +- {cell['ci']:.1f}" if len(cell["work"]) > 1 else ""
                row.append(f"{mean}{ci} ({cell['n']}, {cell['completed']:.0%})")
        lines.append(f"| {method} | " + " | ".join(row) + " |")
        if method in PAPER_TABLE_I:
            values = PAPER_TABLE_I[method]
            lines.append(f"| {method} (paper) | " + " | ".join(f"{values[f]:.1f}" for f in faults) + " |")
    pairs = [(top, bottom) for top, bottom in (("proposed", "ideal"), ("flock", "proposed"))
             if top in methods and bottom in methods]  # a method not swept: no row
    if pairs:
        lines += ["", "| ratio | " + " | ".join(str(f) for f in faults) + " | paper |",
                  "|---|" + "---|" * (len(faults) + 1), *(_ratio_row(cells, t, b, faults) for t, b in pairs)]
        lines += ["", "Paired missions (same team size and world, both completed) where the first took no longer:",
                  "", "| pair | " + " | ".join(str(f) for f in faults) + " |", "|---|" + "---|" * len(faults),
                  *(_paired_row(cells, b, t, faults) for t, b in pairs)]
    lines += _table("Mean mission time until every robot is home, s:", cells, methods, faults,
                    lambda c: f"{c['mean_home']:.1f}" if c["home"] else "-")
    lines += _table("Mean work time over the mean coverage bound (free area / sum of 2 x LiDAR range x top "
                    "speed; the bound in s in brackets):", cells, methods, faults,
                    lambda c: f"{c['mean'] / c['mean_bound']:.2f} ({c['mean_bound']:.1f})" if c["work"] else "-")
    if any(c["mean_work_bound"] for c in cells.values()):
        lines += _table("Mean work time over the mean work bound (the largest floor of a mission: the area's above, "
                        "the fastest robot's reach of the covered share, and each task's nearest capable robot "
                        "straight from the base plus its duration; robotics_adapter.bounds):", cells, methods, faults,
                        lambda c: f"{c['mean'] / c['mean_work_bound']:.2f} ({c['mean_work_bound']:.1f})"
                        if c["work"] and c["mean_work_bound"] else "-")
    lines += _by_team(records, methods, faults)
    lines += solver_table(records)
    if "ideal" in methods and "proposed" in methods:
        lines += _upsets(cells, "ideal", "proposed", faults)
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
        data = [cells.get((method, f), {}).get("work") or [math.nan] for f in faults]
        places = [i + (k - (len(methods) - 1) / 2) * width for i in range(len(faults))]
        parts = ax.boxplot(data, positions=places, widths=width * 0.9, patch_artist=True, showfliers=True,
                           medianprops={"color": "black", "linewidth": 1.5})
        for box in parts["boxes"]:
            box.set_facecolor(colours(k))
            box.set_alpha(0.7)
        ax.plot([], [], color=colours(k), linewidth=8, alpha=0.7, label=method)
    ax.set_xticks(range(len(faults)), [f"{f} fault{'s' if f != 1 else ''}" for f in faults])
    ax.set_ylabel(f"work time (s): tasks done, {COVERED:.0%} covered")
    ax.set_title("Work time per method (Fig. 8)")
    ax.legend(loc="upper left")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    with atomic_path(path) as temporary:
        fig.savefig(temporary)
    plt.close(fig)
