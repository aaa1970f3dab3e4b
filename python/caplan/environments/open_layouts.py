"""The quick demo and the earlier layouts of E1 and E2, kept as ``E1-open`` and
``E2-open``: a few large solid shapes (bars, L, U, T) beside open lanes, which routes
mostly pass without touching. The reproduction report sets them beside the redrawn E1
and E2 to show how much the shading effect depends on the map.

Each function returns a uint8 ``[y, x]`` drawing with docs/model.md §1 codes (0 free,
1 wall, 2 obstacle) and 5 start, 6 goal. Boxes are ``(x0, y0, x1, y1)``, inclusive.
"""

from __future__ import annotations

import numpy as np

from caplan.codes import FREE, GOAL, OBSTACLE, START, WALL
from caplan.environments.canvas import blank, fill


def demo() -> np.ndarray:
    """40 × 30: two rooms joined by a door, an L of obstacles and a U-shaped cluster."""
    cells = blank(40, 30)
    fill(cells, WALL, (20, 0, 20, 11), (20, 17, 20, 29))  # dividing wall, door at y 12..16
    fill(cells, OBSTACLE, (6, 6, 7, 18), (6, 17, 14, 18))  # L-shape, opening north-east
    fill(cells, OBSTACLE, (27, 8, 28, 20), (35, 8, 36, 20), (27, 19, 36, 20))  # U, open north
    cells[24, 3] = START
    cells[4, 37] = GOAL
    return cells


def environment_e1_open() -> np.ndarray:
    """E1-open (the earlier E1), 100 × 100: five long rooms stacked, joined by 5-cell
    doors at alternating ends, so the route from the start (top left) to the goal
    (bottom right) crosses every room; each room holds obstacles the route weaves
    around, among them concave shapes (an L, a U opening towards the route, three
    obstacles forming a pocket)."""
    cells = blank(100, 100)
    # Horizontal walls between the rooms, doors at alternating ends.
    fill(cells, WALL, (0, 20, 89, 20), (95, 20, 99, 20))
    fill(cells, WALL, (0, 40, 4, 40), (10, 40, 99, 40))
    fill(cells, WALL, (0, 60, 89, 60), (95, 60, 99, 60))
    fill(cells, WALL, (0, 80, 4, 80), (10, 80, 99, 80))
    # Room 3 is split in two by a wall with a door.
    fill(cells, WALL, (50, 41, 50, 44), (50, 50, 50, 59))
    # Room 1: bars hanging from the top and standing on the bottom, and an L.
    fill(cells, OBSTACLE, (18, 1, 20, 12), (36, 8, 38, 19), (54, 1, 56, 12))
    fill(cells, OBSTACLE, (70, 6, 72, 15), (72, 13, 80, 15))
    # Room 2: three obstacles whose gaps form one concave pocket (as the paper's Fig. 4),
    # a U opening east and a row of blocks.
    fill(cells, OBSTACLE, (60, 25, 62, 33), (63, 31, 68, 33), (68, 24, 70, 29))
    fill(cells, OBSTACLE, (30, 24, 40, 25), (30, 26, 31, 35), (30, 34, 40, 35))
    fill(cells, OBSTACLE, (14, 26, 17, 29), (20, 31, 23, 34))
    # Room 3: an L on each side of the split and a T.
    fill(cells, OBSTACLE, (15, 44, 17, 55), (17, 53, 27, 55))
    fill(cells, OBSTACLE, (62, 43, 80, 45), (70, 46, 72, 54))
    # Room 4: a U opening west, a cluster of three bars.
    fill(cells, OBSTACLE, (60, 64, 72, 65), (71, 66, 72, 75), (60, 74, 72, 75))
    fill(cells, OBSTACLE, (25, 64, 27, 72), (30, 69, 32, 77), (35, 64, 37, 72))
    # Room 5: scattered blocks and an L near the goal.
    fill(cells, OBSTACLE, (20, 84, 24, 88), (40, 90, 44, 95), (58, 83, 61, 87))
    fill(cells, OBSTACLE, (75, 86, 77, 97), (77, 86, 85, 88))
    cells[5, 3] = START
    cells[94, 95] = GOAL
    return cells


def environment_e2_open() -> np.ndarray:
    """E2-open (the earlier E2), 100 × 100: a 3 × 3 grid of rooms whose 5-cell doors
    make a serpentine from the top-left room (start) to the bottom-right room (goal),
    with obstacle shapes in every room."""
    cells = blank(100, 100)
    fill(cells, WALL, (33, 0, 33, 99), (66, 0, 66, 99), (0, 33, 99, 33), (0, 66, 99, 66))
    doors = [
        (33, 10, 33, 14),  # top-left -> top-middle
        (66, 20, 66, 24),  # top-middle -> top-right
        (80, 33, 84, 33),  # top-right -> middle-right
        (66, 45, 66, 49),  # middle-right -> centre
        (33, 55, 33, 59),  # centre -> middle-left
        (10, 66, 14, 66),  # middle-left -> bottom-left
        (33, 80, 33, 84),  # bottom-left -> bottom-middle
        (66, 75, 66, 79),  # bottom-middle -> bottom-right
    ]
    fill(cells, FREE, *doors)
    fill(cells, OBSTACLE, (10, 18, 24, 20), (22, 8, 24, 17))  # L
    fill(cells, OBSTACLE, (42, 6, 44, 14), (45, 12, 52, 14), (54, 6, 56, 12))  # pocket of three
    fill(cells, OBSTACLE, (75, 8, 90, 9), (75, 10, 76, 22), (75, 21, 90, 22))  # U opening east
    fill(cells, OBSTACLE, (76, 42, 78, 56), (84, 48, 92, 50))
    fill(cells, OBSTACLE, (42, 40, 56, 42), (42, 43, 44, 52), (54, 43, 56, 52))  # U opening south
    fill(cells, OBSTACLE, (8, 40, 12, 44), (20, 46, 24, 50), (8, 52, 12, 56))
    fill(cells, OBSTACLE, (18, 72, 20, 90), (21, 88, 28, 90))  # L
    fill(cells, OBSTACLE, (42, 72, 46, 76), (50, 84, 58, 86), (56, 76, 58, 83))
    fill(cells, OBSTACLE, (74, 84, 80, 86), (74, 87, 76, 92), (84, 70, 86, 80))
    cells[4, 4] = START
    cells[95, 95] = GOAL
    return cells
