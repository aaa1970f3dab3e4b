"""Comparison runs (docs/model.md §8): many (start, goal) pairs planned with several
variants.

This module returns rows of data; the command line prints them. Points are ``(x, y)``.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from caplan import _core
from caplan.api import (
    VARIANTS,
    PlanOptions,
    as_grid,
    canonical_variant,
    plan_options,
    with_robot_radius,
)
from caplan.errors import CaplanError, ParameterError

Pair = tuple[tuple[int, int], tuple[int, int]]

#: Pairs planned per call into the core; the progress callback fires between calls.
CHUNK_PAIRS = 16

#: The most random pairs one comparison draws (the paper draws 50; the largest Moving AI
#: scenario sets hold about 12,000).
MAX_PAIRS = 100_000


@dataclass(frozen=True)
class Run:
    """One pair planned with every variant: ``results[variant]`` is a dict with
    ``found``, ``route`` and the metrics (``distance``, ``rotations``, …) when found."""

    index: int
    start: tuple[int, int]
    goal: tuple[int, int]
    results: dict[str, dict[str, Any]]

    @property
    def found_by_all(self) -> bool:
        """Whether every variant found a route."""
        return all(result["found"] for result in self.results.values())


@dataclass(frozen=True)
class Comparison:
    """The runs of one map and their totals."""

    variants: tuple[str, ...]
    runs: list[Run]
    options: dict[str, Any] = field(default_factory=dict)

    def totals(self) -> dict[str, dict[str, float]]:
        """Per variant, the sums of distance, rotations, turning, length and cost over
        the runs where every variant found a route, and their count; with optimal
        lengths also the sums of ``length_cells`` and ``optimal_length`` and the
        ``suboptimality`` of the one over the other."""
        complete = [run for run in self.runs if run.found_by_all]
        totals = {}
        for variant in self.variants:
            rows = [run.results[variant] for run in complete]
            totals[variant] = {
                "runs": len(rows),
                "distance": float(sum(row["distance"] for row in rows)),
                "rotations": float(sum(row["rotations"] for row in rows)),
                "turning_deg": float(sum(row["turning_deg"] for row in rows)),
                "length": float(sum(row["length"] for row in rows)),
                "cost": float(sum(row["cost"] for row in rows)),
            }
            if rows and all("optimal_length" in row for row in rows):
                cells = float(sum(row["length_cells"] for row in rows))
                optimal = float(sum(row["optimal_length"] for row in rows))
                totals[variant]["length_cells"] = cells
                totals[variant]["optimal_length"] = optimal
                totals[variant]["suboptimality"] = _suboptimality(cells, optimal)
        return totals

    def change_against(self, baseline: str = "PATHP") -> dict[str, dict[str, float]] | None:
        """Per variant, the change of total distance and rotations against ``baseline``
        in percent, as the paper reports it; ``None`` when the baseline was not run."""
        if baseline not in self.variants:
            return None
        totals = self.totals()
        base = totals[baseline]
        change = {}
        for variant in self.variants:
            change[variant] = {
                key: _percent(totals[variant][key], base[key]) for key in ("distance", "rotations")
            }
        return change

    def shading_effect(self) -> dict[str, int] | None:
        """How shading changed the routes (PATHP+D+S against PATHP+D, runs where both
        found one): rotations lowered, kept or raised, and distance changed."""
        if not {"PATHP+D", "PATHP+D+S"} <= set(self.variants):
            return None
        effect = {"lowered": 0, "kept": 0, "raised": 0, "distance_changed": 0}
        for run in self.runs:
            plain, shaded = run.results["PATHP+D"], run.results["PATHP+D+S"]
            if not (plain["found"] and shaded["found"]):
                continue
            difference = shaded["rotations"] - plain["rotations"]
            key = "lowered" if difference < 0 else "raised" if difference > 0 else "kept"
            effect[key] += 1
            effect["distance_changed"] += shaded["distance"] != plain["distance"]
        return effect

    def to_dict(self) -> dict[str, Any]:
        """The runs, totals, change against PATHP and shading effect, JSON-ready."""
        return {
            "variants": list(self.variants),
            "options": self.options,
            "runs": [
                {
                    "run": run.index,
                    "start": list(run.start),
                    "goal": list(run.goal),
                    "results": {
                        variant: {
                            **{key: value for key, value in result.items() if key != "route"},
                            "route": None if result["route"] is None else result["route"].tolist(),
                        }
                        for variant, result in run.results.items()
                    },
                }
                for run in self.runs
            ],
            "totals": self.totals(),
            "change_against_pathp_percent": self.change_against("PATHP"),
            "shading_effect": self.shading_effect(),
        }

    def rows(self) -> list[dict[str, Any]]:
        """One flat row per run and variant (for CSV), every column of a unit named for
        it: ``length_m`` (``length_cells`` without a cell size), ``turning_deg``;
        ``distance`` and ``cost`` are in the planner's cost units."""
        length = "length_cells" if self.options.get("cell_size") is None else "length_m"
        rows = []
        for run in self.runs:
            for variant in self.variants:
                result = run.results[variant]
                row = {
                    "run": run.index,
                    "start_x": run.start[0],
                    "start_y": run.start[1],
                    "goal_x": run.goal[0],
                    "goal_y": run.goal[1],
                    "variant": variant,
                }
                for key, value in result.items():
                    if key == "length":
                        row[length] = value
                    elif key != "route":
                        row.setdefault(key, value)
                rows.append(row)
        return rows


def _suboptimality(length: float, optimal: float) -> float:
    """How much longer than the optimal a length is, as a fraction (0.05: 5 % longer)."""
    if optimal == 0:
        return 0.0 if length == 0 else float("inf")
    return float(length / optimal - 1.0)


def _with_optimal_lengths(
    results: list[dict[str, dict[str, Any]]], optimal_lengths: Sequence[float]
) -> None:
    """Give every found route of each pair the pair's published optimal length and its
    suboptimality: its length in cells (1 a lateral move, √2 a diagonal one, the Moving
    AI measure whatever the costs planned with) over the optimal, minus 1."""
    for per_variant, optimal in zip(results, optimal_lengths, strict=True):
        for result in per_variant.values():
            if result["found"]:
                cells = result["lateral"] + math.sqrt(2.0) * result["diagonal"]
                result["length_cells"] = cells
                result["optimal_length"] = float(optimal)
                result["suboptimality"] = _suboptimality(cells, float(optimal))


def _percent(value: float, base: float) -> float:
    if base == 0:
        return 0.0 if value == 0 else float("inf")
    return 100.0 * (value - base) / base


def canonical_variants(names: Sequence[str]) -> tuple[str, ...]:
    """The canonical names of variant names or aliases, without repeats.

    Examples
    --------
    >>> canonical_variants(["pathp", "ds", "PATHP"])
    ('PATHP', 'PATHP+D+S')
    """
    seen: list[str] = []
    for name in names:
        canonical = canonical_variant(name)
        if canonical not in seen:
            seen.append(canonical)
    if not seen:
        raise ParameterError(f"no variant given; valid variants: {', '.join(VARIANTS)}")
    return tuple(seen)


def candidate_cells(grid: Any, variants: Sequence[str], options: PlanOptions) -> np.ndarray:
    """``(x, y)`` of the cells free after the most restrictive preprocessing of the
    variants (phases 1 and 2 of each, with the other ``options``), as an ``(N, 2)``
    array."""
    cells = as_grid(grid)
    free = np.ones(cells.shape, bool)
    for variant in variants:
        free &= _core.preprocess(cells, options.replace(variant=variant)) == 0
    ys, xs = np.nonzero(free)
    return np.stack([xs, ys], axis=1)


def _plan_pairs(
    cells: np.ndarray,
    pairs: list[Pair],
    variants: tuple[str, ...],
    options: PlanOptions,
    cell_size: float | None,
    progress: Callable[[int], None] | None,
) -> list[dict[str, dict[str, Any]]]:
    """Per pair, ``{variant: result}``, planned in chunks so progress can be shown."""
    # The summaries hold no field, so an exact diffusion may stop once the start has
    # its GD: the route is the same.
    if options.diffusion == "exact":
        options = options.replace(diffusion="stop-at-start")
    out: list[dict[str, dict[str, Any]]] = []
    for first in range(0, len(pairs), CHUNK_PAIRS):
        chunk = pairs[first : first + CHUNK_PAIRS]
        plans = _core.plan_many(cells, chunk, list(variants), options, cell_size)
        for offset in range(len(chunk)):
            results = {}
            for plan in plans[offset * len(variants) : (offset + 1) * len(variants)]:
                result: dict[str, Any] = {"found": plan["found"], "route": plan["route"]}
                if plan["metrics"] is not None:
                    result.update(plan["metrics"].to_dict())
                result["shading_dropped"] = plan["shading_dropped"]
                results[plan["variant"]] = result
            out.append(results)
        if progress is not None:
            progress(len(chunk))
    return out


def compare(
    grid: Any,
    *,
    pairs: int | Sequence[Pair] = 50,
    seed: int = 0,
    variants: Sequence[str] = VARIANTS,
    options: PlanOptions | None = None,
    cell_size: float | None = None,
    robot_radius: float | None = None,
    optimal_lengths: Sequence[float] | None = None,
    progress: Callable[[int], None] | None = None,
    **fields: Any,
) -> Comparison:
    """Plan pairs with every variant and collect the runs (docs/model.md §8).

    Parameters
    ----------
    grid
        2-D integer array ``[y, x]``: 0 free, 1 wall, 2 obstacle.
    options, **fields
        The plan options (as for :func:`caplan.plan`; the variant is each of
        ``variants`` in turn).
    pairs
        A number of random pairs, drawn (seeded) uniformly from the cells free after
        the most restrictive preprocessing of the variants, start ≠ goal, keeping only
        pairs with a route in every variant; or explicit ``((x, y), (x, y))`` pairs
        (e.g. from a Moving AI scenario file), all kept.
    robot_radius
        Metres: the enlargement of :func:`caplan.api.inflation_for` (needs ``cell_size``).
    optimal_lengths
        With explicit pairs, each one's optimal length in cells (a scenario's): every
        found route then has ``optimal_length``, ``length_cells`` and ``suboptimality``
        (its length over the optimal, minus 1), and the totals the same over the runs.
    progress
        Called with the number of pairs just planned.

    Raises
    ------
    CaplanError
        When not enough random pairs with a route in every variant exist.

    Examples
    --------
    >>> import numpy as np
    >>> grid = np.zeros((20, 30), np.uint8)
    >>> result = compare(grid, pairs=5, seed=1)
    >>> len(result.runs), result.variants
    (5, ('PATHP', 'PATHP+D', 'PATHP+D+S'))
    """
    cells = as_grid(grid)
    names = canonical_variants(list(variants))
    chosen = plan_options(options, **with_robot_radius(robot_radius, cell_size, fields))
    settings = {
        **{key: value for key, value in chosen.to_dict().items() if key != "variant"},
        "cell_size": None if cell_size is None else float(cell_size),
        "seed": seed,
        "variants": list(names),
    }
    if not isinstance(pairs, int):
        explicit = [((int(s[0]), int(s[1])), (int(g[0]), int(g[1]))) for s, g in pairs]
        if optimal_lengths is not None and len(optimal_lengths) != len(explicit):
            raise ParameterError(
                f"optimal_lengths has {len(optimal_lengths)} values for {len(explicit)} pairs"
            )
        results = _plan_pairs(cells, explicit, names, chosen, cell_size, progress)
        if optimal_lengths is not None:
            _with_optimal_lengths(results, optimal_lengths)
        runs = [
            Run(index, start, goal, result)
            for index, ((start, goal), result) in enumerate(zip(explicit, results, strict=True))
        ]
        return Comparison(names, runs, settings)

    if optimal_lengths is not None:
        raise ParameterError("optimal_lengths needs explicit pairs, not a number of them")
    wanted = operator.index(pairs)
    if not 1 <= wanted <= MAX_PAIRS:
        raise ParameterError(f"pairs must be from 1 to {MAX_PAIRS:,}, not {pairs}")
    candidates = candidate_cells(cells, names, chosen)
    if len(candidates) < 2:
        raise CaplanError(
            f"the map has {len(candidates)} free cell(s) after preprocessing; "
            "a pair needs two (try --inflate 0)"
        )
    rng = np.random.default_rng(seed)
    runs: list[Run] = []
    attempts = 0
    while len(runs) < wanted:
        if attempts > 50 * wanted:
            raise CaplanError(
                f"found only {len(runs)} of {wanted} random pairs with a route in every "
                f"variant after {attempts} tries (the free cells are not connected enough)"
            )
        # Pairs drawn a batch at a time: a comparison without routes stops after its
        # tries, having held no more than one batch.
        batch = min(max(CHUNK_PAIRS, wanted - len(runs)), 64 * CHUNK_PAIRS)
        drawn = rng.integers(0, len(candidates), size=(batch, 2))
        drawn = drawn[drawn[:, 0] != drawn[:, 1]]
        batch_pairs = [
            (tuple(map(int, candidates[a])), tuple(map(int, candidates[b]))) for a, b in drawn
        ]
        attempts += len(batch_pairs)
        for (start, goal), results in zip(
            batch_pairs,
            _plan_pairs(cells, batch_pairs, names, chosen, cell_size, None),
            strict=True,
        ):
            if len(runs) < wanted and all(result["found"] for result in results.values()):
                runs.append(Run(len(runs), start, goal, results))
                if progress is not None:
                    progress(1)
    return Comparison(names, runs, settings)
