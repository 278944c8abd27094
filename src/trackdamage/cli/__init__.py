"""The ``trackdamage`` command: a thin shell over the library.

Each sub-command lives in its own module of this package and registers itself on :data:`app`. Errors that are the
user's (:class:`trackdamage.errors.TrackdamageError`) become one line on stderr and exit code 2.
"""

from __future__ import annotations

import sys

import typer

from typer.exceptions import TyperException

from ..errors import TrackdamageError

app = typer.Typer(
    name="trackdamage",
    help="How much faster does this vehicle, with this defect, at this speed, wear out my track?",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _register() -> None:
    import importlib
    import pkgutil

    for mod in pkgutil.iter_modules(__path__):
        if mod.name.startswith("cmd_"):
            importlib.import_module(f"{__name__}.{mod.name}")


def error_exit(message: str, code: int = 2) -> None:
    """Print ``error: message`` on stderr and exit with ``code`` (no traceback).

    Parameters
    ----------
    message : str
        One-line error message.
    code : int, optional
        Exit code.
    """
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


@app.callback()
def _root() -> None:
    """How much faster does this vehicle, with this defect, at this speed, wear out my track?"""


def main() -> None:
    """Entry point of the ``trackdamage`` console script.

    User errors, whether ours (:class:`TrackdamageError`) or the argument parser's (a missing option, a value that is
    not a number), become one ``error:`` line on stderr and a non-zero exit code.
    """
    _register()
    try:
        rc = app(standalone_mode=False)
    except TrackdamageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        sys.exit(130)
    except TyperException as exc:
        if type(exc).__name__ == "NoArgsIsHelpError":  # bare `trackdamage`: show the help, as usual
            print(exc.format_message(), file=sys.stderr)
            sys.exit(2)
        if hasattr(exc, "format_message"):
            message = " ".join(exc.format_message().split())
            ctx = getattr(exc, "ctx", None)
            hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
            print(f"error: {message}{hint}", file=sys.stderr)
            sys.exit(getattr(exc, "exit_code", 2) or 2)
        print("error: aborted", file=sys.stderr)  # typer.Abort
        sys.exit(1)
    sys.exit(rc if isinstance(rc, int) else 0)
