"""Shared fixtures: the external test data kept beside the repository."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

# Property tests are reproducible: the same examples on every run and machine.
settings.register_profile(
    "caplan",
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=150,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("caplan")

#: External test data (Moving AI benchmarks, ROS maps): a ``shared/data``
#: folder next to the repository root, described by its ``SOURCES.md``.
SHARED_DATA = Path(__file__).resolve().parents[2].parent / "shared" / "data"


def _missing_reason(folder: Path) -> str:
    return f"external test data not found (expected the folder {folder})"


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The external test data folder; skips the test when it is absent."""
    if not SHARED_DATA.is_dir():
        pytest.skip(_missing_reason(SHARED_DATA))
    return SHARED_DATA


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    """Parametrize ``movingai_map`` over every Moving AI map found.

    The value is the map's path relative to ``shared_data / "movingai"``
    (for example ``"dao/arena.map"``), so a test joins it to the
    ``shared_data`` fixture.
    """
    if "movingai_map" not in metafunc.fixturenames:
        return
    folder = SHARED_DATA / "movingai"
    maps = sorted(path.relative_to(folder).as_posix() for path in folder.glob("*/*.map"))
    if maps:
        metafunc.parametrize("movingai_map", maps)
    else:
        skip = pytest.mark.skip(reason=_missing_reason(folder))
        metafunc.parametrize("movingai_map", [pytest.param(None, marks=skip)], ids=["no-data"])
