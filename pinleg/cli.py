"""The ``pinleg`` command line.

Examples::

    pinleg report --out report       # every study: figures, findings, 3D animation, data
    pinleg demo                      # load, assemble and tabulate every bundled robot
    pinleg demo ostrich_leg cassie   # only these
    pinleg urdf                      # regenerate urdf/ from robots/
    pinleg show ostrich_leg          # live 3D view in the browser (prints the URL)
    pinleg show cassie --html cassie.html           # a self-contained page
    pinleg urdf --check              # exit 1 if a committed URDF is stale
    pinleg study seed000 --out out/seed000          # figures, data, findings table
    pinleg study seed000 --quick --out /tmp/s000    # coarse grids, a few seconds

User errors print one line (``pinleg: error: ...``) and exit with status 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from pinleg.exceptions import PinlegError


def _cmd_urdf(args: argparse.Namespace) -> int:
    from pinleg import robots

    names = args.robots or None
    if args.check:
        stale = robots.generate(names, check=True)
        if stale:
            print("stale URDFs (run `pinleg urdf`): " + ", ".join(stale))
            return 1
        print(f"urdf/ is up to date ({len(names or robots.BUNDLED)} robots)")
        return 0
    written = robots.generate(names)
    for name in written:
        path = robots.bundled(name).urdf
        print(
            f"wrote {path.relative_to(robots.ROOT) if path.is_relative_to(robots.ROOT) else path}"
        )
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from pinleg.demo import run

    print(run(args.robots or None))
    return 0


def _cmd_study(args: argparse.Namespace) -> int:
    import importlib
    from pathlib import Path

    from pinleg.exceptions import UnknownName
    from pinleg.studies import STUDIES
    from pinleg.studies.findings import to_markdown

    if args.name not in STUDIES:
        raise UnknownName("study", args.name, STUDIES)
    module = importlib.import_module(STUDIES[args.name])
    settings = module.Settings.quick() if args.quick else module.Settings()
    results = module.run(settings)
    files = module.write(results, Path(args.out))
    print(to_markdown(results.findings))
    print("wrote " + ", ".join(str(f) for f in files))
    return 0


def _cmd_show(args: argparse.Namespace) -> int:
    import time

    from pinleg.loading import load
    from pinleg.viz import Viewer

    view = Viewer(load(args.robot))
    if args.html:
        path = view.save_html(args.html)
        print(f"wrote {path} (open it in a browser; no server needed)")
        return 0
    print(f"viewer at {view.url}  (Ctrl-C to stop)")
    try:
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from pinleg.report import write_report

    index = write_report(args.out, quick=args.quick)
    print(f"wrote {index}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``pinleg``."""
    parser = argparse.ArgumentParser(
        prog="pinleg",
        description="Kinematics and dynamics of legged robots with closed-chain legs.",
        epilog=__doc__.split("Examples::", 1)[1] if __doc__ else None,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("urdf", help="regenerate urdf/ from the xacro sources in robots/")
    p.add_argument("robots", nargs="*", help="robots to process (default: all)")
    p.add_argument("--check", action="store_true", help="write nothing; exit 1 if stale")
    p.set_defaults(func=_cmd_urdf)

    p = sub.add_parser("study", help="run a seed paper's study: figures and findings table")
    p.add_argument("name", help="seed000")
    p.add_argument("--out", default="out/study", help="output folder (default: out/study)")
    p.add_argument("--quick", action="store_true", help="coarse grids (seconds, for a check)")
    p.set_defaults(func=_cmd_study)

    p = sub.add_parser("report", help="run every study; write DIR/index.html (the main job)")
    p.add_argument("--out", default="report", help="output folder (default: report)")
    p.add_argument("--quick", action="store_true", help="coarse study grids")
    p.set_defaults(func=_cmd_report)

    p = sub.add_parser("show", help="view a robot in the browser (meshcat), or export a page")
    p.add_argument("robot", help="bundled robot name, cassie, or a file")
    p.add_argument("--html", help="write a self-contained HTML page instead of serving")
    p.set_defaults(func=_cmd_show)

    p = sub.add_parser("demo", help="load, assemble and tabulate robots")
    p.add_argument("robots", nargs="*", help="robots (default: all bundled robots and cassie)")
    p.set_defaults(func=_cmd_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``pinleg`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except PinlegError as err:
        print(f"pinleg: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # pragma: no cover
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
