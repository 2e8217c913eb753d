"""The ``gearctrl`` command: ``gearctrl info`` and ``gearctrl reproduce``."""

from __future__ import annotations

import argparse
import os
import sys

__all__ = ["main", "info_text"]


def info_text() -> str:
    """A plain-text summary of the baseline gearbox: geometry, mesh frequency, modes.

    The numbers are those of the library default tooth model, ``"improved"``; the
    summary names it, and gives the mesh stiffness and highest mode with the paper's
    model ``"tian"`` that ``gearctrl reproduce`` uses, so the two are not confused.

    Examples
    --------
    >>> from gearctrl.cli import info_text
    >>> text = info_text()
    >>> "contact ratio" in text, "'improved' (the library default" in text
    (True, True)
    """
    from .modal import modal_analysis
    from .presets import baseline
    from .report.basis import PAPER_MESH_MODEL, paper_box

    box = baseline()
    pair = box.pair
    res = modal_analysis(box)
    paper = modal_analysis(paper_box(box))
    label = f"with the paper's '{PAPER_MESH_MODEL}'"
    lines = [
        "gearctrl baseline gearbox (the paper's, corrected; see docs/model.md)",
        f"  tooth model               '{box.mesh_model}' (the library default; every number "
        "below)",
        f"  teeth                     {pair.n_pinion} / {pair.n_gear}",
        f"  module                    {pair.module * 1e3:.3f} mm",
        f"  pressure angle            {pair.pressure_angle:.1f} deg",
        f"  face width                {pair.face_width * 1e3:.1f} mm",
        f"  pitch radii               {pair.pitch_radius_pinion * 1e3:.2f} / "
        f"{pair.pitch_radius_gear * 1e3:.2f} mm",
        f"  base radii                {pair.base_radius_pinion * 1e3:.2f} / "
        f"{pair.base_radius_gear * 1e3:.2f} mm",
        f"  contact ratio             {pair.contact_ratio:.3f}",
        f"  input speed               {box.input_speed:.1f} Hz",
        f"  mesh frequency            {box.mesh_frequency:.1f} Hz",
        f"  motor / load torque       {box.motor_torque:.2f} / "
        f"{box.resolved_load_torque:.2f} N m",
        f"  mean mesh stiffness       {res.k_mesh:.4g} N/m",
        f"  {label:<26}{paper.k_mesh:.4g} N/m, highest mode "
        f"{paper.natural_frequencies_hz[-1]:.0f} Hz (gearctrl reproduce uses it)",
        "  modes, numbered from 1 as in the report (mode 1 is the free rotation):",
        "    undamped natural frequency; damped pole |s| / (2 pi) and its damping ratio",
    ]
    rows = zip(res.natural_frequencies_hz, res.pole_frequencies_hz, res.damping_ratios,
               res.oscillatory, strict=True)
    for i, (f, f_pole, z, osc) in enumerate(rows, start=1):
        if i == 1:
            damped = "free rotation (poles at 0)"
        elif osc:
            damped = f"{f_pole:10.2f} Hz   zeta = {z:.4f}"
        else:
            # two real poles: a damping ratio above 1 says "overdamped", not a number to
            # read (modal_analysis's pairing of real poles is not unique)
            damped = "zeta > 1 (overdamped)"
        lines.append(f"    mode {i}: {f:10.2f} Hz   {damped}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``gearctrl`` console script."""
    from ._version import __version__

    parser = argparse.ArgumentParser(
        prog="gearctrl",
        description="Spur-gearbox dynamics and crack diagnostics on top of python-control.",
        epilog="Run 'gearctrl COMMAND --help' for the options of a command.",
    )
    parser.add_argument("--version", action="version", version=f"gearctrl {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    sub.add_parser(
        "info", help="print the baseline geometry, mesh frequency and modes",
        description="Print the baseline gearbox: geometry, mesh frequency, mesh "
        "stiffness and its modes (undamped natural frequencies, damped poles).",
    )
    rep = sub.add_parser(
        "reproduce", help="regenerate the paper's tables and figures beside our model's",
        description="Regenerate the paper's tables and figures beside what the corrected "
        "model gives: report.md, report.html, one CSV per table and one PNG per figure "
        "in --out. About a minute on two cores; --quick for a coarse first look.",
    )
    rep.add_argument("--out", default="reproduce_out", help="output folder (default: %(default)s)")
    rep.add_argument("--quick", action="store_true", help="coarse grids, few realisations")
    rep.add_argument("--jobs", type=int, default=_cores(),
                     help="worker processes for the studies and figures (default: the cores this "
                     "process may use, %(default)s; the results do not depend on it)")
    rep.add_argument("--no-progress", action="store_true",
                     help="no section lines and no progress bars")
    args = parser.parse_args(argv)
    if args.command == "info":
        print(info_text())
    elif args.command == "reproduce":
        return _reproduce(parser, args)
    return 0


def _cores() -> int:
    """The CPU cores this process may run on (its affinity where the system says)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # no affinity on this system (macOS, Windows)
        return max(1, os.cpu_count() or 1)


def _reproduce(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    """``gearctrl reproduce``: one line and exit code 2 or 130 instead of a traceback."""
    from .report import reproduce
    from .report.document import check_writable
    from .report.paper import STORE_NAME

    if args.jobs < 1:
        parser.error(f"--jobs must be >= 1, got {args.jobs}")
    try:
        # before any work: the run takes tens of seconds
        out = check_writable(args.out)
    except OSError as exc:
        print(f"gearctrl reproduce: error: {exc.strerror or exc}", file=sys.stderr)
        return 2
    try:
        paths = reproduce(out, quick=args.quick, jobs=args.jobs,
                          progress=not args.no_progress)
    except KeyboardInterrupt:
        print(f"gearctrl reproduce: interrupted; finished cases are kept in "
              f"{out / STORE_NAME}, rerun to resume", file=sys.stderr)
        return 130
    report = next(p for p in paths if p.name == "report.md")
    print(f"wrote {len(paths)} files to {report.parent}; start with {report}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, Callable...)
    return list(__all__)
