"""``caplan reproduce`` on a reduced setting: the report's structure and its pictures."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

import caplan
from caplan.cli import main
from caplan.environments import DRAWINGS, environment
from caplan.reproduce import PAPER_LONG_ROUTES, reproduce

MAPS = Path(__file__).resolve().parents[2] / "maps"


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    return reproduce(tmp_path_factory.mktemp("reproduction"), pairs=4, seed=2)


def test_report_has_every_section(reproduction):
    report = (reproduction.out / "report.md").read_text()
    for heading in (
        "## 1. The long route of each environment",
        "## 2. Random pairs",
        "## 3. Exact against literal diffusion",
        "## 4. Against an optimal A*",
    ):
        assert heading in report
    for name in ("E1", "E2", "E3"):
        for variant in caplan.VARIANTS:
            assert re.search(
                rf"^\| {name} \| {re.escape(variant)} \| [0-9.]+ \| [0-9]+ \|", report, re.M
            )
    # The paper's numbers are quoted beside caplan's.
    assert "| E1 | PATHP | " in report and "| 738 | 158 |" in report
    assert "-4.3%" in report and "-25.7%" in report
    assert "| E1 | A* |" in report
    assert "Where caplan agrees with the paper and where it does not" in report


def test_report_numbers_come_from_the_run(reproduction):
    report = (reproduction.out / "report.md").read_text()
    row = reproduction.long_routes["E1"]["PATHP+D"]
    assert f"| E1 | PATHP+D | {row['distance']:g} | {row['rotations']} |" in report
    assert len(reproduction.comparisons["E1"].runs) == 4
    assert PAPER_LONG_ROUTES["E3"]["PATHP+D+S"] == (225, 38)


def test_every_figure_is_a_valid_image(reproduction):
    report = (reproduction.out / "report.md").read_text()
    linked = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", report)
    assert len(linked) >= 8
    for name in linked:
        with Image.open(reproduction.out / name) as picture:
            picture.verify()
    for key in ("E1 all", "E2 all", "E3 all", "E1 detail", "E1 runs", "totals"):
        assert key in reproduction.figures


def test_command_refuses_to_overwrite_and_prints_tables(tmp_path):
    runner = CliRunner()
    result = runner.invoke(main, ["reproduce", "--out", str(tmp_path), "--pairs", "3"])
    assert result.exit_code == 0, result.output
    assert "long routes" in result.stdout and "E2: totals" in result.stdout
    again = runner.invoke(main, ["reproduce", "--out", str(tmp_path), "--pairs", "3"])
    assert again.exit_code == 2
    assert "--overwrite" in again.output


@pytest.mark.parametrize("name", list(DRAWINGS))
def test_bundled_pngs_match_the_environments(name):
    data = caplan.load_map(MAPS / f"{name}.png")
    env = environment(name)
    np.testing.assert_array_equal(data.grid, env.grid)
    assert (data.start, data.goal, data.cell_size) == (env.start, env.goal, env.cell_size)


def test_e3_lengths_come_out_in_metres():
    env = environment("E3")
    result = caplan.plan(env.grid, env.start, env.goal, cell_size=env.cell_size)
    cells = result.metrics.lateral + result.metrics.diagonal * 2**0.5
    assert result.metrics.length == pytest.approx(cells * 0.07)
