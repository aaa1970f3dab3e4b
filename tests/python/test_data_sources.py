"""The sample of external test data in ``tests/data``: every file is listed in its
``SOURCES.md`` with its size and sha256, and is a byte-for-byte copy of the full set's."""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

#: A table row of SOURCES.md: | file | bytes | `sha256` | ...
ROW = re.compile(r"^\| ((?:movingai|ros)/\S+) \| (\d+) \| `([0-9a-f]{64})` \|", re.MULTILINE)


def listed(sample_data: Path) -> dict[str, tuple[int, str]]:
    text = (sample_data / "SOURCES.md").read_text(encoding="utf-8")
    return {name: (int(size), digest) for name, size, digest in ROW.findall(text)}


def test_every_file_is_listed_with_its_size_and_hash(
    sample_data: Path, full_data: Path | None
) -> None:
    rows = listed(sample_data)
    files = {
        path.relative_to(sample_data).as_posix()
        for path in sample_data.rglob("*")
        if path.is_file() and path.name != "SOURCES.md"
    }
    assert files == set(rows)
    for name, (size, digest) in rows.items():
        content = (sample_data / name).read_bytes()
        assert len(content) == size, name
        assert hashlib.sha256(content).hexdigest() == digest, name
        if full_data is not None:  # the copies must not drift from the full set
            assert (full_data / name).read_bytes() == content, name


def test_the_sample_is_small_and_covers_each_kind(sample_data: Path) -> None:
    rows = listed(sample_data)
    assert sum(size for size, _ in rows.values()) < 512 * 1024
    names = set(rows)
    for map_name in (name for name in names if name.endswith(".map")):
        assert map_name + ".scen" in names
    assert any(name.startswith("movingai/street/") for name in names)  # CRLF files
    assert any(name.startswith("ros/") and name.endswith(".yaml") for name in names)
