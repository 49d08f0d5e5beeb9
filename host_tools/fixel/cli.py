"""The `fixel` command line. Its conventions are every host program's (docs/fixel-cli.md,
"Conventions"; the C programs get them from sim/common/fx_cli.c): --help and --version on
stdout with exit status 0, a usage error one `error:` line naming the option (exit 2), a
failure one `error:` line (exit 1), warnings and progress on stderr, results on stdout, output
folders created, and a closed output pipe (`fixel inspect x.fxa | head -1`) ends quietly."""

import argparse
import os
import signal
import sys

from . import __version__

# What a shell reports for a program that SIGPIPE stopped, as the C programs end then.
CLOSED_PIPE_STATUS = 128 + signal.SIGPIPE


class CliError(Exception):
    """An error meant for the user: printed as one `error:` line, exit status 1."""


class UsageError(CliError):
    """A bad option value: one `error:` line naming the option and the value, exit status 2."""


class _StdoutFailed(Exception):
    """Standard output could not take the results (a full disk): a failure of its own."""


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one `error:` line (no usage dump), exit status 2, and
    every command and sub-command takes --version."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.add_argument("--version", action="version", version=f"fixel {__version__}",
                          help="print the version and exit")

    def _print_message(self, message, file=None):
        # argparse's own swallows write errors: let main() see a closed pipe or a full disk.
        if message:
            try:
                (file or sys.stderr).write(message)
            except BrokenPipeError:
                raise
            except OSError as exc:
                raise _StdoutFailed(exc.strerror or str(exc)) from None

    def error(self, message):
        print(f"error: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(2)

    def unrecognized(self, extras):
        """The arguments argparse left over, named as the C programs name them."""
        first = extras[0]
        if first.startswith("-") and first != "-":
            self.error(f"unrecognized option '{first.split('=', 1)[0]}'")
        self.error(f"unexpected argument '{first}'")


def _make_parent(path):
    """Creates the folder an output file goes into, as every command does."""
    folder = os.path.dirname(path)
    if folder and not os.path.isdir(folder):
        try:
            os.makedirs(folder, exist_ok=True)
        except (FileExistsError, NotADirectoryError):
            raise CliError(f"{path}: cannot create the folder {folder}: a file is in the way") from None
        except OSError as exc:
            raise CliError(f"{path}: cannot create the folder {folder}: {exc.strerror or exc}") from None


CONVERT_HELP = """\
Bakes a glTF 2.0 model (.gltf with external or data-URI buffers, or .glb) into a .fxa asset
for the board (docs/asset-format.md), or into a C header holding the same bytes (when OUT ends
in .h). Positions are int16 with a per-mesh scale and offset (error at most half a step,
scale/65536/2 units per axis), UVs int16 likewise, normals int8 or octahedral, joint weights
u8 (at most 4 per vertex, summing to 255). Materials, textures, the node hierarchy, skins,
animations (every channel and interpolation), cameras and morph targets are all stored.
"""


def _add_convert(sub):
    p = sub.add_parser("convert", help="bake a glTF model into a .fxa asset or C header",
                       description=CONVERT_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("input", metavar="IN", help="the model: IN.gltf or IN.glb")
    p.add_argument("-o", "--output", metavar="OUT", required=True,
                   help="OUT.fxa (the asset) or OUT.h (the same bytes as an aligned const uint8_t array)")
    p.add_argument("--normals", default="int8", metavar="int8|oct",
                   help="normal encoding: int8 (x, y, z, 0 as c/127; 4 bytes) or oct (octahedral, "
                        "2 bytes, about 0.7 degrees worst case) (default int8)")
    p.add_argument("--max-texture", default="256", metavar="N",
                   help="largest texture side, a power of two 1..1024; each side is resized to the "
                        "nearest power of two at most N (default 256)")
    p.add_argument("--mips", dest="mips", action="store_true", default=True,
                   help="store full MIP chains down to 1x1, 2x2 box filtered (default)")
    p.add_argument("--no-mips", dest="mips", action="store_false",
                   help="store level 0 only (MIP filters fall back to their base filter)")
    p.add_argument("--texture-format", default="auto",
                   metavar="rgb565|argb4444|argb1555|l8|i8|i4|auto",
                   help="texel format of every texture; auto: ARGB4444 for textures with alpha, "
                        "else RGB565; i8/i4 use the model palette (default auto)")
    p.add_argument("--palette", default=None, metavar="median-cut|kmeans|FILE",
                   help="how the model's one palette is made (for i8/i4 textures, colour maps and "
                        "blend tables): median cut or k-means over every texture and material "
                        "colour, or FILE (an image whose distinct colours are the entries, or raw "
                        "RGB triplets .pal/.act). Giving it also stores a palette and colour map "
                        "for indexed targets with any texture format (default median-cut)")
    p.add_argument("--colormap-rows", default="32", metavar="N",
                   help="rows of the light colour map stored with the palette, 2..256 (default 32)")
    p.add_argument("--blend-table", action="store_true",
                   help="also store a 50%% alpha blend table (64 KiB) for BLEND materials on "
                        "indexed targets (implies a palette)")
    p.add_argument("--flatten", action="store_true",
                   help="bake every node's world transform into its meshes and store no nodes "
                        "(static models only; default: keep the node hierarchy)")
    p.add_argument("--resample", default=None, metavar="HZ",
                   help="resample every animation sampler to LINEAR keys at HZ per second "
                        "(default: keep the keys and interpolation as in the file)")
    p.add_argument("--max-joints", default="256", metavar="N",
                   help="target limit: a skin with more joints is an error (default 256, the format's limit)")
    p.add_argument("--max-triangles", default=None, metavar="N",
                   help="target limit: a model with more triangles is an error naming its largest "
                        "mesh (default: no limit)")
    p.add_argument("--progress", action="store_true",
                   help="show a progress bar on stderr even when it is not a terminal")
    p.add_argument("--strict", action="store_true",
                   help="treat every warning (each part of the glTF the asset does not store, "
                        "normals that are not unit length, a scene without nodes) as an error: "
                        "nothing is written")
    p.add_argument("--allow-external-uris", action="store_true",
                   help="let buffer and image URIs name absolute paths, file:// URIs and files "
                        "outside the model's folder (default: refused)")
    p.add_argument("--max-image-pixels", default=str(16 * 1024 * 1024), metavar="N",
                   help="refuse an image with more than N pixels, read from its PNG/JPEG header "
                        "before decoding (default 16777216 = 4096x4096)")
    p.add_argument("--flash-budget", default="2M", metavar="SIZE",
                   help="warn when the asset is larger: bytes, or with K/M (1024-based), e.g. "
                        "512K, 2M (default 2M)")
    p.set_defaults(run=_run_convert)


def _int_option(args, name, lo, hi, pow2=False):
    raw = getattr(args, name)
    flag = "--" + name.replace("_", "-")
    try:
        v = int(raw)
    except (TypeError, ValueError):
        raise UsageError(f"{flag}: expected an integer, got {raw!r}") from None
    if not lo <= v <= hi or (pow2 and v & (v - 1)):
        kind = "a power of two " if pow2 else ""
        raise UsageError(f"{flag}: expected {kind}{lo}..{hi}, got {v}")
    return v


def _convert_options(args):
    from .convert import Options
    from .bake_textures import FORMATS

    if args.normals not in ("int8", "oct"):
        raise UsageError(f"--normals: expected int8 or oct, got {args.normals!r}")
    if args.texture_format not in tuple(FORMATS) + ("auto",):
        raise UsageError(f"--texture-format: expected one of "
                         f"{', '.join(list(FORMATS) + ['auto'])}, got {args.texture_format!r}")
    palette = args.palette or "median-cut"
    if palette not in ("median-cut", "kmeans") and not os.path.isfile(palette):
        raise UsageError(f"--palette: expected median-cut, kmeans or an existing file, got {palette!r}")
    resample = None
    if args.resample is not None:
        try:
            resample = float(args.resample)
        except ValueError:
            resample = -1.0
        if not 0 < resample <= 1000:
            raise UsageError(f"--resample: expected a rate in Hz, 0 < HZ <= 1000, got {args.resample!r}")
    return Options(normals=args.normals, max_texture=_int_option(args, "max_texture", 1, 1024, True),
                   mips=args.mips, texture_format=args.texture_format, palette=palette,
                   palette_given=args.palette is not None,
                   colormap_rows=_int_option(args, "colormap_rows", 2, 256),
                   blend_table=args.blend_table, flatten=args.flatten, resample=resample,
                   max_joints=_int_option(args, "max_joints", 1, 256),
                   max_triangles=None if args.max_triangles is None else
                   _int_option(args, "max_triangles", 1, 1 << 30),
                   progress=args.progress or sys.stderr.isatty())


def _load_model(path, **load_options):
    from . import gltf

    if os.path.isdir(path):
        raise CliError(f"{path}: is a directory, not a glTF file")
    if not os.path.exists(path):
        raise CliError(f"{path}: no such file")
    if not os.access(path, os.R_OK):
        raise CliError(f"{path}: cannot read (permission denied)")
    try:
        return gltf.load(path, **load_options)
    except gltf.GltfError as exc:
        raise CliError(f"{path}: {exc.message}") from None


def _run_convert(args):
    from . import convert

    opt = _convert_options(args)
    out = args.output
    ext = os.path.splitext(out)[1].lower()
    if ext not in (".fxa", ".h"):
        raise CliError(f"{out}: the output must end in .fxa or .h")
    from . import bake_report

    try:
        budget = bake_report.parse_size(args.flash_budget)
    except ValueError:
        raise UsageError(f"--flash-budget: expected a size in bytes, K or M "
                         f"(e.g. 512K, 2M), got {args.flash_budget!r}") from None
    load = dict(allow_external_uris=args.allow_external_uris,
                max_image_pixels=_int_option(args, "max_image_pixels", 1, 1 << 40))
    if opt.progress:  # decoding large images is the slow part of the import
        print(f"importing {args.input} ...", file=sys.stderr, flush=True)
    model = _load_model(args.input, **load)
    try:
        result = convert.bake_result(model, opt)
    except convert.ConvertError as exc:
        raise CliError(f"{args.input}: {exc}") from None
    for w in result.warnings:
        print(f"warning: {args.input}: {w}", file=sys.stderr)
    if args.strict and result.warnings:
        raise CliError(f"{args.input}: {len(result.warnings)} warning(s) and --strict: {out} not written")
    _make_parent(out)
    try:
        convert.write_output(result.data, out, args.input)
    except OSError as exc:
        raise CliError(f"{out}: cannot write ({exc.strerror or exc})") from None
    for line in bake_report.summary(args.input, os.path.getsize(args.input), out, result.data, result.stats,
                                    result.textures, len(result.warnings), budget):
        print(line, file=sys.stderr)


def _add_inspect(sub):
    p = sub.add_parser("inspect", help="summarise a .fxa, .glb or .gltf file",
                       description="Prints what a .fxa asset or glTF model holds: meshes, "
                                   "triangles, vertices, textures (format, size, levels, bytes), "
                                   "joints, animations, nodes, bytes per section and the RAM the "
                                   "renderer needs on the board (docs/asset-format.md section 4).")
    p.add_argument("file", metavar="FILE", help="FILE.fxa, FILE.glb or FILE.gltf")
    p.add_argument("--json", action="store_true",
                   help="print the same figures as JSON (integer keys nodes, meshes, triangles, "
                        "vertices, textures, joints, animations; details under other keys)")
    p.add_argument("--allow-external-uris", action="store_true",
                   help="a glTF's buffer and image URIs may be absolute, file:// or outside its "
                        "folder (as for convert)")
    p.add_argument("--max-image-pixels", default=str(1 << 24), metavar="N",
                   help="refuse a glTF image with more than N pixels before decoding it "
                        "(default 16777216, as for convert)")
    p.set_defaults(run=_run_inspect)


def _run_inspect(args):
    from . import gltf, inspect

    path = args.file
    if os.path.isdir(path):
        raise CliError(f"{path}: is a directory")
    if not os.path.exists(path):
        raise CliError(f"{path}: no such file")
    load = dict(allow_external_uris=args.allow_external_uris,
                max_image_pixels=_int_option(args, "max_image_pixels", 1, 1 << 40))
    try:
        s = inspect.summary(path, **load)
    except gltf.GltfError as exc:
        raise CliError(f"{path}: {exc.message}") from None
    except inspect.InspectError as exc:
        raise CliError(f"{path}: {exc}") from None
    except OSError as exc:
        raise CliError(f"{path}: cannot read ({exc.strerror or exc})") from None
    print(inspect.to_json(s) if args.json else inspect.text(path, s))


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="fixel",
        description="Host tools for fixel, the fixed-point rasteriser for microcontrollers.",
    )
    parser.add_argument("--debug", action="store_true", help="show a traceback on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    version = sub.add_parser("version", help="print the host tools' version")
    version.set_defaults(run=lambda args: print(f"fixel {__version__}"))
    _add_convert(sub)
    _add_inspect(sub)
    return parser


def _run(argv):
    parser = build_parser()
    # Left-over arguments are reported by the sub-command they were given to, not by `fixel`.
    args, extras = parser.parse_known_args(argv)
    if extras:
        subparsers = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        (subparsers.choices.get(args.command) or parser).unrecognized(extras)
    if not getattr(args, "run", None):
        parser.print_help()
        return 0
    try:
        args.run(args)
    except UsageError as exc:
        if args.debug:
            raise
        print(f"error: {exc} (see fixel {args.command} --help)", file=sys.stderr)
        return 2
    except CliError as exc:
        if args.debug:
            raise
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        raise
    except Exception as exc:  # a bug or an unforeseen input: still one line
        if args.debug:
            raise
        if isinstance(exc, OSError):
            _flush_stdout()  # when it was writing the results that failed, main() says so
        where = getattr(args, "input", None) or getattr(args, "file", None) or "fixel"
        msg = " ".join(str(exc).split()) or type(exc).__name__
        print(f"error: {where}: {type(exc).__name__}: {msg} (run with --debug for a traceback)",
              file=sys.stderr)
        return 1
    return 0


def _flush_stdout():
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        raise
    except OSError as exc:
        raise _StdoutFailed(exc.strerror or str(exc)) from None


def _drop_stdout():
    """Nothing is left for Python to flush (and fail on) at exit."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def main(argv=None) -> int:
    try:
        try:
            status = _run(argv)
        except SystemExit as exc:  # argparse: --help, --version and usage errors
            status = exc.code
        _flush_stdout()  # a write error shows here, inside the handlers, not at exit
        return status
    except BrokenPipeError:
        # The reader stopped reading (`| head -1`): no message.
        _drop_stdout()
        return CLOSED_PIPE_STATUS
    except _StdoutFailed as exc:
        _drop_stdout()
        print(f"error: cannot write standard output: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
