"""What a benchmark run reports: its rows, the machine, caplan against the fastest peer,
and the JSON shape of it all (:meth:`Report.as_dict`)."""

from __future__ import annotations

import contextlib
import os
import platform
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import caplan
from caplan.bench.peers import PEERS, package_version
from caplan.bench.timing import Timing

#: The tasks, in the order a report lists them.
TASKS = ("field", "route", "ecr", "paper", "dynamic")
#: The tasks a run does unless asked: ``dynamic`` times from-scratch plans at every
#: event, minutes on the largest maps.
DEFAULT_TASKS = ("field", "route", "ecr", "paper")


@dataclass
class Row:
    """One planner on one map in one task."""

    task: str
    map: str
    size: int
    tool: str
    timing: Timing | None = None
    agrees: bool | None = None
    note: str = ""
    extra: dict[str, float] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        row: dict[str, Any] = {
            "task": self.task,
            "map": self.map,
            "size": self.size,
            "tool": self.tool,
        }
        if self.timing is not None:
            row.update(
                median_s=self.timing.median,
                min_s=self.timing.min,
                max_s=self.timing.max,
                runs=len(self.timing.runs),
                peak_mb=self.timing.peak_mb,
                traced_mb=self.timing.traced_mb,
            )
        row.update(agrees=self.agrees, note=self.note, **self.extra)
        return row


def fastest_peer_ratios(rows: Sequence[Row]) -> list[dict[str, Any]]:
    """Per task and map, caplan's median against the fastest peer's: how many times
    faster caplan is (above 1) or slower (below 1). The dynamic task compares its
    planners among themselves, in its rows."""
    summary = []
    keys = sorted(
        {(row.task, row.map, row.size) for row in rows if row.task != "dynamic"},
        key=lambda k: (TASKS.index(k[0]), k[2], k[1]),
    )
    for task, name, size in keys:
        group = [row for row in rows if (row.task, row.map) == (task, name) and row.timing]
        ours = [row for row in group if row.tool.startswith("caplan")]
        theirs = [row for row in group if not row.tool.startswith("caplan")]
        if not ours or not theirs:
            continue
        fastest = min(theirs, key=lambda row: row.timing.median)  # type: ignore[union-attr]
        for row in ours:
            summary.append(
                {
                    "task": task,
                    "map": name,
                    "size": size,
                    "tool": row.tool,
                    "median_s": row.timing.median,  # type: ignore[union-attr]
                    "fastest_peer": fastest.tool,
                    "fastest_peer_s": fastest.timing.median,  # type: ignore[union-attr]
                    "ratio": fastest.timing.median / row.timing.median,  # type: ignore[union-attr]
                }
            )
    return summary


def time_per_cell_exponent(
    rows: Sequence[Row], task: str = "field", tool: str = "caplan"
) -> float | None:
    """The exponent ``k`` of the least-squares fit ``time ∝ cells^k`` over the room
    maps of 512² and up (1 means time per cell flat)."""
    points = [
        (row.size**2, row.timing.median)
        for row in rows
        if row.task == task
        and row.tool == tool
        and row.timing
        and row.map.startswith("rooms-")
        and row.size >= 512
    ]
    if len(points) < 2:
        return None
    cells, seconds = np.log([p[0] for p in points]), np.log([p[1] for p in points])
    return float(np.polyfit(cells, seconds, 1)[0])


def machine() -> dict[str, Any]:
    """What the benchmark ran on."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            for line in info:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    memory = None
    with contextlib.suppress(ValueError, OSError, AttributeError):
        memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "memory_gib": None if memory is None else round(memory, 1),
        "system": f"{platform.system()} {platform.release()}",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "caplan": caplan.__version__,
        "peers": {name: package_version(name) for name in PEERS},
    }


@dataclass
class Report:
    """Everything a run measured."""

    settings: dict[str, Any]
    installed: list[str]
    missing: list[str]
    rows: list[Row]

    def as_dict(self) -> dict[str, Any]:
        return {
            "machine": machine(),
            "settings": self.settings,
            "peers": {"installed": self.installed, "missing": self.missing},
            "results": [row.as_dict() for row in self.rows],
            "ratios": fastest_peer_ratios(self.rows),
            "field_time_exponent": time_per_cell_exponent(self.rows),
        }
