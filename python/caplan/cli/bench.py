"""The ``caplan bench`` command: runs :func:`caplan.bench.run_bench` and prints its
report as tables or JSON.

Every size, count and duration a user can ask for is checked before anything is
allocated: a bad value is one line on stderr naming its limit, and exit code 2.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

import click
from rich.table import Table

from caplan.bench import PEERS, TASKS, Repeats, Report, Row, installed_peers, run_bench
from caplan.bench.dynamic import EVENT_MOVES, EVENT_RADIUS, EVENTS, MAX_BLOCK
from caplan.bench.maps import DEFAULT_SIZES, MIN_SIZE
from caplan.bench.report import DEFAULT_TASKS
from caplan.bench.timing import format_ms
from caplan.cli.common import command
from caplan.cli.show import print_json, say, stderr, stdout
from caplan.io import DEFAULT_MAX_CELLS

#: The largest room map (cells a side): the largest map the other commands load.
MAX_SIZE = math.isqrt(DEFAULT_MAX_CELLS)
#: The most seconds of timed calls per planner ``--min-time`` accepts.
MAX_MIN_TIME = 600.0

F = TypeVar("F", bound=Callable[..., Any])

TASK_TITLES = {
    "field": "1. goal-distance field (exact, K_L 1, K_D 1.5, every reachable cell)",
    "route": "2. one route, opposite corners (caplan: PATHP+D, inflate 1, stop-at-start)",
    "ecr": "3. PATHP+D+S pipeline (what ECR costs)",
    "paper": "4. the paper's workload (50 pairs x 3 variants, 100 x 100)",
    "dynamic": f"5. dynamic map: per event, {EVENTS} events (a 1x1 to {MAX_BLOCK}x{MAX_BLOCK} "
    f"block appears or vanishes within {EVENT_RADIUS} cells every {EVENT_MOVES} moves)",
}


def _names(value: str, valid: Sequence[str], what: str) -> list[str]:
    if value.strip().lower() == "none":
        return []
    names = [name.strip() for name in value.split(",") if name.strip()]
    bad = [name for name in names if name not in valid]
    if bad:
        raise click.BadParameter(f"unknown {what} {', '.join(bad)}; choose from {', '.join(valid)}")
    return names


def _names_option(
    what: str, valid: Sequence[str], help_text: str, default: Sequence[str] | None = None
) -> Callable[[F], F]:
    """An option ``--WHAT`` taking names among ``valid``, ``default`` (all of them)
    unless given."""
    return click.option(
        f"--{what}",
        default=",".join(valid if default is None else default),
        show_default=True,
        callback=lambda _ctx, _param, value: _names(value, valid, what),
        help=help_text,
    )


def _sizes(value: str) -> list[int]:
    """The sizes of ``--sizes``, each from :data:`MIN_SIZE` to :data:`MAX_SIZE`."""
    try:
        sizes = [int(part) for part in value.split(",") if part.strip()]
    except ValueError:
        raise click.BadParameter(f"sizes must be comma-separated integers, not {value!r}") from None
    if not sizes:
        raise click.BadParameter(f"give at least one size of at least {MIN_SIZE} cells")
    bad = [str(size) for size in sizes if not MIN_SIZE <= size <= MAX_SIZE]
    if bad:
        raise click.BadParameter(
            f"size{'s' if len(bad) > 1 else ''} {', '.join(bad)} out of range: a room map has "
            f"{MIN_SIZE} to {MAX_SIZE} cells a side (at most {DEFAULT_MAX_CELLS // 2**20} Mi cells)"
        )
    return sizes


class _Seconds(click.FloatRange):
    """A finite number of seconds from 0 to :data:`MAX_MIN_TIME` (NaN passes a range)."""

    def __init__(self) -> None:
        super().__init__(min=0.0, max=MAX_MIN_TIME)

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        seconds = super().convert(value, param, ctx)
        if math.isnan(seconds):
            self.fail(f"{value} is not a number of seconds from 0 to {MAX_MIN_TIME:g}", param, ctx)
        return seconds


def _print_dynamic(rows: Sequence[Row]) -> None:
    """The dynamic task: per planner, its time per event and how many times faster it
    is than the plan from scratch and than D* Lite."""
    table = Table(title=TASK_TITLES["dynamic"])
    columns = (
        "map",
        "tool",
        "median ms",
        "mean ms",
        "p90 ms",
        "max ms",
        "x scratch",
        "x D* Lite",
        "x D* mean",
        "mem",
    )
    for column in columns:
        table.add_column(column, justify="left" if column in ("map", "tool") else "right")
    streams, notes = {}, {}
    for row in rows:
        timing, extra = row.timing, row.extra
        if timing is None or not row.agrees:
            notes[row.tool] = f"{row.map} {row.tool}: {row.note}"
            continue
        memory = extra.get("memory_over_field")
        table.add_row(
            row.map,
            row.tool,
            format_ms(timing.median),
            format_ms(extra["mean_s"]),
            format_ms(extra["p90_s"]),
            format_ms(timing.max),
            f"{extra['times_faster_than_scratch']:.1f}",
            f"{extra['times_faster_than_d_star_lite']:.2f}",
            f"{extra['mean_times_faster_than_d_star_lite']:.2f}",
            "" if memory is None else f"{memory:.2f}",
        )
        streams[row.map] = (
            f"{row.map}: {extra['events']:.0f} events, {extra['appeared']:.0f} appear, "
            f"{extra['no_route']:.0f} leave no route, {extra['start_pinned']:.0f} with the robot "
            "in an enlarged margin"
        )
        notes[row.tool] = f"{row.tool}: {row.note}"
    stdout.print(table)
    for line in [*streams.values(), *notes.values()]:
        stdout.print(f"  {line}", style="dim")
    stdout.print(
        "  x D* Lite: D* Lite's median over the tool's; x D* mean: the same of the means "
        "(a whole stream's time)",
        style="dim",
    )
    stdout.print("  mem: a Planner's bytes over the goal-distance field's (8 a cell)", style="dim")


def _print_tables(report: Report, data: dict[str, Any], tasks: Sequence[str]) -> None:
    for task in tasks:
        rows = [row for row in report.rows if row.task == task]
        if not rows:
            continue
        if task == "dynamic":
            _print_dynamic(rows)
            continue
        table = Table(title=TASK_TITLES[task])
        for column in ("map", "tool", "median ms", "min-max ms", "peak MB", "agrees"):
            table.add_column(column, justify="right" if " " in column else "left")
        notes = []
        for row in rows:
            timing = row.timing
            spread = "" if timing is None else f"{format_ms(timing.min)}-{format_ms(timing.max)}"
            peak = "" if timing is None or timing.peak_mb is None else f"{timing.peak_mb:,.1f}"
            mark = {True: "yes", False: "NO", None: "-"}[row.agrees]
            if row.note:
                notes.append(f"{row.map} {row.tool}: {row.note}")
            median = format_ms(timing.median if timing else None)
            table.add_row(row.map, row.tool, median, spread, peak, mark)
        stdout.print(table)
        for note in dict.fromkeys(notes):
            stdout.print(f"  {note}", style="dim")
    ratios = data["ratios"]
    if ratios:
        table = Table(title="caplan against the fastest peer (x faster)")
        for column in ("task", "map", "caplan ms", "fastest peer", "peer ms", "ratio"):
            table.add_column(column)
        for entry in ratios:
            table.add_row(
                entry["task"],
                entry["map"],
                format_ms(entry["median_s"]),
                entry["fastest_peer"],
                format_ms(entry["fastest_peer_s"]),
                f"{entry['ratio']:.1f}",
            )
        stdout.print(table)
    if data["field_time_exponent"] is not None:
        stdout.print(
            f"field time ~ cells^{data['field_time_exponent']:.2f} (room maps of 512² and up)"
        )


@command(name="bench")
@click.option(
    "--sizes",
    default=",".join(map(str, DEFAULT_SIZES)),
    show_default=True,
    callback=lambda _ctx, _param, value: _sizes(value),
    help=f"Room map sizes (cells a side, {MIN_SIZE} to {MAX_SIZE}), comma-separated; "
    "1024 adds the 20% random map.",
)
@_names_option(
    "peers",
    PEERS,
    "Peers to time, comma-separated, or 'none'; those not installed are listed and skipped.",
)
@_names_option(
    "tasks",
    TASKS,
    "Tasks to run, comma-separated; 'dynamic' (a changing map) runs only when asked.",
    DEFAULT_TASKS,
)
@click.option(
    "--runs",
    type=click.IntRange(min=1, max=Repeats.max_runs),
    default=5,
    show_default=True,
    help="Timed runs per planner at least (after one warm-up).",
)
@click.option(
    "--min-time",
    type=_Seconds(),
    default=1.0,
    show_default=True,
    help="Seconds of timed calls per planner at least: fast calls run more often "
    f"(at most {Repeats.max_runs} times).",
)
@click.option(
    "--seed",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="Seed of the maps and pairs.",
)
@click.option(
    "--no-memory",
    is_flag=True,
    help="Skip the peak memory measurement (one call less per planner).",
)
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of tables.")
def bench(
    sizes: list[int],
    peers: list[str],
    tasks: list[str],
    runs: int,
    min_time: float,
    seed: int,
    no_memory: bool,
    as_json: bool,
) -> None:
    """Time caplan and the installed peer planners on the same seeded maps.

    Tasks: the exact goal-distance field (K_L 1, K_D 1.5), one route between opposite
    corners, the PATHP+D+S pipeline (what ECR costs) and the paper's workload (50 pairs
    x 3 variants on a 100 x 100 room map); with --tasks dynamic, a robot on a room map
    whose blocks appear and vanish, each event timed for caplan.Planner, D* Lite and
    caplan.plan from scratch (docs/model.md §9). Times are medians of at least --runs calls
    and --min-time seconds after a warm-up, reported only when the answers agree; the
    ratio is the fastest peer's median over caplan's. Install the peers with
    `pip install caplan[bench]`.
    """
    missing = installed_peers(peers)[1]
    if missing:
        say(f"not installed, skipped: {', '.join(missing)} (pip install 'caplan[bench]')")
    report = run_bench(
        sizes,
        peers,
        Repeats(runs=runs, min_seconds=min_time),
        seed,
        tasks,
        memory=not no_memory,
        progress=lambda what: stderr.print(what, style="dim"),
    )
    data = report.as_dict()
    if as_json:
        print_json(data, indent=2)
        return
    _print_tables(report, data, tasks)
