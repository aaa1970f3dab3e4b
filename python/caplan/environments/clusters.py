"""The obstacle clusters the environments are drawn with, as stamps of ``#``
(obstacle) and ``.`` (free), 10 × 10 cells each.

Each cluster is a group of separate small obstacles (1 to 6 cells a side, no two
touching, not even at a corner), each within 1 or 2 cells of a neighbour: one
enlargement step (docs/model.md §2) closes those gaps, so the group becomes one
obstacle region with notches along its outline, and ECR (§3) shades the notches, as
the paper's Fig. 2 and Fig. 4 show for three obstacles ("the original three
independent obstacles results in a compact region"). The solid shapes are the
"larger concave shapes": one obstacle each, whose bay ECR fills.
"""

from __future__ import annotations

import numpy as np

from caplan.environments.canvas import parse_stamp

#: Groups of separate small obstacles, closed by enlargement into one notched region.
CLUSTER_DRAWINGS: dict[str, str] = {
    "A": """
##.###..##
##.###..##
..........
###.#.####
###.#.####
....#.....
.##...###.
.##.#.###.
....#.....
.##...###.
""",
    "B": """
###..#####
###..#####
###.......
....##.##.
.##.##.##.
.##.......
....####..
###.####..
###.......
###..###..
""",
    "C": """
..###..###
..###..###
..........
##..##..##
##..##..##
..........
.###..###.
.###..###.
..........
##..##..##
""",
    "D": """
####..####
####..####
..........
##.####.##
##.####.##
##......##
...#..#...
##.#..#.##
##......##
...####...
""",
    "E": """
##..######
##..######
##........
....##.###
###.##.###
###.......
....#..##.
.##.#..##.
.##.#.....
......####
""",
    "F": """
.####.###.
.####.###.
..........
###.##..##
###.##..##
###.......
....###.##
.##.###.##
.##.......
.##..####.
""",
}

#: Single obstacles with a bay: an L, a U and a T.
SOLID_DRAWINGS: dict[str, str] = {
    "L": """
##########
##########
##########
###.......
###.......
###.......
###.......
###.......
###.......
###.......
""",
    "U": """
##########
##########
##########
###....###
###....###
###....###
###....###
###....###
###....###
###....###
""",
    "T": """
##########
##########
##########
....##....
....##....
....##....
....##....
....##....
....##....
....##....
""",
}

#: The cluster of the paper's Fig. 2 and Fig. 4: two upright bars and a bar below
#: between them, 1 cell apart diagonally; enlargement joins them and ECR fills the
#: space between in 7 steps, as in Fig. 4(d).
FIGURE_4 = parse_stamp(
    """
##......##
##......##
##......##
##......##
..........
...####...
...####...
"""
)

CLUSTERS: dict[str, np.ndarray] = {name: parse_stamp(d) for name, d in CLUSTER_DRAWINGS.items()}
SOLIDS: dict[str, np.ndarray] = {name: parse_stamp(d) for name, d in SOLID_DRAWINGS.items()}
