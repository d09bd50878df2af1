"""The share of a sweep's plans made by each allocation solver, per method (a table for the report).

>>> records = [{"key": {"method": "proposed"}, "plans_by_solver": {"enumeration": 3, "ga": 1}},
...            {"key": {"method": "proposed"}, "plans_by_solver": {"enumeration": 4}}]
>>> print("\\n".join(solver_table(records)))
<BLANKLINE>
Plans by allocation solver (share of each method's plans; enumeration and ga: the auto allocator):
<BLANKLINE>
| method | plans | enumeration | ga | paper-ga |
|---|---|---|---|---|
| proposed | 8 | 88% | 12% | 0% |
"""

from __future__ import annotations

from typing import Any

from robotics_adapter.allocation.choice import Solver

__all__ = ["solver_table"]


def solver_table(records: list[dict[str, Any]]) -> list[str]:
    """Lines of a Markdown table (after a blank line and a title), or none when no record counts its plans."""
    counts: dict[str, dict[str, int]] = {}
    for record in records:
        plans = record.get("plans_by_solver")
        if plans is None:
            continue
        cell = counts.setdefault(record["key"]["method"], {})
        for solver, n in plans.items():
            cell[solver] = cell.get(solver, 0) + int(n)
    if not counts:
        return []
    names = [s.value for s in Solver]
    lines = ["", "Plans by allocation solver (share of each method's plans; enumeration and ga: the auto "
             "allocator):", "", "| method | plans | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    for method, cell in sorted(counts.items()):
        total = sum(cell.values())
        shares = [f"{cell.get(s, 0) / total:.0%}" if total else "-" for s in names]
        lines.append(f"| {method} | {total} | " + " | ".join(shares) + " |")
    return lines
