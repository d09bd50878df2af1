"""A plain-Python statement of the local-search moves, one at a time: the oracle of the numpy ones."""

from __future__ import annotations

Plan = list[list[int]]


def all_moves(plan: Plan, allowed: list[set[int]], tasks: int) -> list[Plan]:
    """Every plan one move from ``plan`` (columns below ``tasks`` are tasks), duplicates included."""
    out: list[Plan] = []

    def emit(changes: dict[int, list[int]]) -> None:
        out.append([changes.get(i, row) for i, row in enumerate(plan)])

    for i, row in enumerate(plan):
        for p, x in enumerate(row):
            rest = row[:p] + row[p + 1 :]
            emit({i: rest})  # drop
            for q in range(len(row)):  # shift
                if q != p:
                    emit({i: rest[:q] + [x] + rest[q:]})
            for y in sorted(allowed[i] - set(row)):  # replace
                emit({i: row[:p] + [y] + row[p + 1 :]})
            for k, other in enumerate(plan):
                if k == i or x not in allowed[k] or x in other:
                    continue
                for q in range(len(other) + 1):  # hand over
                    emit({i: rest, k: other[:q] + [x] + other[q:]})
                for r, y in enumerate(other):  # swap
                    if k > i and y in allowed[i] and y not in row:
                        emit({i: row[:p] + [y] + row[p + 1 :], k: other[:r] + [x] + other[r + 1 :]})
        for p in range(len(row)):  # reorder two tasks in every robot doing both (once per pair)
            for q in range(p + 1, len(row)):
                x, y = row[p], row[q]
                if x < tasks and y < tasks and not any(x in o and y in o for o in plan[:i]):
                    emit({k: [y if z == x else x if z == y else z for z in other]
                          for k, other in enumerate(plan) if x in other and y in other})
        for p in range(len(row)):  # hand over a run of two or more steps
            for q in range(p + 2, len(row) + 1):
                run, rest = row[p:q], row[:p] + row[q:]
                for k, other in enumerate(plan):
                    if k != i and all(x in allowed[k] and x not in other for x in run):
                        for r in range(len(other) + 1):
                            emit({i: rest, k: other[:r] + run + other[r:]})
        for y in sorted(allowed[i] - set(row)):  # add
            for q in range(len(row) + 1):
                emit({i: row[:q] + [y] + row[q:]})
    return out
