"""Shared fixtures, and where the tests find real maps.

The full external test data (17 Moving AI maps with their scenarios, 5 ROS maps) is the
folder named by ``CAPLAN_TEST_DATA``, by default ``shared/data`` beside the repository
when it exists. A sample of it ships in ``tests/data`` (described by its
``SOURCES.md``) and stands in for each kind of map the full set lacks, so every test
but the slow full run has real maps in a fresh clone.
"""

from __future__ import annotations

import os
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

REPOSITORY = Path(__file__).resolve().parents[2]
#: The sample of the external test data kept in the repository.
SAMPLE_DATA = REPOSITORY / "tests" / "data"
#: The environment variable naming the full external test data folder.
DATA_VARIABLE = "CAPLAN_TEST_DATA"


def _full_data() -> Path | None:
    named = os.environ.get(DATA_VARIABLE)
    if named:
        return Path(named).resolve()
    default = REPOSITORY.parent / "shared" / "data"
    return default if default.is_dir() else None


#: The full external test data, or None when there is none.
FULL_DATA = _full_data()


def pytest_configure(config: pytest.Config) -> None:
    if FULL_DATA is not None and not FULL_DATA.is_dir():
        raise pytest.UsageError(f"{DATA_VARIABLE}={FULL_DATA} is not a folder")


def data_folder(kind: str) -> Path:
    """The folder of one kind of real map (``movingai``, ``ros``): the full set's, else
    the sample's."""
    if FULL_DATA is not None and (FULL_DATA / kind).is_dir():
        return FULL_DATA / kind
    return SAMPLE_DATA / kind


@pytest.fixture(scope="session")
def sample_data() -> Path:
    """The sample of the external test data that ships in ``tests/data``."""
    return SAMPLE_DATA


@pytest.fixture(scope="session")
def full_data() -> Path | None:
    """The full external test data folder, or None when there is none."""
    return FULL_DATA


def _no_full_data() -> str:
    return (
        f"the full external test data is not found: set {DATA_VARIABLE} to its folder "
        "(by default shared/data beside the repository; see tests/data/SOURCES.md)"
    )


def _found(folder: Path, pattern: str) -> list[Path]:
    paths = sorted(folder.glob(pattern))
    if not paths:
        raise pytest.UsageError(f"no {pattern} files in the test data folder {folder}")
    return paths


def _parametrize(metafunc: pytest.Metafunc, name: str, paths: list[Path]) -> None:
    ids = [f"{path.parent.name}/{path.name}" for path in paths]
    metafunc.parametrize(name, paths, ids=ids)


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    """Parametrize over the real maps found.

    ``movingai_map`` runs over every Moving AI ``.map`` (full set, else sample),
    ``ros_map`` over every ROS map ``.yaml`` (likewise), and ``full_movingai_map``
    over the full set's Moving AI maps only: without the full set it is one test that
    skips, saying why.
    """
    names = metafunc.fixturenames
    if "movingai_map" in names:
        _parametrize(metafunc, "movingai_map", _found(data_folder("movingai"), "*/*.map"))
    if "ros_map" in names:
        _parametrize(metafunc, "ros_map", _found(data_folder("ros"), "*/*.yaml"))
    if "full_movingai_map" in names:
        if FULL_DATA is None or not (FULL_DATA / "movingai").is_dir():
            skip = pytest.mark.skip(reason=_no_full_data())
            metafunc.parametrize(
                "full_movingai_map", [pytest.param(None, marks=skip)], ids=["no-full-data"]
            )
        else:
            _parametrize(metafunc, "full_movingai_map", _found(FULL_DATA / "movingai", "*/*.map"))
