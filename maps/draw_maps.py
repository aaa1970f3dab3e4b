"""Draw the bundled palette maps: ``python maps/draw_maps.py`` rewrites the PNGs here
from the descriptions in ``caplan.environments``.

Palette (the paper's colours): white free, green wall, black obstacle, yellow start,
blue goal; E3's cell size goes into the PNG's ``cell_size`` text chunk.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, PngImagePlugin

from caplan.environments import CELL_SIZES, DRAWINGS
from caplan.io import PALETTE

HERE = Path(__file__).resolve().parent
CODES = {"free": 0, "wall": 1, "obstacle": 2, "start": 5, "goal": 6}


def save(cells: np.ndarray, path: Path, cell_size: float | None = None) -> None:
    """Write ``cells`` as a palette PNG, with the cell size in metres, if any."""
    pixels = np.zeros((*cells.shape, 3), np.uint8)
    for name, code in CODES.items():
        pixels[cells == code] = PALETTE[name]
    info = PngImagePlugin.PngInfo()
    if cell_size is not None:
        info.add_text("cell_size", f"{cell_size}")
    Image.fromarray(pixels, "RGB").save(path, pnginfo=info)


if __name__ == "__main__":
    for name, draw in DRAWINGS.items():
        save(draw(), HERE / f"{name}.png", CELL_SIZES.get(name))
        print(f"wrote maps/{name}.png")
