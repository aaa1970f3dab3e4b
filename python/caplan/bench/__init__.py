"""caplan against the grid planners users would otherwise pick.

Seeded maps (:mod:`~caplan.bench.maps`), the same map for every planner in one process,
timed after a warm-up as medians of at least a count of calls and a minimum time
(:mod:`~caplan.bench.timing`). A planner's time is reported only once its answer agrees
with the reference (:mod:`~caplan.bench.checks`); the whole goal-distance field is
compared with ``tcod.path.dijkstra2d`` (cardinal 2, diagonal 3, halved) when tcod is
installed. The peers are adapters (:mod:`~caplan.bench.peers`), the tasks are written
against them (:mod:`~caplan.bench.tasks`), and a run is a :class:`Report`
(:mod:`~caplan.bench.report`).

This package returns rows of data and prints nothing. Points are ``(x, y)``, arrays
``[y, x]``.
"""

from __future__ import annotations

from caplan.bench.checks import AgreementError, check_field, check_value, path_cost
from caplan.bench.dynamic import dynamic_rows, event_stream
from caplan.bench.maps import DEFAULT_SIZES, BenchMap, bench_map, bench_maps, random_map, room_map
from caplan.bench.peers import (
    ADAPTERS,
    PEERS,
    Adapter,
    Prepared,
    Query,
    Solver,
    installed_peers,
    tcod_reference,
)
from caplan.bench.report import (
    DEFAULT_TASKS,
    TASKS,
    Report,
    Row,
    fastest_peer_ratios,
    machine,
    time_per_cell_exponent,
)
from caplan.bench.tasks import ecr_rows, field_rows, paper_rows, route_rows, run_bench
from caplan.bench.timing import Repeats, Timing, measure_memory, time_calls

__all__ = [
    "ADAPTERS",
    "DEFAULT_SIZES",
    "DEFAULT_TASKS",
    "PEERS",
    "TASKS",
    "Adapter",
    "AgreementError",
    "BenchMap",
    "Prepared",
    "Query",
    "Repeats",
    "Report",
    "Row",
    "Solver",
    "Timing",
    "bench_map",
    "bench_maps",
    "check_field",
    "check_value",
    "dynamic_rows",
    "ecr_rows",
    "event_stream",
    "fastest_peer_ratios",
    "field_rows",
    "installed_peers",
    "machine",
    "measure_memory",
    "paper_rows",
    "path_cost",
    "random_map",
    "room_map",
    "route_rows",
    "run_bench",
    "tcod_reference",
    "time_calls",
    "time_per_cell_exponent",
]
