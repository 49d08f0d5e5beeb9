"""The `fixel` command line. Every sub-command has --help; errors are one line on stderr."""

import argparse
import sys

from . import __version__


class CliError(Exception):
    """An error meant for the user: printed as one `error:` line, exit status 1."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="fixel",
        description="Host tools for fixel, the fixed-point rasteriser for microcontrollers.",
    )
    parser.add_argument("--version", action="version", version=f"fixel {__version__}")
    parser.add_argument("--debug", action="store_true", help="show a traceback on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    version = sub.add_parser("version", help="print the host tools' version")
    version.set_defaults(run=lambda args: print(f"fixel {__version__}"))
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help()
        return 0
    try:
        args.run(args)
    except CliError as exc:
        if args.debug:
            raise
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
