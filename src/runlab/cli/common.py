"""Pieces every ``runlab`` command shares: the one-line-error parser, typed flags whose
defaults and units come from the config dataclasses, progress bars, and output."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable
from contextlib import contextmanager
from typing import Any, NoReturn

from runlab.parameters import default, field_meta


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit 2."""

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"runlab: error: {message} (see '{self.prog} --help')\n")
        raise SystemExit(2)


def finite(name: str) -> Callable[[str], float]:
    """Argument type: a finite float."""

    def conv(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"{name} must be finite, got {text!r}")
        return v

    return conv


def integer(name: str, lo: int = 1) -> Callable[[str], int]:
    """Argument type: an integer ``>= lo``."""

    def conv(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name}: expected an integer >= {lo}, "
                                             f"got {text!r}") from None  # fmt: skip
        if v < lo:
            raise argparse.ArgumentTypeError(f"{name}: expected an integer >= {lo}, got {text!r}")
        return v

    return conv


def _fmt(value: Any) -> str:
    if isinstance(value, tuple):
        return " ".join(f"{v:g}" for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def param_flag(parser: argparse.ArgumentParser, flag: str, cls: type, name: str, text: str,
               **kwargs: Any) -> None:  # fmt: skip
    """Add ``flag`` for field ``name`` of the config dataclass ``cls``: its type, default and
    unit come from the schema (:mod:`runlab.parameters`), so they are never copied."""
    meta = field_meta(cls, name)
    kind = meta["kind"]
    dflt = default(cls, name)
    unit = f" [{meta['unit']}]" if meta.get("unit") not in ("", "1", "-", None) else ""
    if kind == "int":
        lo = meta["lo"]
        kwargs.setdefault("type", integer(flag, int(lo) if lo > -math.inf else -(2**62)))
    elif kind == "tuple":
        kwargs.setdefault("type", finite(flag))
        kwargs.setdefault("nargs", meta["length"] or "+")
    elif kind == "choice":
        kwargs.setdefault("choices", list(meta["choices"]))
    else:
        kwargs.setdefault("type", finite(flag))
    parser.add_argument(flag, default=kwargs.pop("default", dflt),
                        help=f"{text}{unit} [default: {_fmt(dflt)}]", **kwargs)  # fmt: skip


@contextmanager
def progress(total: int, description: str, enabled: bool = True):
    """A rich progress bar on stderr when it is a terminal; yields an ``update(n)`` or None."""
    if not enabled or not sys.stderr.isatty():
        yield None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        transient=True,
    ) as bar:
        task = bar.add_task(description, total=total)
        yield lambda n: bar.update(task, completed=n)


def command(sub, name: str, text: str, func: Callable, description: str | None = None):
    """Add subcommand ``name`` (help ``text``) that runs ``func(args)``; returns its parser."""
    ap = sub.add_parser(name, help=text, description=description or text)
    ap.set_defaults(func=func)
    return ap


def group(sub, name: str, text: str):
    """Add a command group ``name``; returns the subparsers of its commands."""
    ap = sub.add_parser(name, help=text)
    return ap.add_subparsers(dest=f"{name}_command", metavar="SUBCOMMAND", parser_class=Parser)


def add_output_args(parser: argparse.ArgumentParser) -> None:
    """The ``--out`` folder and ``--json`` flag every run command has."""
    parser.add_argument("--out", default="results", help="output folder [default: results]")
    parser.add_argument("--json", action="store_true", help="print the summary to stdout")


def emit(summary: dict, paths: dict[str, str], as_json: bool) -> None:
    """Print the summary as JSON, or the written paths."""
    if as_json:
        print(json.dumps(summary, indent=2))
    else:
        for kind, path in paths.items():
            print(f"{kind}: {path}")


def one_line(err: Any) -> str:
    """An error message on one line."""
    return " ".join(str(err).split())
