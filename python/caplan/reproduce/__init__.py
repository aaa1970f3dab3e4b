"""Rerun the paper's experiments and write a report that sets caplan's numbers beside
the paper's, line by line (``caplan reproduce``).

- :mod:`caplan.reproduce.paper`: every number the paper reports, with its figure;
- :mod:`caplan.reproduce.experiments`: the experiments, as JSON-ready numbers;
- :mod:`caplan.reproduce.ties`: the rotations a route's tie rule leaves open;
- :mod:`caplan.reproduce.figures`: the pictures;
- :mod:`caplan.reproduce.report`: ``report.md`` and ``report.json``.

:func:`reproduce` runs them all and writes the report's folder whole (through
:func:`caplan.output.staged_folder`): every file it may write is named up front
(:func:`output_names`), so an existing one refuses the whole report before any work
unless ``overwrite``, and an interrupted run leaves nothing half-written.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import caplan
from caplan import output
from caplan.compare import Comparison
from caplan.environments import environment
from caplan.errors import ParameterError
from caplan.reproduce import experiments, figures, report
from caplan.reproduce.paper import LONG_ROUTES, PAIR_CHANGE

#: The real maps of the report when none are given: a ROS map and a Moving AI map of
#: the sample data in caplan's repository (paths relative to where the command runs).
DEFAULT_REAL_MAPS = (
    "tests/data/ros/turtlebot3_world/map.yaml",
    "tests/data/movingai/dao/den312d.map",
)
#: Seeded maps of each family by default (``--maps``).
DEFAULT_MAPS = 5

__all__ = [
    "DEFAULT_MAPS",
    "DEFAULT_REAL_MAPS",
    "LONG_ROUTES",
    "PAIR_CHANGE",
    "Reproduction",
    "output_names",
    "reproduce",
]


@dataclass
class Reproduction:
    """What one run measured (JSON-ready, but for the plans of the long routes and the
    comparisons), and the pictures it wrote (``figures``: key to file name, relative to
    ``out``)."""

    out: Path
    pairs: int
    seed: int
    maps: int
    long_routes: dict[str, dict[str, Any]] = field(default_factory=dict)
    plans: dict[str, dict[str, caplan.PlanResult]] = field(default_factory=dict)
    comparisons: dict[str, Comparison] = field(default_factory=dict)
    pair_summaries: dict[str, dict[str, Any]] = field(default_factory=dict)
    lengths: list[dict[str, float]] = field(default_factory=list)
    ties: dict[str, dict[str, float]] = field(default_factory=dict)
    families: dict[str, dict[str, Any]] = field(default_factory=dict)
    sweep: list[dict[str, Any]] = field(default_factory=list)
    real: dict[str, dict[str, Any]] = field(default_factory=dict)
    navigation: dict[str, Any] = field(default_factory=dict)
    literal: dict[str, dict[str, Any]] = field(default_factory=dict)
    astar: dict[str, dict[str, Any]] = field(default_factory=dict)
    figures: dict[str, str] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """Every figure of the run and the paper's beside it, JSON-ready."""
        return report.report_json(self)


def output_names() -> list[str]:
    """Every file :func:`reproduce` may write, relative to its folder."""
    return ["report.md", "report.json", *figures.FIGURE_NAMES.values()]


def _real_maps(real: Sequence[str | Path] | None, notes: list[str]) -> list[str | Path]:
    if real is not None:
        return list(real)
    found = [path for path in DEFAULT_REAL_MAPS if Path(path).is_file()]
    if len(found) < len(DEFAULT_REAL_MAPS):
        notes.append(
            "Real maps: the sample maps of caplan's repository were not found here "
            f"({', '.join(DEFAULT_REAL_MAPS)}); run from the repository or pass --real MAP."
        )
    return found


def run_experiments(
    reproduction: Reproduction,
    real: Sequence[str | Path] | None = None,
    progress: Callable[[str], None] | None = None,
) -> None:
    """Run every experiment into ``reproduction`` (nothing is written)."""
    say = progress or (lambda _: None)
    pairs, seed, maps = reproduction.pairs, reproduction.seed, reproduction.maps
    say("long routes")
    for name in experiments.LONG_ROUTE_MAPS:
        rows, plans = experiments.long_route(environment(name))
        reproduction.long_routes[name], reproduction.plans[name] = rows, plans
    say("random pairs")
    for name in experiments.PAIR_MAPS:
        env = environment(name)
        summary, comparison = experiments.map_figures(env, pairs, seed)
        reproduction.pair_summaries[name] = summary
        reproduction.comparisons[name] = comparison
        reproduction.ties[name] = experiments.tie_rule_totals(env, comparison)
    paper_maps = [reproduction.comparisons[name] for name in ("E1", "E2")]
    reproduction.lengths = experiments.lowered_by_length(paper_maps)
    say("exact against literal diffusion, A*")
    for name in ("E1", "E2"):
        env, comparison = environment(name), reproduction.comparisons[name]
        reproduction.literal[name] = experiments.exact_against_literal(env, comparison)
        reproduction.astar[name] = experiments.against_astar(env, comparison)
    say(f"{maps} seeded maps of each family")
    reproduction.families = experiments.families(maps, pairs, seed)
    say("the cluster density sweep")
    reproduction.sweep = experiments.density_sweep(maps, pairs, seed)
    say("real maps")
    reproduction.real = experiments.real_maps(_real_maps(real, reproduction.notes), pairs, seed)
    say("the e-puck on E3")
    reproduction.navigation = experiments.navigation(environment("E3"))


def reproduce(
    out: str | Path,
    *,
    pairs: int = 50,
    seed: int = 0,
    maps: int = DEFAULT_MAPS,
    real: Sequence[str | Path] | None = None,
    overwrite: bool = False,
    progress: Callable[[str], None] | None = None,
) -> Reproduction:
    """Run every experiment and write ``out/report.md``, ``out/report.json`` and the
    pictures they show.

    Parameters
    ----------
    out
        The report's folder (made if missing; other files in it are left alone).
    pairs, seed
        Random pairs per map and their seed (docs/model.md §8).
    maps
        Seeded maps of each family (:data:`caplan.environments.FAMILIES`), seeds ``0 …
        maps - 1``, and of each density of the sweep.
    real
        Real maps to run the random pairs on; ``None`` for :data:`DEFAULT_REAL_MAPS`
        where they exist.
    overwrite
        Replace report files that exist (else an existing one refuses the whole run).
    progress
        Called with the name of each experiment as it starts.

    Raises
    ------
    FileExistsError
        A file of :func:`output_names` exists in ``out`` and ``overwrite`` is false.
    ParameterError
        ``pairs`` or ``maps`` below 1, or ``seed`` below 0.
    """
    if pairs < 1 or maps < 1 or seed < 0:
        raise ParameterError(
            f"pairs and maps must be at least 1 and seed at least 0, not {pairs}, {maps} and {seed}"
        )
    target = Path(out)
    with output.staged_folder(target, output_names(), overwrite=overwrite) as staging:
        reproduction = Reproduction(target, pairs, seed, maps)
        run_experiments(reproduction, real, progress)
        figures.draw(reproduction, staging)
        (staging / "report.md").write_text(report.report_markdown(reproduction))
        text = json.dumps(reproduction.to_dict(), indent=1, allow_nan=False)
        (staging / "report.json").write_text(text + "\n")
    return reproduction
