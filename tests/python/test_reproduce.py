"""``caplan reproduce`` on a reduced setting: the report's structure, its numbers, its
pictures and JSON, the folder written whole; and, marked slow, the full run."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

import caplan
from caplan.cli import main
from caplan.environments import DRAWINGS, environment
from caplan.reproduce import output_names, reproduce
from caplan.reproduce.checks import paper_lines, targets, verdict
from caplan.reproduce.paper import LONG_ROUTES, SHADING_EXTRA

REPOSITORY = Path(__file__).resolve().parents[2]
MAPS = REPOSITORY / "maps"
REAL = [
    REPOSITORY / "tests" / "data" / "ros" / "turtlebot3_world" / "map.yaml",
    REPOSITORY / "tests" / "data" / "movingai" / "dao" / "den312d.map",
]
LINKED = re.compile(r"\]\(([^)]+\.png)\)")


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    return reproduce(out, pairs=6, seed=2, maps=1, real=REAL)


def test_report_has_every_section(reproduction):
    report = (reproduction.out / "report.md").read_text()
    for heading in (
        "## 1. The paper's numbers, line by line",
        "## 2. The targets for the bundled maps",
        "## 3. The long routes (Fig. 7, 8, 9, 13)",
        "## 4. Random pairs (Fig. 10, 11) and the shading (§IV)",
        "## 5. Why: the maps decide the shading's effect",
        "### 5.2 The cluster density",
        "### 5.3 The route's length",
        "### 5.4 Real maps",
        "## 6. Still open: the PATHP → PATHP+D drop of rotations",
        "## 7. The e-puck on E3 (Fig. 14)",
        "## 8. Exact against literal diffusion, and an optimal A*",
    ):
        assert heading in report
    for name in ("E1", "E2", "E3", "E1-open", "E2-open"):
        for variant in caplan.VARIANTS:
            assert re.search(
                rf"^\| {name} \| {re.escape(variant)} \| [0-9.]+ \| [0-9]+ \|", report, re.M
            )
    # The paper's numbers are quoted beside caplan's, each with its figure.
    assert "| 738 / 158 |" in report and "Fig. 8(b)" in report and "Fig. 13(a)" in report
    assert "-4.3%" in report and "-25.7%" in report and "15'05.0\"" in report
    assert "73 of 100 runs" in report and "10.4%" in report
    assert "turtlebot3_world" in report and "den312d" in report


def test_every_paper_number_has_a_line_with_a_verdict(reproduction):
    lines = paper_lines(reproduction)
    claims = " ".join(line["claim"] for line in lines)
    for name in ("E1", "E2", "E3"):
        assert f"{name}, long route" in claims
    assert claims.count("random pairs") == 4 and claims.count("extra reduction") == 4
    assert "travel time" in claims
    assert {line["verdict"] for line in lines} <= {"agrees", "direction only", "differs"}
    # Both readings of the extra reduction come from the run's totals.
    totals = reproduction.pair_summaries["E1"]["totals"]
    plain, shaded, base = (totals[v]["rotations"] for v in ("PATHP+D", "PATHP+D+S", "PATHP"))
    extra = reproduction.pair_summaries["E1"]["shading"]
    assert extra["extra_of_pathp_d_percent"] == pytest.approx(100 * (plain - shaded) / plain)
    assert extra["extra_points_of_pathp"] == pytest.approx(100 * (plain - shaded) / base)
    assert SHADING_EXTRA == {"E1": 10.4, "E2": 8.4}


def test_verdicts_follow_one_rule():
    assert verdict(-4.3, -5.1) == "agrees"
    assert verdict(-8.9, -15.6) == "direction only"
    assert verdict(-23.2, 3.0) == "differs"
    assert verdict(0, 0) == "agrees" and verdict(0, 1) == "differs"
    assert verdict(2, 0, signed=False) == "agrees" and verdict(73, 20, signed=False) == "differs"


def test_report_numbers_come_from_the_run(reproduction):
    report = (reproduction.out / "report.md").read_text()
    row = reproduction.long_routes["E1"]["PATHP+D"]
    assert f"| E1 | PATHP+D | {row['distance']:g} | {row['rotations']} |" in report
    assert len(reproduction.comparisons["E1"].runs) == 6
    assert LONG_ROUTES["E3"]["PATHP+D+S"] == (225, 38)
    assert len(reproduction.families["clusters"]["maps"]) == 1
    assert [row["density"] for row in reproduction.sweep] == [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
    assert sum(third["runs"] for third in reproduction.lengths) == 12
    low, high = reproduction.long_routes["E1"]["PATHP"]["tie_range"]
    assert low <= reproduction.long_routes["E1"]["PATHP"]["rotations"] <= high
    assert {row["map"] for row in targets(reproduction)} == {"E1", "E2"}
    nav = reproduction.navigation
    assert nav["PATHP+D+S"]["ideal_time"] < nav["PATHP"]["ideal_time"]


def test_every_picture_is_valid_and_referenced(reproduction):
    report = (reproduction.out / "report.md").read_text()
    linked = set(LINKED.findall(report))
    written = {path.name for path in reproduction.out.glob("*.png")}
    assert written == linked == set(reproduction.figures.values())
    assert written == {name for name in output_names() if name.endswith(".png")}
    for name in written:
        with Image.open(reproduction.out / name) as picture:
            picture.verify()


def test_report_json_holds_every_figure(reproduction):
    data = json.loads((reproduction.out / "report.json").read_text())
    assert data["settings"] == {"pairs": 6, "seed": 2, "maps": 1}
    assert data["paper"]["long_routes"]["E1"]["PATHP"] == [738, 158]
    assert len(data["lines"]) == len(paper_lines(reproduction))
    assert data["random_pairs"]["E1"]["shading"] == reproduction.pair_summaries["E1"]["shading"]
    for key in ("families", "density_sweep", "real_maps", "tie_rule", "navigation", "targets"):
        assert data[key]
    assert data["long_routes"]["E2"]["PATHP"]["tie_range"] == list(
        reproduction.long_routes["E2"]["PATHP"]["tie_range"]
    )


def test_command_writes_the_folder_whole_and_refuses_before_any_work(tmp_path):
    runner = CliRunner()
    out = tmp_path / "report"
    out.mkdir()
    (out / "mine.png").write_bytes(b"the user's own picture")
    arguments = ["reproduce", "--out", str(out), "--pairs", "3", "--maps", "1"]
    result = runner.invoke(main, [*arguments, "--real", str(REAL[1])])
    assert result.exit_code == 0, result.output
    assert "long routes" in result.stdout and "E2: totals" in result.stdout
    assert "the paper's numbers beside caplan's" in result.stdout
    assert (out / "mine.png").read_bytes() == b"the user's own picture"
    # One existing report file refuses the whole run, before any planning.
    (out / "report.md").unlink()
    (out / "E1_all.png").write_bytes(b"kept")
    again = runner.invoke(main, arguments)
    assert again.exit_code == 2 and "--overwrite" in again.output
    assert len(again.output.strip().splitlines()) == 1
    assert not (out / "report.md").exists() and (out / "E1_all.png").read_bytes() == b"kept"
    forced = runner.invoke(main, [*arguments, "--overwrite", "--real", str(REAL[0])])
    assert forced.exit_code == 0, forced.output
    assert (out / "report.md").exists() and (out / "E1_all.png").read_bytes() != b"kept"


def test_command_refuses_a_missing_real_map(tmp_path):
    result = CliRunner().invoke(
        main, ["reproduce", "--out", str(tmp_path / "r"), "--real", str(tmp_path / "no.map")]
    )
    assert result.exit_code == 2 and not (tmp_path / "r").exists()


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


@pytest.mark.slow
def test_the_full_reproduction_meets_every_target(tmp_path):
    full = reproduce(tmp_path, pairs=50, seed=0, maps=5, real=REAL)
    assert all(row["met"] for row in targets(full))
    verdicts = [line["verdict"] for line in paper_lines(full)]
    assert "differs" not in verdicts
    sweep = [row["spread"]["shading"]["lowered_percent"]["mean"] for row in full.sweep]
    assert sweep[0] == 0 and sweep[-1] >= 55 and sweep == sorted(sweep)
    spread = full.families["clusters"]["spread"]["shading"]["lowered_percent"]
    assert spread["mean"] >= 55
    assert full.families["open"]["spread"]["shading"]["lowered_percent"]["mean"] < 20
