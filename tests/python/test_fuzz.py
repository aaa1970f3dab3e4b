"""The fuzz harness of the Python boundary: the map readers fed random and mutated bytes,
and the planner fed random arguments. Nothing may escape but caplan's own errors (and
``TypeError`` for arguments of the wrong type, ``FileNotFoundError`` for a missing
image); whatever loads is a valid map.

The number of cases per test comes from ``CAPLAN_FUZZ_CASES`` (default 150) and the
seed from ``CAPLAN_FUZZ_SEED``: a long run is
``CAPLAN_FUZZ_CASES=20000 CAPLAN_FUZZ_SEED=7 pytest tests/python/test_fuzz.py``.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import caplan
from caplan.io import read_movingai_scen

CASES = int(os.environ.get("CAPLAN_FUZZ_CASES", "150"))
SEED = int(os.environ.get("CAPLAN_FUZZ_SEED", "0"))
REPOSITORY = Path(__file__).resolve().parents[2]
SAMPLE = REPOSITORY / "tests" / "data"
#: A small cell limit, so that a mutated header cannot make a reader decode much.
MAX_CELLS = 1 << 20


def mutated(data: bytes, rng: np.random.Generator) -> bytes:
    """``data`` with a few random edits: flipped bytes, a cut, an insertion, or noise."""
    buffer = bytearray(data)
    kind = rng.integers(5)
    if kind == 0 and buffer:
        for index in rng.integers(0, len(buffer), size=rng.integers(1, 9)):
            buffer[index] = int(rng.integers(256))
    elif kind == 1 and buffer:
        del buffer[int(rng.integers(len(buffer))) :]
    elif kind == 2:
        at = int(rng.integers(len(buffer) + 1))
        buffer[at:at] = rng.integers(
            0, 256, size=int(rng.integers(1, 64)), dtype=np.uint8
        ).tobytes()
    elif kind == 3 and buffer:
        # Digits changed in the text: sizes, thresholds, coordinates.
        digits = [index for index, byte in enumerate(buffer) if 48 <= byte <= 57]
        for index in rng.choice(digits, size=min(len(digits), 4), replace=False) if digits else []:
            buffer[index] = int(rng.integers(48, 58))
    else:
        buffer = bytearray(rng.integers(0, 256, size=int(rng.integers(0, 512)), dtype=np.uint8))
    return bytes(buffer)


def check_loaded(data: caplan.MapData) -> None:
    grid = data.grid
    assert grid.dtype == np.uint8 and grid.ndim == 2 and grid.size > 0
    assert grid.size <= MAX_CELLS
    assert set(np.unique(grid)) <= {0, 1, 2}
    for point in (data.start, data.goal):
        if point is not None:
            x, y = point
            assert 0 <= x < grid.shape[1] and 0 <= y < grid.shape[0]
            assert grid[y, x] == 0


def load_or_refuse(path: Path) -> None:
    try:
        data = caplan.load_map(path, max_cells=MAX_CELLS)
    except (caplan.CaplanError, FileNotFoundError):
        return
    check_loaded(data)


def greyscale_png(folder: Path) -> Path:
    levels = np.full((40, 60), 254, np.uint8)
    levels[10:30, 20:25] = 0
    path = folder / "grey.png"
    Image.fromarray(levels).save(path)
    return path


@pytest.mark.parametrize(
    "source",
    [
        REPOSITORY / "maps" / "E1.png",
        SAMPLE / "movingai" / "dao" / "arena.map",
        "ascii",
        "greyscale",
        "pgm",
    ],
    ids=["palette", "movingai", "ascii", "greyscale", "pgm"],
)
def test_readers_refuse_or_read_mutated_files(source: object, tmp_path: Path) -> None:
    rng = np.random.default_rng([SEED, hash(str(source)) % 2**32])
    if source == "ascii":
        original, suffix = b"WWWWWW\nWS..GW\nW.##.W\nWWWWWW\n", ".txt"
    elif source == "greyscale":
        original, suffix = greyscale_png(tmp_path).read_bytes(), ".png"
    elif source == "pgm":
        original = (SAMPLE / "ros" / "turtlebot3_world" / "map.pgm").read_bytes()
        suffix = ".pgm"
    else:
        original, suffix = Path(source).read_bytes(), Path(source).suffix
    target = tmp_path / f"fuzz{suffix}"
    for _ in range(CASES):
        target.write_bytes(mutated(original, rng))
        load_or_refuse(target)


def test_ros_yaml_refuses_or_reads_mutated_files(tmp_path: Path) -> None:
    rng = np.random.default_rng([SEED, 11])
    folder = SAMPLE / "ros" / "turtlebot3_world"
    yaml, image = (folder / "map.yaml").read_bytes(), (folder / "map.pgm").read_bytes()
    shutil.copy(folder / "map.pgm", tmp_path / "map.pgm")
    target = tmp_path / "map.yaml"
    for case in range(CASES):
        target.write_bytes(mutated(yaml, rng))
        if case % 4 == 0:
            (tmp_path / "map.pgm").write_bytes(mutated(image, rng))
        load_or_refuse(target)


def test_scenario_files_refuse_or_read_mutated_files(tmp_path: Path) -> None:
    rng = np.random.default_rng([SEED, 12])
    original = (SAMPLE / "movingai" / "dao" / "arena.map.scen").read_bytes()[:4000]
    target = tmp_path / "fuzz.scen"
    for _ in range(CASES):
        target.write_bytes(mutated(original, rng))
        try:
            scenarios = read_movingai_scen(target)
        except caplan.CaplanError:
            continue
        for scenario in scenarios:
            assert 0 <= scenario.start[0] < scenario.width
            assert 0 <= scenario.goal[1] < scenario.height
            assert scenario.optimal_length >= 0


#: Values the planner's arguments are drawn from: good ones, and every kind of bad one.
NUMBERS = [0, 1, 2, -1, 3, 2**63, -(2**64), 10**30, 0.5, 1.5, float("nan"), float("inf"), True]
ODD = [None, "1", "x", [], [1], [1, 2, 3], (1, "a"), {"a": 1}, b"ab", np.int64(2), np.array([1, 2])]


def arbitrary(rng: np.random.Generator, good: list[object]) -> object:
    pools = [good, NUMBERS, ODD]
    pool = pools[int(rng.choice(3, p=[0.6, 0.25, 0.15]))]
    return pool[int(rng.integers(len(pool)))]


def test_the_planner_refuses_or_plans_arbitrary_arguments() -> None:
    rng = np.random.default_rng([SEED, 13])
    grid = np.zeros((9, 12), np.uint8)
    grid[3:6, 4:7] = 2
    grid[0, :] = 1
    points = [(0, 8), (11, 8), (5, 4), (1, 1), (-1, 2), (12, 0)]
    for _ in range(CASES * 4):
        arguments = {
            "variant": arbitrary(rng, ["PATHP", "d", "ds", "PATHP+D+S"]),
            "inflate": arbitrary(rng, [0, 1, 2]),
            "kl": arbitrary(rng, [None, 1.0, 0.5, 2.0]),
            "kd": arbitrary(rng, [None, 1.5, 2**0.5, 0.75]),
            "corner_cutting": arbitrary(rng, [True, False]),
            "diffusion": arbitrary(rng, ["exact", "stop-at-start", "literal"]),
        }
        start, goal = arbitrary(rng, points), arbitrary(rng, points)
        chosen = {key: value for key, value in arguments.items() if rng.random() < 0.7}
        try:
            result = caplan.plan(grid, start, goal, **chosen)
        except (caplan.CaplanError, TypeError):
            continue
        if result.route is not None:
            assert result.route[0].tolist() == list(result.start)
            assert result.route[-1].tolist() == list(result.goal)
