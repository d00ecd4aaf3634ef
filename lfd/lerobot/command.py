"""``lfd-export``: LASA, AutoLab, synthetic, ROS bag or recorded demonstrations written as a LeRobot dataset.

The command reads a dataset with its loader (:data:`LOADERS`), optionally samples it by arc length and re-times it
(``--ss``, ``--timing``, ``--fps``) or resamples it in time, adds each set's barycenter (``--barycenter``), and writes
it with :func:`lfd.lerobot.export_lerobot`. ``lfd.cli.export_main`` is its entry point.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path

from lfd.demos import DemoSet
from lfd.lerobot.episodes import episode_fps, sampled_at
from lfd.lerobot.export import barycenter_demo, export_lerobot
from lfd.lerobot.features import ACTIONS, ENVIRONMENT_STATES, STATE
from lfd.lerobot.safe_write import recover, replaceable

__all__ = ["DEFAULT_BARYCENTER", "LOADERS", "SOURCES", "export_main"]


#: ``--barycenter`` with no method: the default skill of ``lfd`` (conf/align/softdtw_skill.yaml, docs/skill_accuracy.md)
DEFAULT_BARYCENTER = "default"


def _aligner(method: str, parser: argparse.ArgumentParser, delta: float | None = None):
    import lfd.align as align

    if method == DEFAULT_BARYCENTER:  # soft-DTW on 150 points, gamma = delta^2 of the spatial sampling
        if delta is None:
            parser.error("--barycenter alone (the default skill: soft-DTW on SS samples, gamma = delta^2) needs --ss")
        return align.SoftDTW(gamma=delta**2, n_points=150)

    available = {
        value.name: value
        for value in list(vars(align).values())  # (a lazy import may add names while this runs)
        if isinstance(value, type) and issubclass(value, align.Aligner) and value is not align.Aligner
    }
    if method not in available:
        parser.error(f"--barycenter: unknown method {method!r}; available: {', '.join(sorted(available))}")
    return available[method]()


# ``lfd-export rosbag BAG TARGET`` and ``lfd-export recordings FOLDER TARGET``: a user's own recordings
def _load_rosbag(args: argparse.Namespace) -> list[DemoSet]:
    from lfd.datasets import load_rosbag

    group_by = [list(window) for window in args.windows] if args.windows else (args.split or "pause")
    options = {name: getattr(args, name) for name in ("pause_duration", "pause_distance")
               if getattr(args, name) is not None}
    return [load_rosbag(args.source, args.topic, frame=args.frame, child_frame=args.child_frame, joints=args.joints,
                        group_by=group_by, stamps=args.stamps, orientation=False, **options)]  # positions only


def _load_recordings(args: argparse.Namespace) -> list[DemoSet]:
    from lfd.datasets import load_recordings

    return load_recordings(args.source, columns=args.columns, time=None if args.rate else args.time, rate=args.rate,
                           time_unit=args.time_unit)


def _window(text: str) -> tuple[float, float]:
    """``START:END`` in seconds, for ``--windows``."""
    try:
        start, end = (float(value) for value in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not START:END in seconds, e.g. 1.5:6") from None
    if not (math.isfinite(start) and math.isfinite(end) and end > start):
        raise argparse.ArgumentTypeError(f"{text!r}: END must be after START")
    return start, end


#: Sources read from a path given before the target.
SOURCES: dict[str, Callable[[argparse.Namespace], list[DemoSet]]] = {
    "rosbag": _load_rosbag,
    "recordings": _load_recordings,
}


def _source_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of :data:`SOURCES`, and the hidden second positional that makes ``SOURCE TARGET``."""
    parser.add_argument("output", nargs="?", help=argparse.SUPPRESS)
    own = parser.add_argument_group("rosbag BAG TARGET, recordings FOLDER TARGET")
    own.add_argument("--topic", help="rosbag: the topic (default: the bag's one readable topic)")
    own.add_argument("--frame", help="rosbag /tf: parent frame")
    own.add_argument("--child-frame", help="rosbag /tf: recorded frame")
    own.add_argument("--joints", nargs="+", help="rosbag JointState: joint names")
    own.add_argument("--split", choices=["pause", "bag"], help="rosbag: split at pauses (default), or one demo per bag")
    own.add_argument("--windows", nargs="+", type=_window, metavar="START:END",
                     help="rosbag: one demo per time window, seconds from the topic's first stamp in each bag")
    own.add_argument("--stamps", choices=["header", "receive"], default="header",
                     help="rosbag: times from the header stamps (a bag with zero stamps falls back to its receive "
                          "times, with a warning), or from the bag's receive times")
    own.add_argument("--pause-duration", type=float, metavar="S",
                     help="rosbag: a rest longer than this splits demos (default 1 s)")
    own.add_argument("--pause-distance", type=float, metavar="D",
                     help="rosbag: less motion than this is rest, in the data's unit (default 0.001)")
    own.add_argument("--columns", nargs="+", help="recordings: position columns (default: all but the time)")
    own.add_argument("--time", default="t", help="recordings: time column (default t)")
    own.add_argument("--rate", type=float, help="recordings without a time column: sampling rate, Hz")
    own.add_argument("--time-unit", choices=["s", "ms", "us", "ns"], default="s",
                     help="recordings: the time column's unit (default s)")


def _source_and_target(args: argparse.Namespace, parser: argparse.ArgumentParser) -> None:
    """``SOURCE TARGET`` for :data:`SOURCES`, ``TARGET`` alone for the others."""
    if (args.dataset in SOURCES) != (args.output is not None):
        parser.error(f"{' and '.join(SOURCES)} take SOURCE TARGET; the other datasets TARGET only")
    if args.output is not None:
        args.source, args.target = args.target, args.output


def _law(args: argparse.Namespace, parser: argparse.ArgumentParser):
    from lfd.retime import ConstantFeedRate, MinimumJerk, Trapezoidal

    needed = {"constant": ["speed"], "trapezoidal": ["speed", "max_acceleration"], "minimum-jerk": ["duration"]}
    missing = [f"--{name.replace('_', '-')}" for name in needed.get(args.timing, []) if getattr(args, name) is None]
    if missing:
        parser.error(f"--timing {args.timing} needs {' and '.join(missing)}")
    if args.timing == "constant":
        return ConstantFeedRate(args.speed)
    if args.timing == "trapezoidal":
        return Trapezoidal(args.speed, args.max_acceleration)
    if args.timing == "minimum-jerk":
        return MinimumJerk(args.duration)
    return None  # demonstrated: each demo its own


def _load_lasa(args: argparse.Namespace) -> list[DemoSet]:
    from lfd.datasets import load_lasa

    return load_lasa(args.shapes)


def _load_autolab(args: argparse.Namespace) -> list[DemoSet]:
    from lfd.datasets import load_autolab

    return load_autolab(args.root, args.symbols)


def _load_synthetic(args: argparse.Namespace) -> list[DemoSet]:
    from lfd.datasets import make_comanipulation

    return [make_comanipulation(n_demos=args.n_demos, n_samples=args.n_samples, seed=args.seed)]


#: ``lfd-export DATASET ...``: per dataset name, how its sets are loaded from the parsed arguments.
LOADERS: dict[str, Callable[[argparse.Namespace], list[DemoSet]]] = {
    "lasa": _load_lasa,
    "autolab": _load_autolab,
    "synthetic": _load_synthetic,
    **SOURCES,
}

_CLI_HINT = "pass --fps HZ to resample it in time, or --ss DELTA (and --fps) to sample it by arc length and re-time it"


class _Parser(argparse.ArgumentParser):
    """argparse, with a bad flag reported in one line (the usage is one ``--help`` away)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: {message} ({self.prog} --help lists the options)\n")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="lfd-export", description=export_main.__doc__.splitlines()[0])
    parser.add_argument("dataset", choices=sorted(LOADERS))
    parser.add_argument("target", help="dataset folder to create")
    parser.add_argument("--root", help="AutoLab root folder (Panda_CoManipulation_Data)")
    parser.add_argument("--shapes", nargs="+", help="LASA shapes (default: all)")
    parser.add_argument("--symbols", nargs="+", help="AutoLab symbols (default: all found)")
    parser.add_argument("--n-demos", type=int, default=6, help="synthetic: number of demos")
    parser.add_argument("--n-samples", type=int, default=2000, help="synthetic: nominal samples per demo")
    parser.add_argument("--seed", type=int, default=0, help="synthetic: random seed")
    parser.add_argument("--ss", type=float, metavar="DELTA", help="spatial sampling step, in the data's unit")
    parser.add_argument("--timing", choices=["demonstrated", "constant", "trapezoidal", "minimum-jerk"],
                        default="demonstrated", help="timing law after --ss (default: each demo's own)")
    parser.add_argument("--speed", type=float, help="constant feed rate, or trapezoidal maximum speed (unit/s)")
    parser.add_argument("--max-acceleration", type=float, help="trapezoidal maximum acceleration (unit/s^2)")
    parser.add_argument("--duration", type=float, help="minimum-jerk duration (s)")
    parser.add_argument("--fps", type=int, help="output rate in Hz (default: the data's own; 100 after --ss)")
    parser.add_argument("--action", choices=ACTIONS, default="position")
    parser.add_argument("--environment-state", choices=ENVIRONMENT_STATES,
                        help="also write observation.environment_state (phase, distance to the goal) for lerobot's "
                             "ACT/Diffusion policies; arc_length needs --ss")
    parser.add_argument("--names", nargs="+", metavar="NAME", help="names of the position dimensions")
    parser.add_argument("--robot-type", help="robot_type stored in meta/info.json")
    parser.add_argument("--barycenter", metavar="METHOD", nargs="?", const=DEFAULT_BARYCENTER,
                        help="add each set's barycenter: an lfd.align name, or alone lfd's default skill (soft-DTW "
                             "on the SS samples, gamma = delta^2; needs --ss)")
    parser.add_argument("--overwrite", action="store_true",
                        help="replace an existing target (a LeRobot dataset or an empty folder only)")
    _source_arguments(parser)
    return parser


def export_main(argv: Sequence[str] | None = None) -> int:
    """``lfd-export``: write LASA, AutoLab, synthetic, ROS bag or recorded demonstrations as a LeRobot dataset.

    Raw data is written sample for sample when it has a uniform integer rate (AutoLab, synthetic), else resampled in
    time at ``--fps``. With ``--ss DELTA`` the demos are spatially sampled, then re-timed at ``--fps`` (default 100)
    with ``--timing``. ``--barycenter METHOD`` adds each set's barycenter as an episode. A bad flag ends the command
    with one line naming it (exit code 2); bad data or an unusable target raise an exception whose one-line message
    names the file or the flag to change. Warnings are printed as ``lfd-export: warning: ...``, one line each.
    """
    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        return _export(argv)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:  # noqa: ARG001 - the hook's
    print(f"lfd-export: warning: {' '.join(str(message).split())}", file=sys.stderr)


#: Flags that must be positive and finite when given.
_POSITIVE = ("ss", "speed", "max_acceleration", "duration", "pause_duration", "pause_distance", "rate")


def _export(argv: Sequence[str] | None) -> int:
    from lfd.retime import resample_at_rate, retime_set
    from lfd.sampling import sample_set

    parser = _parser()
    args = parser.parse_args(argv)
    _source_and_target(args, parser)
    for name in _POSITIVE:
        value = getattr(args, name)
        if value is not None and not (math.isfinite(value) and value > 0):
            parser.error(f"--{name.replace('_', '-')} must be positive, got {value:g}")
    if args.windows and args.split:
        parser.error("--windows and --split: give one (--windows cuts one demo per window)")
    if args.ss is None and args.timing != "demonstrated":
        parser.error("--timing needs --ss: timing laws apply to arc-length paths")
    if args.fps is not None and args.fps <= 0:
        parser.error(f"--fps must be a positive integer (Hz), got {args.fps}")
    if args.environment_state == "arc_length" and args.ss is None:
        parser.error("--environment-state arc_length needs --ss: raw data has no arc length (or use time)")
    law = _law(args, parser) if args.ss is not None else None
    aligner = _aligner(args.barycenter, parser, args.ss) if args.barycenter else None
    target = Path(args.target).absolute()
    recover(target, "lfd-export")  # a killed export's lock and partial folder; a dataset it held goes back
    replaceable(target, args.overwrite, "--overwrite", "")  # before any work

    sets = LOADERS[args.dataset](args)
    if args.names is not None and sets and len(args.names) != sets[0].n_dims:
        parser.error(f"--names: {len(args.names)} given, but the positions have {sets[0].n_dims} dimensions")
    if args.ss is not None:  # arc length first, then the chosen timing law at a fixed rate
        sources = [sample_set(demos, args.ss) for demos in sets]
        fps = args.fps if args.fps is not None else 100
        sets = [retime_set(demos, fps, law) for demos in sources]
    else:  # raw: sample for sample when the rate allows, else resampled in time at --fps
        sources = sets
        fps = args.fps if args.fps is not None else episode_fps(
            [(demos.where(i), demos.name, demo) for demos in sets for i, demo in enumerate(demos)], None, _CLI_HINT)
        sets = [demos.map(lambda demo: demo if sampled_at(demo, fps) else resample_at_rate(demo, fps))
                for demos in sets]
    barycenters = {demos.name: barycenter_demo(demos, aligner, fps, law) for demos in sources} if aligner else {}
    path = export_lerobot(sets, target, fps=fps, action=args.action, environment_state=args.environment_state,
                          barycenters=barycenters, names={STATE: args.names} if args.names else None,
                          robot_type=args.robot_type, overwrite=args.overwrite)
    print(f"wrote {sum(len(demos) for demos in sets) + len(barycenters)} episodes to {path}", file=sys.stderr)
    return 0
