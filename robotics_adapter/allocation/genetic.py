"""The genetic-algorithm allocator: warm start, roulette selection, one-point crossover, point mutation.

Chromosome. The paper's binary decision matrix ``y[i, e, c]`` (robot ``i`` does column ``c`` at epoch
``e``; columns are the tasks plus one gossip column per disconnected robot and particle; depth ``T`` = the
number of columns), laid out as one row: robot-major, then epoch, then column. Decoding (:func:`decode`)
reads a robot's steps epoch by epoch (columns within an epoch in index order) and keeps only a column's
first occurrence, so a later duplicate bit is a latent copy that changes nothing until the earlier one
goes.

Operators. Point mutation flips one bit: with probability ``remove_rate`` a set bit (dropping a step, or
exposing a latent copy), otherwise a uniformly drawn (robot, epoch, allowed column) bit, which adds the
step or, when the robot already does it later, moves it earlier. A robot's allowed columns are the tasks
it has a required capability for and gossips to other robots. One-point crossover swaps the tails of two
parents' rows after a uniform cut. Roulette-wheel selection draws parents with probability proportional
to fitness ``exp(-beta * (cost - best) / best)``, ``best`` being the population's lowest cost: an
individual ``1/beta`` (relative) worse than the best has ``1/e`` of its weight, one carrying a constraint
penalty has weight ~0. The ``elite`` best individuals pass unchanged, so the best cost never rises above
the Algorithm 1 warm start.

Stopping. After ``generations`` generations, after ``stall`` generations without improvement, or when the
wall-clock ``budget_s`` is spent (anytime: the best so far is returned). The random stream does not
depend on time, so a run that ends by the generation or stall limit is reproducible from its seed; only a
run the budget cut short can differ (``Allocation.stopped_by == "budget"``).

>>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
>>> p = AllocationProblem(
...     [Robot("uav", ["aerial"], position=(0, 0)), Robot("ugv", ["ground"], position=(6, 0))],
...     [Task("door", (3, 0), {"aerial": 1, "ground": 1}, duration=1)])
>>> a = allocate(p, seed=1)
>>> a.cost, a.feasible, a.steps()["ugv"]
(8.0, True, (PerformTask(task='door'),))
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from del_core.errors import ConfigError
from robotics_adapter.allocation.branch_bound import beam_schedule
from robotics_adapter.allocation.compiled import Compiled, compile_problem, plans_of
from robotics_adapter.allocation.local_search import descend, kick
from robotics_adapter.allocation.objective import simulate
from robotics_adapter.allocation.problem import AllocationProblem
from robotics_adapter.allocation.result import Allocation, build_allocation
from robotics_adapter.allocation.warmstart import warm_start

__all__ = ["GAConfig", "as_generator", "allocate", "decode"]


def as_generator(seed: int | np.random.Generator | np.random.SeedSequence | None) -> np.random.Generator:
    """Normalise a seed: ``None`` (fresh entropy), an int, a ``SeedSequence`` or a ``Generator`` (used as is).

    >>> int(as_generator(3).integers(100)) == int(as_generator(3).integers(100))
    True
    """
    if isinstance(seed, np.random.Generator):
        return seed
    if seed is None or isinstance(seed, int | np.integer | np.random.SeedSequence):
        return np.random.default_rng(seed)
    raise ConfigError(f"seed must be None, an int, a SeedSequence or a numpy Generator, got {seed!r}")


@dataclass(frozen=True, slots=True)
class GAConfig:
    """Genetic-algorithm settings (defaults tuned for up to ~8 robots and ~10 tasks in ~0.1 s).

    Parameters
    ----------
    population : int
        Individuals per generation (all of the first one come from Algorithm 1).
    generations, stall : int
        Stop after this many generations, or this many generations without improvement.
    elite : int
        Best individuals copied unchanged into the next generation.
    crossover_rate : float
        Probability that a pair of parents is crossed (one-point).
    mutation_rate, remove_rate : float
        Probability that a child gets its point mutation, and that the flipped bit is a set one.
    beta : float
        Selection pressure of the fitness ``exp(-beta * (cost - best) / best)``.
    threshold : float
        Algorithm 1's ``rand() > threshold`` test for assigning a task before everybody is informed.
    local_search : bool
        Polish the best plan by :func:`~robotics_adapter.allocation.local_search.descend` whenever the
        GA stalls (and at the end); ``False`` is the paper's plain GA.
    restarts : int
        When the GA stalls on a plan that is already a local optimum, start again this many times from
        a fresh Algorithm 1 population (keeping the elite) instead of stopping.
    kicks, kick_moves : int
        Iterated local search: at most this many kicks in a row without improvement, of this many
        random moves each.
    neighbourhood, evaluations : int
        Neighbourhoods above ``neighbourhood`` moves are sampled; all local search together scores at
        most ``evaluations`` plans (so the work, and the plan for a seed, never depend on the machine).
    chunk : int
        The descent scores a neighbourhood ``chunk`` plans at a time in a random order and takes the
        best of the first chunk that improves (0: best improvement over the whole neighbourhood).
    beam : int
        Width of the constructive beam search (:func:`~robotics_adapter.allocation.branch_bound.beam_schedule`)
        whose plan joins the first population beside Algorithm 1's; 0 leaves it out (the paper's GA).

    Examples
    --------
    >>> GAConfig(population=20).elite
    2
    """

    population: int = 48
    generations: int = 300
    stall: int = 3
    elite: int = 2
    crossover_rate: float = 0.9
    mutation_rate: float = 1.0
    remove_rate: float = 0.5
    beta: float = 5.0
    threshold: float = 0.5
    local_search: bool = True
    kicks: int = 30
    kick_moves: int = 4
    restarts: int = 0
    neighbourhood: int = 1500
    evaluations: int = 6_000
    chunk: int = 128
    beam: int = 256

    def __post_init__(self) -> None:
        if self.population < 2 or not 0 <= self.elite < self.population:
            raise ConfigError("GA population must be >= 2 and elite in [0, population)")
        if self.generations < 0 or self.stall < 1 or self.restarts < 0 or self.beam < 0 or self.chunk < 0:
            raise ConfigError("GA generations must be >= 0, stall >= 1, restarts >= 0, beam >= 0 and chunk >= 0")
        rates = (self.crossover_rate, self.mutation_rate, self.remove_rate, self.threshold)
        if not all(0.0 <= r <= 1.0 for r in rates) or self.beta <= 0:
            raise ConfigError("GA rates and threshold must lie in [0, 1] and beta must be positive")


def decode(bits: np.ndarray) -> np.ndarray:
    """Binary chromosomes ``(P, n, T, C)`` -> each robot's ordered distinct columns ``(P, n, C)``, ``-1`` padded.

    >>> bits = np.zeros((1, 1, 3, 3), dtype=bool)
    >>> bits[0, 0, 0, 2] = bits[0, 0, 1, 0] = bits[0, 0, 2, 2] = True
    >>> decode(bits)
    array([[[ 2,  0, -1]]])
    """
    depth, columns = bits.shape[-2:]
    first = bits.argmax(axis=-2)  # (P, n, C) first epoch of each column (0 if it has none)
    first = np.where(np.take_along_axis(bits, first[..., None, :], axis=-2)[..., 0, :], first, depth)
    order = np.argsort(first * columns + np.arange(columns), axis=-1, kind="stable")
    present = np.take_along_axis(first, order, axis=-1) < depth
    return np.where(present, order, -1)


def _costs(compiled: Compiled, bits: np.ndarray) -> np.ndarray:
    genes = decode(bits)
    returns = np.full(genes.shape[:2], compiled.problem.return_to_base) & (genes >= 0).any(axis=2)
    return simulate(compiled, genes, returns).cost


def _roulette(rng: np.random.Generator, costs: np.ndarray, beta: float, count: int) -> np.ndarray:
    best = costs.min()
    fitness = np.exp(-beta * (costs - best) / max(best, 1e-12))
    wheel = np.cumsum(fitness)
    return np.minimum(np.searchsorted(wheel, rng.random(count) * wheel[-1], side="right"), len(costs) - 1)


def _offspring(rng: np.random.Generator, compiled: Compiled, parents: np.ndarray, config: GAConfig) -> np.ndarray:
    count, n, depth, columns = parents.shape
    length = n * depth * columns
    rows = parents.reshape(count, length).copy()
    half = count // 2
    a, b = rows[:half], rows[half : 2 * half]
    cut = rng.integers(1, max(2, length), size=half)
    swap = (np.arange(length) >= cut[:, None]) & (rng.random(half) < config.crossover_rate)[:, None]
    rows[:half], rows[half : 2 * half] = np.where(swap, b, a), np.where(swap, a, b)  # both built before assigning
    # Point mutation: one bit per child, a set one with probability remove_rate.
    robot = rng.integers(n, size=count)
    allowed = compiled.alleles[robot, 1 + (rng.random(count) * (compiled.n_alleles[robot] - 1)).astype(np.int64)]
    position = (robot * depth + rng.integers(depth, size=count)) * columns + np.maximum(allowed, 0)
    ones = np.count_nonzero(rows, axis=1)
    set_bits = np.flatnonzero(rows)  # row-major: row r's set bits start at offset[r]
    offset = np.cumsum(ones) - ones
    pick = offset + (rng.random(count) * ones).astype(np.int64)
    nth_one = set_bits[np.minimum(pick, max(set_bits.size - 1, 0))] % length if set_bits.size else pick
    remove = (rng.random(count) < config.remove_rate) & (ones > 0)
    position = np.where(remove, nth_one, position)
    flip = (rng.random(count) < config.mutation_rate) & (remove | (allowed >= 0))
    k = np.flatnonzero(flip)
    rows[k, position[k]] ^= True
    return rows.reshape(parents.shape)


def _encode(genes: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """Ordered columns ``(n, T)`` -> one chromosome of ``shape`` ``(n, depth, C)``: step k at epoch k."""
    bits = np.zeros(shape, dtype=bool)
    for i, row in enumerate(genes):
        steps = row[row >= 0]
        bits[i, np.arange(steps.size), steps] = True
    return bits


def allocate(
    problem: AllocationProblem,
    *,
    seed: int | np.random.Generator | np.random.SeedSequence | None = None,
    budget_s: float | None = None,
    config: GAConfig | None = None,
) -> Allocation:
    """Allocate tasks and gossip steps with the genetic algorithm (see the module docstring).

    Parameters
    ----------
    problem : AllocationProblem
    seed : int, Generator, SeedSequence or None
        Every random choice comes from ``as_generator(seed)``; the same seed gives the same allocation
        unless the budget stops the run.
    budget_s : float, optional
        Wall-clock limit in seconds, checked once per generation; the best allocation so far is returned.
    config : GAConfig, optional

    Returns
    -------
    Allocation
        Infeasible (with reasons) only when no robot team could do every task or the search found no
        feasible plan.
    """
    clock_start = time.perf_counter()
    config = config or GAConfig()
    if budget_s is not None and not budget_s > 0:
        raise ConfigError(f"budget_s must be positive, got {budget_s!r}")
    rng = as_generator(seed)
    compiled = compile_problem(problem)
    population = warm_start(compiled, rng, config.population, config.threshold)
    if config.beam:
        planned, planned_cost = beam_schedule(compiled, config.beam)
        if np.isfinite(planned_cost) and (planned >= 0).sum(axis=1).max() <= population.shape[2]:
            population[-1] = _encode(planned, population.shape[1:])
    costs = _costs(compiled, population)
    best = int(np.argmin(costs))
    current, current_cost = population[best].copy(), float(costs[best])  # this phase's incumbent
    best_genes, best_cost = current, current_cost  # the best over all phases
    warm_cost, stalled, stopped_by, generation = current_cost, 0, "generations", 0
    polished = False  # whether the incumbent is already a local optimum
    phases, kicks, spent = config.restarts + 1, config.kicks, 0
    share = config.evaluations // phases  # local-search evaluations per phase
    children = config.population - config.elite

    memo: dict[tuple[Any, ...], Any] = {}  # the descents' plans and rounds met so far (see descend)

    def adopt(genes: np.ndarray, cost: float) -> None:
        nonlocal current, current_cost, best_genes, best_cost
        current, current_cost = genes, cost
        if cost < best_cost - 1e-9:
            best_genes, best_cost = genes, cost

    def polish(genes: np.ndarray) -> bool:
        """Descend from ``genes`` (ordered columns); adopt the result if it beats the incumbent."""
        nonlocal spent
        found, cost, scored = descend(compiled, genes, rng=rng, limit=config.neighbourhood, budget=share - spent,
                                      chunk=config.chunk or None, memo=memo)
        spent += scored
        if not cost < current_cost - 1e-9:
            return False
        adopt(_encode(found, current.shape), cost)
        worst = int(np.argmax(costs))
        population[worst], costs[worst] = current, current_cost
        return True

    while generation < config.generations:
        if budget_s is not None and time.perf_counter() - clock_start >= budget_s:
            stopped_by = "budget"
            break
        if stalled >= config.stall:
            searching = config.local_search and spent < share
            if searching and not polished:
                polish(decode(current[None])[0])
                polished, stalled = True, 0
                continue
            if searching and kicks > 0:  # iterated local search: perturb the local optimum, descend again
                kicks -= 1
                if polish(kick(compiled, decode(current[None])[0], rng, config.kick_moves, memo)):
                    kicks = config.kicks
                continue
            phases -= 1
            if phases > 0:  # a fresh, independent phase from a new Algorithm 1 population
                stalled, kicks, spent, polished = 0, config.kicks, 0, False
                population = warm_start(compiled, rng, config.population, config.threshold)
                costs = _costs(compiled, population)
                best = int(np.argmin(costs))
                current, current_cost = population[best].copy(), float(costs[best])
                adopt(current, current_cost)
                continue
            stopped_by = "stall"
            break
        elite = np.argsort(costs, kind="stable")[: config.elite]
        parents = population[_roulette(rng, costs, config.beta, children)]
        offspring = _offspring(rng, compiled, parents, config)
        population = np.concatenate([population[elite], offspring])
        costs = np.concatenate([costs[elite], _costs(compiled, offspring)])
        generation += 1
        best = int(np.argmin(costs))
        if costs[best] < current_cost - 1e-9:
            adopt(population[best].copy(), float(costs[best]))
            stalled, polished = 0, False
        else:
            stalled += 1
    if config.local_search and not polished and stopped_by != "budget":
        spent = 0
        polish(decode(current[None])[0])
    return build_allocation(
        problem,
        plans_of(compiled, decode(best_genes[None])[0]),
        method="ga",
        warm_start_cost=warm_cost,
        generations=generation,
        stopped_by=stopped_by,
        compiled=compiled,
    )
