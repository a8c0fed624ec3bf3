"""swarm-replay: draw a replay file as a GIF, an MP4 or a self-contained HTML player, or export it to Tacview.

Exit codes: 0 written; 2 for anything the user can fix (bad arguments, missing or damaged replay,
unsupported extension, ffmpeg missing for MP4, output not writable), with a one-line message on stderr.
"""

from __future__ import annotations

import argparse
import sys

from swarm_evolve.cli.common import Parser, add_version, guarded, npz_format
from swarm_evolve.viz.errors import RenderError, ReplayError
from swarm_evolve.viz.render import DEFAULT_SIZE, SUPPORTED, render

PROG = "swarm-replay"


def build_parser() -> Parser:
    parser = Parser(
        prog=PROG,
        description="Draw a swarm replay (.npz) as a GIF, an MP4 (needs ffmpeg) or an HTML player, or write it "
                    "as a Tacview recording (.acmi, or zipped as .zip.acmi).",
        epilog="GIF, HTML and ACMI need no ffmpeg. See docs/replay.md for the replay format and the Tacview export.",
    )
    parser.add_argument("replay", help="replay file (.npz) written by the engine")
    parser.add_argument("--out", required=True,
                        help=f"output file; its extension picks the format: {', '.join(SUPPORTED)}")
    add_drawing_options(parser)
    parser.add_argument("--origin", metavar="LAT,LON", default=None,
                        help="Tacview only: latitude and longitude (degrees) of the replay's x = y = 0 "
                             "(default: open sea at 36,-125)")
    add_version(parser)
    return parser


def add_drawing_options(parser: argparse.ArgumentParser) -> None:
    """--fps, --every and --size, the drawing options of swarm-replay and of swarm-run --render."""
    parser.add_argument("--fps", type=_positive(float), default=None,
                        help="output frames per second (default: real time, at most 50; a GIF or MP4 at least 15)")
    parser.add_argument("--every", type=_positive(int), default=1, metavar="K",
                        help="draw every K-th recorded step (frame stride; default 1)")
    parser.add_argument("--size", default=None, metavar="WxH",
                        help=f"frame size in pixels (default {DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]}; an HTML "
                             f"player without --size fills the browser window)")


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    def body() -> int:
        not_replay = _not_a_replay(args.replay)
        if not_replay:
            print(f"{PROG}: error: {args.replay}: {not_replay}", file=sys.stderr)
            return 2
        try:
            out = render(args.replay, args.out, fps=args.fps, every=args.every, size=args.size, origin=args.origin)
        except (ReplayError, RenderError) as exc:
            print(f"{PROG}: error: {exc}", file=sys.stderr)
            return 2
        except OSError as exc:  # e.g. the output folder is not writable
            print(f"{PROG}: error: cannot write '{args.out}': {exc.strerror or exc}", file=sys.stderr)
            return 2
        print(f"{PROG}: wrote {out}")
        return 0

    return guarded(body)


def _not_a_replay(path: str) -> str:
    """What to do instead when `path` is one of this package's other .npz files, or "" when it may be a replay."""
    from swarm_evolve.layout.files import FORMAT as MEMBER_FORMAT
    from swarm_evolve.policy import FORMAT as POLICY_FORMAT

    kind = {POLICY_FORMAT: "a policy file", MEMBER_FORMAT: "a member file"}.get(npz_format(path))
    if kind is None:
        return ""
    flag = "--policy TEAM=" if kind == "a policy file" else "--policy "
    return (f"is {kind}, not a replay; record an episode flown by it, then draw that: "
            f"swarm-run MISSION {flag}{path} --record REPLAY.npz (or --render OUT.gif at once)")


def _positive(kind):
    """An argparse type that accepts only numbers > 0, so a bad value is a usage error (exit code 2)."""
    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a {kind.__name__}, got '{text}'") from None
        if not value > 0:
            raise argparse.ArgumentTypeError(f"must be > 0, got '{text}'")
        return value

    return parse


if __name__ == "__main__":
    sys.exit(main())
