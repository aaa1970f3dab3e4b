"""The ``caplan`` command: one module per command group over the shared options of
:mod:`caplan.cli.common`, registered here.

Exit codes: 0 success, 1 no route (``plan``) or a run that missed (``simulate``), 2 bad
input, 130 after Ctrl-C (the core stops within a fraction of a second), 141 when stdout
was closed (``caplan plan ... | head``). Every error is one line on stderr; an error
that is not the input's is a bug, reported as one (exit 1; the traceback with
``CAPLAN_DEBUG=1``).
"""

from __future__ import annotations

import os
import sys
import traceback
from collections.abc import Sequence
from typing import Any

import click

import caplan
from caplan.cli import bench, compare, navigation, plan, render, reproduce

#: Exit code of an internal error (a bug): the one-line message asks for a report.
INTERNAL_ERROR = 1
#: Exit code after Ctrl-C (128 + SIGINT), as shells give.
INTERRUPTED = 130
#: Exit code when stdout was closed (128 + SIGPIPE), as shell tools give.
BROKEN_PIPE = 141


class _Interrupted(Exception):
    """Ctrl-C, carried past click (which would turn it into an ``Abort``)."""


class _ClosedPipe(Exception):
    """A closed stdout, carried past click (which would exit 1 itself)."""


class CaplanGroup(click.Group):
    """The command group: click's own errors become one line, and a bug says so."""

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:
            raise _Interrupted from None
        except BrokenPipeError:
            raise _ClosedPipe from None

    def main(
        self,
        args: Sequence[str] | None = None,
        prog_name: str | None = None,
        complete_var: str | None = None,
        standalone_mode: bool = True,
        **extra: Any,
    ) -> Any:
        try:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except click.exceptions.Exit as done:
            sys.exit(done.exit_code)
        except click.ClickException as error:
            if isinstance(error, click.UsageError):
                click.echo(f"caplan: error: {error.format_message()}", err=True)
            else:
                error.show()
            sys.exit(error.exit_code)
        except SystemExit:
            raise
        except (_Interrupted, KeyboardInterrupt, click.exceptions.Abort):
            click.echo("caplan: interrupted", err=True)
            sys.exit(INTERRUPTED)
        except (_ClosedPipe, BrokenPipeError):
            # The reader went away: end quietly, as shell tools do, without a second
            # error when Python flushes stdout at exit.
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            sys.exit(BROKEN_PIPE)
        except Exception as error:
            if os.environ.get("CAPLAN_DEBUG") == "1":
                traceback.print_exc()
            message = str(error).splitlines()[0] if str(error) else ""
            click.echo(
                f"caplan: internal error: {type(error).__name__}: {message} (please report it; "
                "CAPLAN_DEBUG=1 shows the traceback)",
                err=True,
            )
            sys.exit(INTERNAL_ERROR)


@click.group(cls=CaplanGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(caplan.__version__, prog_name="caplan")
def main() -> None:
    """Path planning for mobile robots with cellular automata.

    The planner of Nametala, Martins and Oliveira: PATHP, PATHP+D and PATHP+D+S.
    Points are X,Y: X the column, Y the row, origin at the top-left cell of the map.
    """


for command in (
    plan.plan,
    plan.variants,
    compare.compare_command,
    render.render_command,
    reproduce.reproduce_command,
    navigation.simulate,
    navigation.export_webots,
    bench.bench,
):
    main.add_command(command)

if __name__ == "__main__":  # pragma: no cover
    main()
