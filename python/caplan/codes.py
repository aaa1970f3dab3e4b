"""The cell codes of maps and lattices.

A map grid holds the first three (docs/model.md §1); the planner's lattice adds the states its
phases make. Grids are ``uint8`` arrays indexed ``[y, x]``.
"""

FREE = 0
"""Free floor: a cell the robot may occupy."""

WALL = 1
"""A wall of the environment: enlarged by WE, never a reason to shade."""

OBSTACLE = 2
"""An internal obstacle: enlarged by OE; ECR shades the concave regions of its clusters."""

VIRTUAL_WALL = 3
"""A free cell blocked by the enlargement of a wall (rule WE)."""

VIRTUAL_OBSTACLE = 4
"""A free cell blocked by the enlargement of an obstacle (rule OE)."""

START = 5
"""The robot's cell."""

GOAL = 6
"""The goal's cell, where the goal distance is 0."""

SHADED = 7
"""A free cell in a concave region of an obstacle cluster, shaded by ECR: routes avoid it."""
