"""The benchmark's four tasks and :func:`run_bench`, which runs them on the maps.

Each task returns rows: caplan's own, its answer checked against the reference
(``tcod.path.dijkstra2d`` when tcod is among the peers), then one row per peer solver of
the task (:mod:`caplan.bench.peers`), timed and checked the same way for every peer.
"""

from __future__ import annotations

import functools
import json
import os
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

import caplan
from caplan import _core
from caplan.bench.checks import (
    AgreementError,
    check_distances,
    check_field,
    check_route,
    check_value,
)
from caplan.bench.dynamic import dynamic_rows
from caplan.bench.maps import (
    DEFAULT_SIZES,
    FREE,
    OBSTACLE,
    BenchMap,
    Point,
    bench_maps,
    map_seed,
    room_map,
)
from caplan.bench.peers import (
    ADAPTERS,
    DIAGONAL,
    PEERS,
    Adapter,
    Query,
    Solver,
    installed_peers,
    peer_packages,
    solvers,
    tcod_reference,
)
from caplan.bench.report import DEFAULT_TASKS, Report, Row
from caplan.bench.timing import Repeats, format_ms, time_and_measure, time_calls
from caplan.errors import ParameterError

#: The paper's workload (docs/model.md §8): pairs on a 100 × 100 room map, every variant.
PAPER_SIZE = 100
PAPER_PAIRS = 50


def _peer_row(
    bench: BenchMap,
    solver: Solver,
    query: Query,
    check: Callable[[Any], object],
    runs: int | Repeats,
    memory: bool,
) -> Row:
    """Time a peer's solver and check its answer; a solver whose answer disagrees (or
    that fails) gets no time."""
    row = Row(solver.task, bench.name, bench.size, solver.tool)
    try:
        prepared = solver.prepare(query)
        result, timing = time_and_measure(prepared.run, runs, memory)
        check(prepared.read(result))
    except AgreementError as error:
        row.agrees, row.note = False, f"disagrees: {error}"
        return row
    except Exception as error:  # a peer's own failure is reported, not raised
        row.agrees, row.note = False, f"failed: {type(error).__name__}: {error}"
        return row
    row.timing, row.agrees, row.note = timing, True, solver.note
    return row


def _what(solver: Solver) -> str:
    """How disagreement notes name ``solver``."""
    return solver.tool + (" (1 / 1 costs)" if solver.unit_costs else "")


def _farthest(field_values: np.ndarray) -> Point:
    """A reachable cell of the highest GD."""
    reachable = np.where(np.isfinite(field_values), field_values, -1.0)
    y, x = np.unravel_index(int(np.argmax(reachable)), field_values.shape)
    return int(x), int(y)


def field_rows(
    bench: BenchMap,
    peers: Sequence[str],
    runs: int | Repeats,
    memory: bool = True,
    *,
    adapters: Sequence[Adapter] = ADAPTERS,
) -> list[Row]:
    """Task 1: the exact 1 / 1.5 goal-distance field of every reachable cell. A peer
    with unit costs only is checked against caplan's 1 / 1 field."""
    grid, goal, start = bench.grid, bench.goal, bench.start
    reference = tcod_reference(grid, goal) if "tcod" in peers else None
    field_values, timing = time_and_measure(
        lambda: caplan.goal_distance(grid, goal=goal), runs, memory
    )
    row = Row("field", bench.name, bench.size, "caplan", timing)
    if reference is not None:
        check_field(field_values, reference, f"caplan field on {bench.name}")
        row.agrees, row.note = True, "whole field = tcod.dijkstra2d"
    else:
        row.note = "unchecked: the reference (tcod) was not run"
    exact = field_values if reference is None else reference

    @functools.cache
    def expected(diagonal: float) -> np.ndarray:
        return exact if diagonal == DIAGONAL else caplan.goal_distance(grid, goal=goal, kd=diagonal)

    query = Query(bench, _farthest(exact))
    rows = [row]
    for solver in solvers("field", peers, adapters):
        check = functools.partial(
            check_distances, reference=expected(solver.diagonal), start=start, what=_what(solver)
        )
        rows.append(_peer_row(bench, solver, query, check, runs, memory))
    return rows


def _caplan_route(
    task: str,
    bench: BenchMap,
    variant: str,
    peers: Sequence[str],
    runs: int | Repeats,
    memory: bool,
) -> tuple[Row, Any]:
    """Time caplan's whole ``variant`` pipeline on the route of ``bench`` (its
    enlargement steps, diffusion bounded and stopped at the start, route, metrics) and
    check the route: it costs the GD the plan reports and, when tcod is among the peers,
    the least of any route on the lattice the plan ran on."""
    grid, start, target = bench.grid, bench.start, bench.target
    tool = f"caplan {variant}"

    def plan() -> Any:
        return caplan.plan(
            grid, start, target, variant, inflate=bench.inflate, diffusion="stop-at-start"
        )

    result, timing = time_and_measure(plan, runs, memory)
    if result.route is None:
        raise AgreementError(f"{tool} found no route on {bench.name}")
    lattice_free = np.isin(result.lattice, (0, 5, 6))
    ends = (start, target)
    cost = check_route(
        result.route, lattice_free, ends, DIAGONAL, result.metrics.cost, f"{tool} route"
    )
    row = Row(task, bench.name, bench.size, tool, timing)
    if "tcod" in peers:
        lattice = np.where(lattice_free, FREE, OBSTACLE).astype(np.uint8)
        expected = float(tcod_reference(lattice, target)[start[1], start[0]])
        check_value(cost, expected, f"{tool} GD(start) against tcod on the lattice it ran on")
        row.agrees, row.note = True, "cost = tcod.dijkstra2d on the enlarged map"
    else:
        row.note = "unchecked: the reference (tcod) was not run"
    return row, result


def route_rows(
    bench: BenchMap,
    peers: Sequence[str],
    runs: int | Repeats,
    memory: bool = True,
    *,
    adapters: Sequence[Adapter] = ADAPTERS,
) -> list[Row]:
    """Task 2: one route between opposite corners. caplan runs its whole PATHP+D
    pipeline (the map's enlargement steps, diffusion bounded and stopped at the start,
    route, metrics); the peers plan on the map without enlargement, and their route
    must cost the start's GD with their costs."""
    grid, start, target = bench.grid, bench.start, bench.target
    row, result = _caplan_route("route", bench, "PATHP+D", peers, runs, memory)
    row.extra = {f"{phase}_s": seconds for phase, seconds in result.timings.items()}

    @functools.cache
    def expected(diagonal: float) -> float:
        return float(caplan.goal_distance(grid, goal=target, kd=diagonal)[start[1], start[0]])

    query = Query(bench)
    rows = [row]
    for solver in solvers("route", peers, adapters):
        check = functools.partial(
            check_route,
            free=bench.free,
            ends=(start, target),
            diagonal=solver.diagonal,
            expected=expected(solver.diagonal),
            what=_what(solver),
        )
        rows.append(_peer_row(bench, solver, query, check, runs, memory))
    return rows


def ecr_rows(
    bench: BenchMap, peers: Sequence[str], runs: int | Repeats, memory: bool = True
) -> list[Row]:
    """Task 3: the whole PATHP+D+S pipeline on the route of task 2, and what ECR costs
    next to the field of task 1."""
    grid, start, target, inflate = bench.grid, bench.start, bench.target, bench.inflate
    row, result = _caplan_route("ecr", bench, "PATHP+D+S", peers, runs, memory)
    plain = caplan.plan(grid, start, target, "PATHP+D", inflate=inflate)
    change = result.metrics.distance - plain.metrics.distance
    # The shading alone, as the core timed it in plans repeated as the field is below.
    shades: list[float] = []

    def shade() -> None:
        timings = caplan.plan(grid, start, target, "PATHP+D+S", inflate=inflate).timings
        shades.append(timings["shade"])

    time_calls(shade, runs, warmup=0)
    _, field_timing = time_calls(lambda: caplan.goal_distance(grid, goal=bench.goal), runs)
    shade_median = statistics.median(shades)
    row.note = (
        f"ECR {format_ms(shade_median)} ms against the field's "
        f"{format_ms(field_timing.median)} ms; "
        f"{result.shaded_cells} cells shaded in {result.steps['shade']} steps; "
        f"distance {change:+g} against PATHP+D"
        + ("; shading dropped" if result.shading_dropped else "")
    )
    row.extra = {
        "shade_s": shade_median,
        "field_s": field_timing.median,
        **{f"{phase}_s": seconds for phase, seconds in result.timings.items() if phase != "shade"},
    }
    return [row]


def _paper_pairs(grid: np.ndarray, seed: int) -> list[tuple[Point, Point]]:
    """The pairs ``caplan compare`` draws (docs/model.md §8) on ``grid``."""
    from caplan.compare import compare

    return [(run.start, run.goal) for run in compare(grid, pairs=PAPER_PAIRS, seed=seed).runs]


def paper_rows(seed: int, runs: int | Repeats) -> list[Row]:
    """Task 4: the paper's workload, 50 pairs × 3 variants on a 100 × 100 room map: in
    the core (one ``plan_many`` call), and ``caplan compare`` as a command, start-up
    of the interpreter included."""
    grid = room_map(PAPER_SIZE, seed=map_seed(seed, PAPER_SIZE))
    name = f"rooms-{PAPER_SIZE}"
    pairs = _paper_pairs(grid, seed)
    variants = list(caplan.VARIANTS)
    options = caplan.PlanOptions(diffusion="stop-at-start")

    def core() -> Any:
        # As `caplan compare` plans: the summaries keep no field.
        return _core.plan_many(grid, pairs, variants, options)

    plans, timing = time_calls(core, runs)
    if not all(plan["found"] for plan in plans):
        raise AgreementError("a pair of the paper's workload has no route")
    rows = [
        Row(
            "paper",
            name,
            PAPER_SIZE,
            "caplan core",
            timing,
            agrees=True,
            note=f"{len(pairs)} pairs x {len(variants)} variants, one plan_many call",
        )
    ]
    text = "\n".join("".join(".W#"[code] for code in row) for row in grid)
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "rooms.txt")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text + "\n")
        command = [sys.executable, "-m", "caplan", "compare", path, "--pairs", str(PAPER_PAIRS)]
        command += ["--seed", str(seed), "--json"]

        def cli() -> subprocess.CompletedProcess[bytes]:
            return subprocess.run(command, capture_output=True, check=True)

        completed, cli_timing = time_calls(cli, runs)
    output = json.loads(completed.stdout)
    rows.append(
        Row(
            "paper",
            name,
            PAPER_SIZE,
            "caplan compare (command)",
            cli_timing,
            agrees=True,
            note=f"wall time of `caplan compare MAP --pairs {PAPER_PAIRS}`, start-up included",
        )
    )
    if not isinstance(output, dict):
        raise AgreementError("caplan compare --json printed no object")
    return rows


def run_bench(
    sizes: Sequence[int] = DEFAULT_SIZES,
    peers: Sequence[str] = PEERS,
    runs: int | Repeats = 5,
    seed: int = 0,
    tasks: Sequence[str] = DEFAULT_TASKS,
    memory: bool = True,
    progress: Callable[[str], None] | None = None,
    adapters: Sequence[Adapter] = ADAPTERS,
) -> Report:
    """Run the tasks on the maps with the installed ``peers`` (the missing ones are
    listed in the report, not errors); ``runs`` says how often each is timed.
    ``peers`` are package names of ``adapters``."""
    repeats = Repeats.of(runs)
    known = peer_packages(adapters)
    unknown = [name for name in peers if name not in known]
    if unknown:
        raise ParameterError(f"unknown peers {unknown}; the peers are {', '.join(known)}")
    installed, missing = installed_peers(peers, adapters)
    rows: list[Row] = []
    say = progress or (lambda _: None)
    maps = bench_maps(sizes, seed) if set(tasks) - {"paper"} else []
    for bench in maps:
        if "field" in tasks:
            say(f"field {bench.name}")
            rows += field_rows(bench, installed, repeats, memory, adapters=adapters)
        if "route" in tasks:
            say(f"route {bench.name}")
            rows += route_rows(bench, installed, repeats, memory, adapters=adapters)
        if "ecr" in tasks:
            say(f"ecr {bench.name}")
            rows += ecr_rows(bench, installed, repeats, memory)
        if "dynamic" in tasks and bench.name.startswith("rooms-"):
            say(f"dynamic {bench.name}")
            rows += dynamic_rows(bench, seed, repeats)
    if "paper" in tasks:
        say("paper workload")
        rows += paper_rows(seed, repeats)
    settings = {
        "sizes": list(sizes),
        "runs": repeats.runs,
        "min_seconds": repeats.min_seconds,
        "seed": seed,
        "tasks": list(tasks),
        "peers": list(peers),
    }
    return Report(settings, installed, missing, rows)
