"""The ``keepout`` command.

Every module in this package that defines ``register(subparsers)`` adds one subcommand;
the subcommand's parser sets ``func`` to a callable taking the parsed namespace and
returning an exit code. Heavy imports belong inside those callables so that
``keepout --help`` stays fast. A ``ValueError`` (bad input) or an ``OSError`` (a full disk,
a read-only folder) ends the command with one line naming the problem, not a traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import pkgutil
import sys
import warnings


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="keepout",
        description="Multiagent learning among robots with limitations (MuJoCo testbed).",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module_info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{__name__}.{module_info.name}")
        register = getattr(module, "register", None)
        if register is not None:
            register(subparsers)
    for sub in all_parsers(parser):
        sub.formatter_class = DefaultsHelpFormatter
        for action in sub._actions:  # argparse prints no help line at all for help=None
            if action.help is None and action.option_strings and not _no_default(action):
                action.help = "(default: %(default)s)"
    return parser


def all_parsers(parser: argparse.ArgumentParser):
    """``parser`` and every subcommand's parser below it."""
    yield parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in dict.fromkeys(action.choices.values()):
                yield from all_parsers(sub)


class DefaultsHelpFormatter(argparse.HelpFormatter):
    """``--help`` shows each option's default, unless its help already says it or there is
    none to show (a flag, an option that is off unless given)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if "default" in text or not action.option_strings or _no_default(action):
            return text
        return f"{text} (default: %(default)s)"


def _no_default(action: argparse.Action) -> bool:
    return action.default is None or action.default is False or action.default in (
        argparse.SUPPRESS, [])


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 2
    try:
        with notes_as_lines(args.command):
            return int(args.func(args) or 0)
    except ValueError as error:
        print(f"keepout {args.command}: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:  # disk full, no permission, a missing file, a file for a folder
        print(f"keepout {args.command}: error: {os_error_message(error)}", file=sys.stderr)
        return 1


@contextlib.contextmanager
def notes_as_lines(command: str):
    """keepout's notes (``PolicyNote``: a saved policy's task unchecked or allowed to differ)
    print as one line, ``keepout CMD: note: ...``, not as a warning with its source line."""
    with warnings.catch_warnings():
        original = warnings.showwarning

        def show(message, category, filename, lineno, file=None, line=None):
            if category.__name__ == "PolicyNote":
                print(f"keepout {command}: note: {message}", file=sys.stderr)
            else:
                original(message, category, filename, lineno, file, line)

        warnings.showwarning = show
        yield


def os_error_message(error: OSError) -> str:
    """One line: the path and the cause (``runs/x/config.json: No space left on device``)."""
    cause = error.strerror or str(error)
    if error.filename is None:
        return cause
    if error.filename2 is not None:
        return f"{error.filename} -> {error.filename2}: {cause}"
    return f"{error.filename}: {cause}"


if __name__ == "__main__":
    sys.exit(main())
