"""The command line: ``triclast <command> ...``.

It parses and validates, then calls the same API a notebook calls.  A
user's mistake (bad option, bad file) prints one line ``triclast: error:
...`` and exits with status 2; no traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import NoReturn

from triclast.errors import TriclastError, output_error
from triclast.interrupts import Interrupts

__all__ = ["main"]

#: subcommand modules under triclast.commands, in the order of ``--help``
COMMANDS = ("init", "paper", "golden", "check", "view", "export", "bench", "ensemble", "calibrate", "study")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.exit(2, f"triclast: error: {message}\n")


def build_parser(only: str | None = None) -> tuple[argparse.ArgumentParser, dict[str, ModuleType]]:
    """The parser of every command, or of the command *only* alone (what a run of it needs).

    Each command's module is imported to build its parser; a run imports
    only its own, so ``triclast init`` does not load what ``triclast check``
    or ``triclast ensemble`` need.
    """
    from triclast.contract import CONTRACT_VERSION, VERSION

    p = _Parser(prog="triclast", description="Exact statistical fracture model of a granular aggregate with explicit voids.")
    p.add_argument("--version", action="version", version=f"triclast {VERSION} (model contract {CONTRACT_VERSION})")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    mods: dict[str, ModuleType] = {}
    for name in COMMANDS if only is None else (only,):
        mod = importlib.import_module(f"triclast.commands.{name}")
        mod.add_parser(sub)
        mods[name] = mod
    return p, mods


def main(argv: Sequence[str] | None = None) -> int:
    words = list(sys.argv[1:] if argv is None else argv)
    # "triclast init ...": build that command's parser only (help and errors that list the
    # commands, "triclast --help" or an unknown name, still build them all)
    parser, mods = build_parser(words[0] if words and words[0] in COMMANDS else None)
    args = parser.parse_args(argv)
    args.argv = list(sys.argv[1:] if argv is None else argv)  # what run.json records
    try:
        # SIGTERM (a scheduler's, or timeout's) stops a command as Ctrl-C does, so its
        # output folder says "interrupted" rather than "running" forever
        with Interrupts():
            return mods[args.command].run(args) or 0
    except TriclastError as exc:
        print(f"triclast: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # the reader of stdout stopped (``triclast golden --list | head``): not an error of the command's; the
        # interpreter's last flush must not fail again, so stdout goes to devnull, and the status is a shell's for SIGPIPE
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
        return 141
    except OSError as exc:
        # every writer turns its OSErrors into OutputError; this is the net under a reader or library that does not
        print(f"triclast: error: {output_error(exc, doing='use')}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        return _interrupted(exc)
    except Exception as exc:
        # Ctrl-C or SIGTERM that lands while a library converts a ctypes call's arguments (rtree) comes back as a
        # ctypes.ArgumentError naming the KeyboardInterrupt: it is the interruption, not a failure
        if type(exc).__name__ == "ArgumentError" and "KeyboardInterrupt" in str(exc):
            return _interrupted(exc)
        raise


def _interrupted(exc: BaseException) -> int:
    folder = getattr(exc, "triclast_folder", None)
    where = f"; {folder} is marked 'interrupted' in its run.json" if folder else "; nothing was left half-written"
    print(f"triclast: interrupted{where}", file=sys.stderr)
    return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
