"""``gearctrl reproduce``: the paper's tables and figures, beside what our model gives.

Every section computes its numbers from the model, prints them next to the values the
paper prints, and says in a line whether the paper's claim holds in our model. Nothing
is tuned to match.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

from . import crack_model_section, fault_section, study_section
from .basis import MESH_MODEL_NOTE, PAPER_MESH_MODEL, SEED, crack_depth_note, paper_box
from .document import Document, Table, atomic_write, check_writable, fmt, png_in
from .document import png as _png

__all__ = ["reproduce", "PAPER_TABLE3", "SECTIONS"]

PAPER_TABLE3 = (0.035, 2487.530, 4772.276, 6381.099, 8267.110, 3410726.760)
"""Table 3 of the paper as printed, labelled "Hz" (they are rad/s, see docs/model.md)."""

PAPER_SECTION4_HZ = (1500.0, 2475.0, 3800.0)
"""The first three natural frequencies quoted in the paper's Section 4 [Hz]."""

PAPER_ITD_HZ = (1498.0, 2476.0, 3795.0)
"""The natural frequencies the paper reports from ITD (Section 4) [Hz]."""

PAPER_DAMPING = (0.012, 4.0404e-4)
"""Damping ratios the paper gives for its second mode: Section 4 and Table 4."""


def section_natural_frequencies(doc: Document, *, quick: bool, png: Callable = _png) -> None:
    """Table 3: natural frequencies, ours beside the paper's."""
    import matplotlib.pyplot as plt

    from .. import plot
    from ..modal import modal_analysis
    from ..presets import paper_printed

    printed, box = paper_box(paper_printed()), paper_box()
    res_p, res_b = modal_analysis(printed), modal_analysis(box)
    doc.heading("Table 3: natural frequencies")
    doc.para(
        "The paper's Table 3 is labelled Hz but its values are rad/s, computed with the "
        "diametral pitch read as 0.2032 m^-1 (a 93.5 m pinion). With every value as "
        "printed (preset paper_printed) our eigenproblem gives sqrt(k2/m2) = 4772.6 rad/s "
        "and sqrt(k1/m1) = 8266.4 rad/s, the paper's 4772.276 and 8267.110, and a "
        "multi-MHz mesh mode. The paper's 0.035 is the free rotation of the drive train, "
        "which is exactly 0. The corrected baseline (8 teeth/inch, 16 mm face) is in the "
        "last columns."
    )
    doc.para(
        "The undamped natural frequencies solve K phi = w^2 M phi (no damping); the damped "
        "pole is the eigenvalue s of the state matrix with the damping, which is what peak "
        "picking (Table 4) and ITD measure. The printed damping is far from proportional, "
        "so the one oscillating mode's damped pole lies far from its undamped frequency; "
        "its damping ratio -Re(s)/|s| belongs to the damped pole. Mean healthy mesh "
        f"stiffness: {res_b.k_mesh:.4g} N/m (baseline), {res_p.k_mesh:.4g} N/m "
        "(paper_printed)."
    )
    rows, data = [], []
    for i in range(6):
        osc_i = bool(res_b.oscillatory[i])
        zeta = res_b.damping_ratios[i]
        rows.append(
            (
                str(i + 1),
                f"{PAPER_TABLE3[i]:.3f}",
                f"{res_p.natural_frequencies[i]:.3f}",
                f"{res_b.natural_frequencies_hz[i]:.2f}",
                f"{res_b.pole_frequencies_hz[i]:.2f}" if osc_i
                else ("0 (free rotation)" if i == 0 else "overdamped (real poles)"),
                fmt(zeta) if zeta <= 1.0 else "> 1 (overdamped)",
            )
        )
        data.append((i + 1, PAPER_TABLE3[i], res_p.natural_frequencies[i],
                     res_b.natural_frequencies_hz[i],
                     res_b.pole_frequencies_hz[i] if osc_i else None,
                     zeta if zeta <= 1.0 else None, zeta > 1.0))
    doc.table(
        Table(
            "table3_natural_frequencies",
            (
                "mode",
                "paper Table 3 (printed 'Hz', really rad/s)",
                "ours, paper_printed [rad/s]",
                "ours, baseline: undamped natural frequency [Hz]",
                "ours, baseline: damped pole |s|/(2 pi) [Hz]",
                "damping ratio of the damped pole",
            ),
            tuple(rows),
            caption="Table 3: natural frequencies, the paper's beside ours.",
            data=(("mode", "paper_table3_rad_s", "paper_printed_rad_s",
                   "baseline_undamped_hz", "baseline_damped_pole_hz",
                   "baseline_damping_ratio", "overdamped"), tuple(data)),
        )
    )
    osc = res_b.oscillatory
    ours_p = res_p.natural_frequencies
    match = [i + 1 for i in range(1, 6)
             if abs(ours_p[i] - PAPER_TABLE3[i]) <= 1e-3 * PAPER_TABLE3[i]]
    miss = [i + 1 for i in range(1, 6) if i + 1 not in match]
    first3 = res_b.natural_frequencies_hz[1:4]
    holds = bool(np.all(np.abs(first3 - PAPER_SECTION4_HZ) <= 0.05 * np.array(PAPER_SECTION4_HZ)))
    doc.bullets(
        [
            f"Table 3 as printed: modes {match} agree within 0.1 % (in rad/s) with "
            "paper_printed; modes "
            f"{miss} do not ("
            + ", ".join(f"{ours_p[i - 1]:.4g}" for i in miss)
            + " rad/s): they depend on the paper's unstated mesh stiffness.",
            "Section 4's first three modes 1500 / 2475 / 3800 Hz: "
            + ("hold" if holds else "do not hold")
            + " (within 5 %) in the corrected model, whose first three elastic modes are "
            + " / ".join(f"{f:.0f}" for f in first3)
            + " Hz (all five: "
            + ", ".join(f"{f:.0f}" for f in res_b.natural_frequencies_hz[1:])
            + " Hz).",
            "With the printed bearing and coupling damping "
            f"{int(osc[1:].sum())} of 5 elastic modes oscillate(s); the others are "
            "overdamped (damping ratios above 1 in the table).",
        ]
    )
    fig, ax = plt.subplots(figsize=(7, 3.5))
    plot.mode_shapes_plot(res_b, ax=ax)
    ax.set_title("Baseline mode shapes (modes 1-3)")
    doc.figure("fig2_mode_shapes", png(fig), "Mode shapes of the first three elastic modes.")


def section_frf(doc: Document, *, quick: bool, png: Callable = _png) -> None:
    """Figures 4-9: receptance and phase, mobility, accelerance, Nyquist per mode."""
    import matplotlib.pyplot as plt

    from .. import plot
    from ..modal import frf, modal_analysis

    box = paper_box()
    res = modal_analysis(box)
    w = 2 * np.pi * np.geomspace(10.0, 2e4, 800 if quick else 4000)
    doc.heading("Figures 4-9: frequency response functions")
    doc.para(
        "FRFs of the baseline from the bearing force F1 to the pinion displacement y1 "
        "(and F2 to y2), from (K - w^2 M + j w C)^-1 at the mean healthy mesh stiffness."
    )
    for kind, name in (("receptance", "fig4_receptance_phase"), ("mobility", "fig6_mobility"),
                       ("accelerance", "fig7_accelerance")):
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
        h11 = frf(box, w, input="F1", output="y1", kind=kind)
        h22 = frf(box, w, input="F2", output="y2", kind=kind)
        plot.frf_plot(h11, h22, axes=axes)
        doc.figure(name, png(fig), f"Baseline {kind} (magnitude in dB, phase).")
    # lateral modes: the two with the largest share of kinetic energy in y1 and y2
    phi, mass = res.mode_shapes, box.mass_matrix().diagonal()
    share = (mass[:2, None] * phi[:2] ** 2).sum(axis=0)
    lateral = sorted(int(i) for i in np.argsort(-share[1:])[:2] + 1)
    for j, mode in enumerate(lateral, start=1):
        wr = res.natural_frequencies[mode]
        fig, ax = plt.subplots(figsize=(4.5, 4.5))
        h = frf(box, np.linspace(0.5 * wr, 1.5 * wr, 400), input="F1", output="y1",
                kind="mobility")
        plot.nyquist_mode_plot(h, mark=wr, ax=ax)
        ax.set_title(f"mode {mode}: {res.natural_frequencies_hz[mode]:.0f} Hz")
        doc.figure(
            f"fig{7 + j}_nyquist_mode{mode}",
            png(fig),
            f"Nyquist plot (mobility y1/F1) around lateral mode {mode}, "
            f"0.5-1.5 x {res.natural_frequencies_hz[mode]:.0f} Hz.",
        )


def section_mesh_stiffness(doc: Document, *, quick: bool, png: Callable = _png) -> None:
    """The mesh stiffness of the healthy and the cracked baseline pair."""
    import matplotlib.pyplot as plt

    from .. import plot
    from ..mesh import Crack, mesh_stiffness

    pair = paper_box().pair
    q1 = Crack.centre_line_depth(pair)
    fractions = (0.25, 0.5, 1.0)
    model = PAPER_MESH_MODEL
    healthy = mesh_stiffness(pair, model=model)
    cracked = [mesh_stiffness(pair, crack=Crack.from_fraction(pair, f), model=model)
               for f in fractions]
    bare = mesh_stiffness(pair, foundation=False, model=model)
    doc.heading("Mesh stiffness")
    doc.para(
        "Potential-energy mesh stiffness (Hertz, bending, shear, axial compression of each "
        "tooth from its base circle; Sainsot fillet foundation) of the baseline pair over "
        f"one pinion revolution. Crack at 45 deg, depth as a fraction of q1 = {q1 * 1e3:.3f} "
        "mm (the depth that reaches the tooth centre line). Tooth model "
        f"'{model}', the paper's; the library default 'improved' starts the tooth at the "
        "root circle (docs/mesh_stiffness.md)."
    )
    rows = [("healthy, no foundation", fmt(bare.stiffness.min()), fmt(bare.stiffness.max()),
             fmt(bare.mean), "1")]
    rows.append(("healthy", fmt(healthy.stiffness.min()), fmt(healthy.stiffness.max()),
                 fmt(healthy.mean), "1"))
    for f, m in zip(fractions, cracked, strict=True):
        rows.append((f"crack {f:g} q1 ({f * q1 * 1e3:.2f} mm)", fmt(m.stiffness.min()),
                     fmt(m.stiffness.max()), fmt(m.mean),
                     fmt(float(np.min(m.stiffness / healthy.stiffness)))))
    data = [("healthy", 0.0, 0.0, healthy.stiffness.min(), healthy.stiffness.max(),
             healthy.mean, 1.0)] + [
        (f"crack {f:g} q1", f, f * q1, m.stiffness.min(), m.stiffness.max(), m.mean,
         float(np.min(m.stiffness / healthy.stiffness)))
        for f, m in zip(fractions, cracked, strict=True)]
    doc.table(Table("mesh_stiffness", ("curve", "min [N/m]", "max [N/m]", "mean [N/m]",
                                       "lowest ratio to healthy"), tuple(rows),
                    caption="Mesh stiffness of the baseline pair.",
                    data=(("curve", "crack_fraction_of_q1", "crack_depth_m", "min_n_per_m",
                           "max_n_per_m", "mean_n_per_m", "lowest_ratio_to_healthy"),
                          tuple(data))))
    fig, ax = plt.subplots(figsize=(8, 3.5))
    plot.mesh_stiffness_plot(healthy, *cracked, ax=ax,
                        labels=["healthy"] + [f"crack {f:g} q1" for f in fractions])
    doc.figure("fig_mesh_stiffness", png(fig),
               "Mesh stiffness over one pinion revolution; shaded: the cracked tooth in "
               "contact.")


def section_peak_picking(doc: Document, *, quick: bool, png: Callable = _png) -> None:
    """Table 4 and Fig. 3: peak picking on the baseline FRFs."""
    import matplotlib.pyplot as plt

    from .. import plot
    from ..identification import circle_fit, peak_picking
    from ..modal import frf, modal_analysis

    box = paper_box()
    res = modal_analysis(box)
    doc.heading("Table 4 and Fig. 3: damping by peak picking")
    osc = np.flatnonzero(res.oscillatory)
    doc.para(
        "With the printed bearing damping (1.8e5 N s/m, zeta about 11 for the pinion "
        "bearing mode) the receptance y1/F1 has no resonance peak at all. The only mode "
        "that oscillates is the damped pole pair at "
        + ", ".join(f"{res.pole_frequencies_hz[i]:.1f} Hz (zeta {res.damping_ratios[i]:.4f})"
                    for i in osc)
        + "; peak picking is applied to the mesh-deflection receptance delta/F1 where it "
        "shows a peak. Peak picking, circle fit and the eigenvalues all give the damped pole "
        "(|s|/(2 pi)), not the undamped natural frequency of Table 3; its damping ratio is "
        "the one in Table 3. The modal constant of a receptance in m/N is in 1/kg "
        "(m/N x (rad/s)^2); the paper prints no unit for its value."
    )
    rows, data = [], []
    for i in osc:
        fr = res.pole_frequencies_hz[i]
        w = 2 * np.pi * np.linspace(0.3 * fr, 2.0 * fr, 1500 if quick else 6000)
        h = frf(box, w, input="F1", output="delta", kind="receptance")
        band = (w[0], w[-1])
        pp = peak_picking(h, band=band)
        cf_ = circle_fit(frf(box, w, input="F1", output="delta", kind="mobility"),
                         band=(2 * np.pi * 0.7 * fr, 2 * np.pi * 1.4 * fr))
        rows += [
            ("damped pole frequency [Hz]", "2475 (Sec. 3.1.2)", f"{pp.natural_frequency_hz:.1f}",
             f"{cf_.natural_frequency_hz:.1f}", f"{fr:.1f}"),
            ("3-dB frequencies [Hz]", "2487, 2489",
             f"{pp.omega_a / (2 * np.pi):.1f}, {pp.omega_b / (2 * np.pi):.1f}", "", ""),
            ("viscous damping ratio", "4.0404e-04", fmt(pp.damping_ratio),
             fmt(cf_.damping_ratio), fmt(res.damping_ratios[i])),
            ("structural loss factor", "8.0808e-04", fmt(pp.loss_factor),
             fmt(cf_.loss_factor), fmt(2 * res.damping_ratios[i])),
            ("peak magnitude [dB re 1 m/N]", "-189.5", f"{pp.peak_db:.1f}", "", ""),
            ("modal constant [1/kg]", "936,540 (no unit)", fmt(pp.modal_constant), "", ""),
        ]
        data += [
            ("damped_pole_frequency_hz", 2475.0, pp.natural_frequency_hz,
             cf_.natural_frequency_hz, fr),
            ("half_power_lower_hz", 2487.0, pp.omega_a / (2 * np.pi), None, None),
            ("half_power_upper_hz", 2489.0, pp.omega_b / (2 * np.pi), None, None),
            ("viscous_damping_ratio", 4.0404e-4, pp.damping_ratio, cf_.damping_ratio,
             res.damping_ratios[i]),
            ("structural_loss_factor", 8.0808e-4, pp.loss_factor, cf_.loss_factor,
             2 * res.damping_ratios[i]),
            ("peak_db_re_1_m_per_n", -189.5, pp.peak_db, None, None),
            ("modal_constant_per_kg", 936540.0, pp.modal_constant, None, None),
        ]
        fig, ax = plt.subplots(figsize=(6, 3.5))
        plot.peak_picking_plot(pp, ax=ax)
        doc.figure("fig3_peak_picking", png(fig),
                   f"Peak picking on the receptance delta/F1 around {fr:.0f} Hz.")
    doc.table(Table("table4_peak_picking",
                    ("quantity", "paper", "peak picking", "circle fit", "eigenvalues"),
                    tuple(rows),
                    caption="Table 4: damping of the oscillatory mode of the baseline.",
                    data=(("quantity", "paper", "peak_picking", "circle_fit", "eigenvalues"),
                          tuple(data))))
    doc.bullets([
        "The paper's Table 4 is internally inconsistent: its 'structural' 8.0808e-4 is "
        "(2489 - 2487)/2475 and its 'viscous' half of it; 3-dB points 2 Hz apart cannot "
        "come from the printed damping, which makes the bearing modes overdamped.",
        "Damping ratio 0.012 (Sec. 4) and 4.04e-4 (Table 4) of the resonant mode: "
        + ("hold" if any(abs(res.damping_ratios[i] - z) <= 0.2 * z
                         for i in osc for z in PAPER_DAMPING) else "do not hold")
        + " (within 20 %) in our model, whose resonant mode has zeta = "
        + ", ".join(f"{res.damping_ratios[i]:.3f}" for i in osc) + ".",
    ])


def section_itd(doc: Document, *, quick: bool, png: Callable = _png) -> None:
    """Fig. 10 and the ITD frequencies: free response from a unit y1 displacement."""
    import control as ct

    from .. import plot
    from ..gearbox import STATE_NAMES
    from ..identification import itd
    from ..modal import modal_analysis

    box = paper_box()
    res = modal_analysis(box)
    sys = box.statespace()
    fs = 100e3
    t = np.arange(0, 6e-3, 1 / fs)
    x0 = np.zeros(len(STATE_NAMES))
    x0[STATE_NAMES.index("y1")] = 1.0
    free = ct.initial_response(sys, t, x0)
    ident = itd(free, outputs=["y1", "y2", "theta1", "theta2", "theta_m", "theta_b"],
                model_order=24, delay=2)
    # a free response y_k = C A^k x0 is the impulse response of (A, x0, C): Markov
    # parameters h_0 = 0, h_{k+1} = y_k
    y = np.asarray(free.outputs[:6])
    markov = np.concatenate([np.zeros((6, 1, 1)), y[:, None, :]], axis=2)
    era, _ = ct.eigensys_realization(markov, 6, dt=1 / fs)
    era_poles = np.log(np.linalg.eigvals(era.A).astype(complex)) * fs
    era_osc = era_poles[era_poles.imag > 1e-6 * np.abs(era_poles)]
    era_hz = np.abs(era_osc) / (2 * np.pi)
    era_zeta = -era_osc.real / np.abs(era_osc)
    doc.heading("ITD: free response and identified frequencies")
    doc.para(
        "Free response of the baseline (constant mean mesh stiffness) from a unit y1 "
        "displacement (the paper's initial condition, with the 12-entry state), sampled at "
        f"{fs / 1e3:.0f} kHz for {t[-1] * 1e3:.0f} ms; ITD with 24 pseudo-channels and MCF, "
        "against python-control's eigensys_realization (ERA, order 6) on the same data. "
        "The frequencies are damped pole frequencies |s|/(2 pi): compare Table 3's "
        "damped-pole column, not its undamped one."
    )
    rows = [("paper (Sec. 4)", "1498, 2476, 3795", "")]
    rows.append(("eigenvalues (damped)", ", ".join(
        f"{res.pole_frequencies_hz[i]:.2f}" for i in np.flatnonzero(res.oscillatory)),
        ", ".join(f"{res.damping_ratios[i]:.4f}" for i in np.flatnonzero(res.oscillatory))))
    rows.append(("ITD", ", ".join(f"{f:.2f}" for f in ident.natural_frequencies_hz),
                 ", ".join(f"{z:.4f}" for z in ident.damping_ratios)))
    rows.append(("ERA", ", ".join(f"{f:.2f}" for f in era_hz),
                 ", ".join(f"{z:.4f}" for z in era_zeta)))
    osc_idx = np.flatnonzero(res.oscillatory)
    data = (
        [("paper", f, None) for f in PAPER_ITD_HZ]
        + [("eigenvalues", res.pole_frequencies_hz[i], res.damping_ratios[i]) for i in osc_idx]
        + [("itd", f, z) for f, z in zip(ident.natural_frequencies_hz, ident.damping_ratios,
                                          strict=True)]
        + [("era", f, z) for f, z in zip(era_hz, era_zeta, strict=True)]
    )
    doc.table(Table("itd_frequencies", ("method", "damped frequencies [Hz]", "damping ratios"),
                    tuple(rows),
                    caption="Damped frequencies identified from the free response.",
                    data=(("method", "damped_frequency_hz", "damping_ratio"), tuple(data))))
    osc_hz = res.pole_frequencies_hz[res.oscillatory]
    agree = ident.natural_frequencies_hz.size == osc_hz.size and np.allclose(
        np.sort(ident.natural_frequencies_hz), np.sort(osc_hz), rtol=5e-3)
    found = [f for f in PAPER_ITD_HZ
             if np.any(np.abs(ident.natural_frequencies_hz - f) <= 0.01 * f)]
    doc.bullets([
        "ITD against the damped eigenvalues: "
        + ("agree within 0.5 %" if agree else "differ")
        + "; ITD sees only oscillatory modes, the overdamped ones decay without "
        "oscillating.",
        "The paper's ITD frequencies 1498, 2476, 3795 Hz: "
        + (f"{found} found within 1 %" if found else "none found within 1 %")
        + " in our model.",
    ])
    fig = plot.free_response_plot(free, outputs=["y1", "y2"]).figure
    doc.figure("fig10_free_response", png(fig),
               "Free response to a unit y1 displacement: displacement, velocity, acceleration.")


PAPER_CITATION = (
    "Dynamic simulation framework for single-tooth crack detection in spur gearboxes "
    "(the paper whose Tables 3-7 and Figures 2-10 this report regenerates)"
)


def provenance(*, quick: bool, jobs: int) -> list[str]:
    """What made the report: the paper, the software versions, the seed, the command.

    Examples
    --------
    >>> from gearctrl.report.paper import provenance
    >>> provenance(quick=True, jobs=2)[-1]  # doctest: +NORMALIZE_WHITESPACE
    'Command: gearctrl reproduce --quick --jobs 2
     (Python: gearctrl.report.reproduce(quick=True, jobs=2))'
    """
    import control
    import scipy

    from .._version import __version__

    flags = (" --quick" if quick else "") + (f" --jobs {jobs}" if jobs > 1 else "")
    args = ", ".join(a for a in ("quick=True" if quick else "",
                                 f"jobs={jobs}" if jobs > 1 else "") if a)
    return [
        f"Paper: {PAPER_CITATION}.",
        f"Software: gearctrl {__version__}, python-control {control.__version__}, "
        f"numpy {np.__version__}, scipy {scipy.__version__}.",
        f"Seed: {SEED} for every study (per-case seeds from it and a hash of each case).",
        f"Command: gearctrl reproduce{flags} "
        f"(Python: gearctrl.report.reproduce({args}))",
    ]


def _announce(i: int, n: int, section: Callable[..., None], enabled: bool) -> None:
    """``[i/n] <first line of the section's docstring>`` on stderr, when ``enabled``."""
    if enabled:
        title = (section.__doc__ or section.__name__).strip().splitlines()[0].rstrip(".")
        print(f"[{i}/{n}] {title} ...", file=sys.stderr, flush=True)


SECTIONS: tuple[Callable[..., None], ...] = (
    section_mesh_stiffness,
    section_natural_frequencies,
    section_frf,
    section_peak_picking,
    section_itd,
)
"""The report's model sections, in order (the study sections follow them)."""


def _study_sections() -> tuple[Callable[..., None], ...]:
    # read at call time: the sections stay replaceable on their modules (tests do)
    return (study_section.section_indicators, fault_section.section_faults,
            crack_model_section.section_crack_model)


def reproduce(
    out_dir: str | Path = "reproduce_out", *, quick: bool = False, jobs: int = 1,
    progress: bool = True,
) -> list[Path]:
    """Regenerate the paper's tables and figures into ``out_dir``.

    Writes ``report.md``, ``report.html`` (figures embedded), one CSV per table and one
    PNG per figure, and returns the paths written. The folder is checked to be
    writable before any work; every file is written atomically, the tables at the end
    of their section, the figures then too (or, drawn by workers, at the first section
    end after they are drawn); the studies keep their finished cases in
    ``studies.sqlite`` there, so a rerun after an interruption resumes; and
    ``manifest.json``, written last, states the run mode, the gearctrl version, the
    tooth model and the files of this run (files of an earlier run that this one does
    not write are removed).

    Parameters
    ----------
    out_dir : str or Path
    quick : bool
        Coarser grids and fewer realisations (for tests and a first look).
    jobs : int
        Worker processes for the studies, which also draw the figures while the
        sections compute on (1 = serial; the files do not depend on it).
    progress : bool
        Print a line per section on stderr and show a labelled progress bar per study
        (on a terminal).

    Returns
    -------
    list of pathlib.Path
        The files written: the tables (CSV), the figures (PNG), ``report.md``,
        ``report.html`` and ``manifest.json``.

    Raises
    ------
    OSError
        If ``out_dir`` cannot be created or written (before any work).
    KeyboardInterrupt
        Passed on; the finished cases stay in the store and the finished sections'
        files are whole.

    Examples
    --------
    >>> import tempfile
    >>> from gearctrl.report import reproduce
    >>> with tempfile.TemporaryDirectory() as out:  # doctest: +SKIP
    ...     paths = reproduce(out, quick=True, progress=False)  # about 10 s, not in CI
    ...     sorted(p.name for p in paths)[:3]
    ['dwt_levels.csv', 'fig10_free_response.png', 'fig2_mode_shapes.png']
    """
    import matplotlib

    from .._validate import check_bool, check_integer, check_path
    from .._version import __version__

    check_path("out_dir", out_dir)
    quick = check_bool("quick", quick)
    progress = check_bool("progress", progress)
    check_integer("jobs", jobs, minimum=1)
    # fail before any work: a folder that cannot be written used to fail after the
    # whole computation, with a traceback
    out = check_writable(out_dir)
    previous = _read_manifest(out)
    matplotlib.use("Agg")
    mode = "quick" if quick else "default"
    doc = Document("gearctrl: reproduction of the paper's tables and figures")
    doc.para(
        "Model: the paper's gearbox with the verified corrections listed in the "
        "documentation's model page, section 'The paper's errata and our corrections' "
        "(preset baseline); paper_printed where the printed values are needed. "
        f"{MESH_MODEL_NOTE}. "
        f"Run mode: {mode}."
    )
    doc.para(crack_depth_note())
    doc.bullets(provenance(quick=quick, jobs=jobs))
    # one line per section on stderr: the report takes 30-75 s, and the model sections
    # have no natural progress bar (the studies add their own labelled bars)
    study_sections = _study_sections()
    n_sections = len(SECTIONS) + len(study_sections)
    # the studies keep their finished cases beside the report: a rerun after Ctrl-C
    # computes only the missing ones (quick and default cases have different keys), and
    # the fault study takes the healthy and root-crack cases of Tables 5-6 from it
    store = out / STORE_NAME

    def sections(executor) -> list[Path]:
        # with workers, they also draw the figures while this process computes on
        render = _png if executor is None else png_in(executor)
        for i, section in enumerate(SECTIONS, start=1):
            _announce(i, n_sections, section, progress)
            section(doc, quick=quick, png=render)
            doc.flush(out)  # whole files of every finished section
        for i, section in enumerate(study_sections, start=len(SECTIONS) + 1):
            _announce(i, n_sections, section, progress)
            section(doc, quick=quick, executor=executor, png=render, progress=progress,
                    store=store)
            doc.flush(out)
        return doc.write(out)

    if jobs > 1:
        import concurrent.futures as cf

        with cf.ProcessPoolExecutor(max_workers=jobs) as pool:
            paths = sections(pool)
    else:
        paths = sections(None)
    names = sorted({p.name for p in paths})
    # files of an earlier run (say, a default run before this quick one) that this run
    # does not write would be mixed into its output: the old manifest says which
    for stale in sorted(set(previous) - set(names)):
        if not stale.startswith((".", "/")) and "/" not in stale and stale != STORE_NAME:
            (out / stale).unlink(missing_ok=True)
    manifest = {
        "gearctrl": __version__,
        "mode": mode,
        "mesh_model": PAPER_MESH_MODEL,
        "store": STORE_NAME,
        "files": names,
    }
    paths.append(atomic_write(out / MANIFEST_NAME, json.dumps(manifest, indent=2) + "\n"))
    return paths


STORE_NAME = "studies.sqlite"
"""The study store of ``reproduce`` in its output folder (finished cases)."""

MANIFEST_NAME = "manifest.json"
"""Written last by ``reproduce``: gearctrl version, run mode, tooth model, files."""


def _read_manifest(out: Path) -> list[str]:
    """The files an earlier run listed in its manifest (none if absent or unreadable)."""
    try:
        files = json.loads((out / MANIFEST_NAME).read_text(encoding="utf-8"))["files"]
    except (OSError, ValueError, KeyError, TypeError):
        return []
    return [f for f in files if isinstance(f, str)] if isinstance(files, list) else []


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, Callable...)
    return list(__all__)
