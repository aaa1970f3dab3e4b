"""The cap on a map's size, checked before a reader allocates or decodes anything."""

from __future__ import annotations

from caplan.errors import InvalidMapError

#: Default cap on the cells of a map (a 8192 x 8192 map).
DEFAULT_MAX_CELLS = 64 * 1024 * 1024

#: Bytes a text map may hold beyond one per cell: a header and trailing blank lines.
_TEXT_SLACK = 64 * 1024


def check_cells(source: str, width: int, height: int, max_cells: int) -> None:
    """Refuse an empty map or one of more than ``max_cells`` cells.

    Raises
    ------
    caplan.InvalidMapError
        One line naming the size and the limit.

    Examples
    --------
    >>> check_cells("big.png", 100, 100, 10_000)
    >>> try:
    ...     check_cells("big.png", 100, 101, 10_000)
    ... except InvalidMapError as error:
    ...     print(error)
    big.png: 100 x 101 = 10100 cells is over the limit of 10000 (--max-cells)
    """
    cells = width * height
    if cells == 0:
        raise InvalidMapError(f"{source}: the map is empty")
    if cells > max_cells:
        raise InvalidMapError(
            f"{source}: {width} x {height} = {cells} cells is over the limit "
            f"of {max_cells} (--max-cells)"
        )


def text_byte_limit(cells: int) -> int:
    """The most bytes a text map of ``cells`` cells takes.

    A cell is one byte, each row ends in at most two (CR LF) and a row holds at least
    one cell; the slack leaves room for a header and trailing blank lines.
    """
    return 3 * cells + _TEXT_SLACK


def check_text_bytes(source: str, size: int, max_cells: int) -> None:
    """Refuse a text file too large to hold a map of at most ``max_cells`` cells.

    Examples
    --------
    >>> check_text_bytes("room.txt", 1000, 100)
    >>> try:
    ...     check_text_bytes("room.txt", 10**9, 100)
    ... except InvalidMapError as error:
    ...     print(error)
    room.txt: 1000000000 bytes is more than a map of at most 100 cells takes (--max-cells)
    """
    if size > text_byte_limit(max_cells):
        raise InvalidMapError(
            f"{source}: {size} bytes is more than a map of at most {max_cells} cells "
            "takes (--max-cells)"
        )
