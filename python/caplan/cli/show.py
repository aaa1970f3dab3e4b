"""What the commands print: the consoles (data on stdout, diagnostics on stderr),
strict JSON, numbers as people read them, and warnings."""

from __future__ import annotations

import json
import math
from typing import Any

import click
import numpy as np
from rich.console import Console


class _Console(Console):
    """rich's console, without markup (what is printed is shown as it is: a map called
    ``route[final].png`` keeps its brackets), and leaving a closed pipe to the command
    group (rich would exit 1 itself)."""

    def __init__(self, **options: Any) -> None:
        super().__init__(highlight=False, markup=False, **options)

    def on_broken_pipe(self) -> None:
        raise BrokenPipeError


stdout = _Console()
stderr = _Console(stderr=True)


def finite(data: Any) -> Any:
    """``data`` with every infinite or NaN float replaced by ``None`` (JSON has no
    infinity), lists and dicts walked through; numpy scalars become Python numbers."""
    if isinstance(data, dict):
        return {key: finite(value) for key, value in data.items()}
    if isinstance(data, (list, tuple)):
        return [finite(value) for value in data]
    if isinstance(data, np.generic):
        data = data.item()
    if isinstance(data, float) and not math.isfinite(data):
        return None
    return data


def print_json(data: Any, indent: int | None = None) -> None:
    """``data`` as strict JSON on stdout (non-finite numbers as ``null``)."""
    click.echo(json.dumps(finite(data), indent=indent, allow_nan=False))


def say(message: str) -> None:
    """A diagnostic on stderr, on one line."""
    stderr.print(message, soft_wrap=True)


#: Shading over this share of the free cells draws a warning.
SHADED_WARNING = 0.10


def shading_warning(shaded: int, free: int, walls: str) -> str | None:
    """A warning when shading covers more than :data:`SHADED_WARNING` of the cells it
    could take (``free``, those free after the enlargement), with what to try: the
    ``--walls`` rules on a map without a wall class, drawing walls as walls on one with
    (``walls`` is the map's :attr:`~caplan.MapData.walls`)."""
    if free <= 0 or shaded / free <= SHADED_WARNING:
        return None
    share = f"shading covers {shaded / free:.0%} of the free cells"
    if walls == "map":
        return f"{share}; walls drawn as obstacles are shaded like obstacles (docs/model.md §11)"
    if walls == "none":
        return f"{share}; --walls auto tells the map's walls from its obstacles (docs/model.md §11)"
    return (
        f"{share} (walls: {walls}); --walls auto with --inflate 1 keeps it within "
        f"{SHADED_WARNING:.0%} (docs/model.md §11)"
    )


def warn(message: str) -> None:
    """A one-line warning on stderr."""
    stderr.print(f"caplan: warning: {message}", soft_wrap=True)


def quantity(value: float, unit: str = "", digits: int = 3) -> str:
    """A number as people read them: thousands separated, fixed-point with at most
    ``digits`` decimals and about six significant digits (none after the point from
    100,000 up; whole numbers have none), and its unit.

    Examples
    --------
    >>> quantity(3364730.0), quantity(3.86, "m"), quantity(486.5), quantity(0.0012345, "m")
    ('3,364,730', '3.86 m', '486.5', '0.00123 m')
    >>> quantity(3391.2421), quantity(189076.6), quantity(float("inf"), "m")
    ('3,391.24', '189,077', '∞ m')
    """
    if not math.isfinite(value):
        text = "∞" if value > 0 else "-∞" if value < 0 else "—"
    elif float(value).is_integer() and abs(value) < 1e15:
        text = f"{int(value):,}"
    elif abs(value) < 1e-4:
        text = f"{value:.{digits}g}"
    else:
        magnitude = abs(value)
        if magnitude >= 1:
            whole_digits = math.floor(math.log10(magnitude)) + 1
            decimals = max(0, min(digits, 6 - whole_digits))
        else:
            decimals = min(digits - 1 - math.floor(math.log10(magnitude)), 12)
        text = f"{value:,.{decimals}f}"
        if decimals:
            text = text.rstrip("0").rstrip(".")
    return f"{text} {unit}".rstrip()
