"""How much the crack model moves the detection claims: one small study, two crack models.

The same root cracks on pinion tooth 0 of the 20/30 pair at 30 Hz (the pair and speed of
Tables 5-6, the paper's tooth model) are simulated with the section rule of the paper
(``crack_model="section"``) and with the crack compliance from fracture mechanics
(``crack_model="fracture"``, :func:`gearctrl.mesh_stiffness`); every crack depth and SNR
gets the same noise under both models (one seed per depth and SNR, not per model), so
the tables differ only by the crack model. For each indicator the table gives the
detection AUC at 0.1 q1 and the smallest crack detected at 5 % false alarms under both.
The study is kept small (:data:`PLAN`): a few seconds in ``gearctrl reproduce``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..indicators import window_features
from ..mesh import Crack, mesh_stiffness
from ..presets import configuration
from ..signals import averaged_noise, tsa
from ..simulation import points_per_revolution, steady_revolution
from .basis import SEED, paper_box
from .document import Document, Table, fmt
from .study_section import INDICATORS

__all__ = ["PLAN", "CrackModelPlan", "crack_model_study", "section_crack_model"]


@dataclass(frozen=True)
class CrackModelPlan:
    """The set-up of the crack-model comparison."""

    crack_fractions: tuple[float, ...]
    """Crack depths as fractions of q1 (the healthy gear is added)."""
    snr_db: tuple[float, ...]
    realizations: int
    revolutions: int
    dwt_level: int
    """The DWT-RMS level shown (the paper's)."""


PLAN = CrackModelPlan(crack_fractions=(0.1, 0.2, 0.4, 0.6, 0.8, 1.0), snr_db=(10.0, 0.0),
                      realizations=20, revolutions=10, dwt_level=4)
"""Six depths, two SNRs, 20 realisations of 10 revolutions; the same in quick mode."""

CRACK_MODELS = ("section", "fracture")
FALSE_ALARM = 0.05
AUC_FRACTION = 0.1
_STREAM = 0xC4AC  # the noise streams of this study, apart from the others' seeds


def crack_model_study(plan: CrackModelPlan = PLAN, *, seed: int | None = None) -> dict:
    """The indicator values of every crack model, depth, SNR and realisation.

    Returns ``{"values": {(model, fraction, snr, indicator): array (realisations,)},
    "stiffness": {(model, fraction): smallest mesh-stiffness ratio to healthy},
    "q1": q1 [m], "box": the gearbox}``; fraction 0 is the healthy gear (one for both).
    """
    seed = SEED if seed is None else seed
    box = paper_box(configuration(20, 30, input_speed=30.0))
    pair = box.pair
    q1 = Crack.centre_line_depth(pair)
    n = points_per_revolution(pair.n_pinion)
    fs = n * box.input_speed
    indicators = [i for i in INDICATORS if i != "dwt_rms"] + ["dwt_rms"]
    healthy_k = mesh_stiffness(pair, model=box.mesh_model)
    cases = [(None, 0.0)] + [(m, f) for m in CRACK_MODELS for f in plan.crack_fractions]
    values, stiffness = {}, {}
    for model, frac in cases:
        crack = None if frac == 0.0 else Crack(frac * q1)
        k = mesh_stiffness(pair, crack=crack, model=box.mesh_model, crack_model=model)
        if crack is not None:
            stiffness[(model, frac)] = float(np.min(k.stiffness / healthy_k.stiffness))
        one_rev = steady_revolution(box, k, ("y1_ddot",), n, 4)[0]
        record = np.tile(one_rev, plan.revolutions)
        record_avg = tsa(record, fs, box.input_speed, points_per_revolution=n).signal
        depth_index = 0 if frac == 0.0 else 1 + plan.crack_fractions.index(frac)
        for j, snr in enumerate(plan.snr_db):
            # the noise of a depth and SNR, whatever the crack model: a paired comparison;
            # the average of the noisy record drawn as the studies draw it
            rng = np.random.default_rng(np.random.SeedSequence([seed, _STREAM, depth_index, j]))
            avg = record_avg + averaged_noise(record, snr, plan.revolutions, rng=rng,
                                              realizations=plan.realizations)
            feats = window_features(avg, pair.n_pinion, indicators=indicators, tooth=0,
                                    cycles=3.0, dwt_levels=[plan.dwt_level])
            for name, v in feats.items():
                ind = name.split("@")[0]
                for m in (CRACK_MODELS if model is None else (model,)):
                    values[(m, frac, snr, ind)] = np.asarray(v, dtype=float).reshape(-1)
    return {"values": values, "stiffness": stiffness, "q1": q1, "box": box,
            "indicators": indicators}


def _detection(res: dict, plan: CrackModelPlan, model: str, snr: float,
               ind: str) -> tuple[float, float | None, str]:
    """(AUC at 0.1 q1 oriented as the alarm, smallest detected fraction, direction)."""
    from ..metrics import detection_auc, smallest_detected

    v = res["values"]
    healthy = v[(model, 0.0, snr, ind)]
    damaged = np.stack([v[(model, f, snr, ind)] for f in plan.crack_fractions], axis=1)
    det = smallest_detected(list(plan.crack_fractions), healthy, damaged,
                            false_alarm=FALSE_ALARM)
    auc = float(detection_auc(healthy, v[(model, AUC_FRACTION, snr, ind)][:, None])[0])
    if det.direction == "decreasing":
        auc = 1.0 - auc
    return auc, det.smallest_level, det.direction


def section_crack_model(doc: Document, *, quick: bool, executor=None, png: Callable,
                        progress: bool = True, store=None) -> None:
    """The crack model: detection under the section rule and the fracture model.

    The arguments are those of the report's other study sections; the study is small
    and runs here, serially, in the same way in quick and default mode.
    """
    from .study_section import SEED

    plan = PLAN
    res = crack_model_study(plan)
    q1 = res["q1"]
    doc.heading("Crack model: section rule against fracture mechanics")
    doc.para(
        "Every detection number of this report rests on how much a root crack softens "
        "the mesh. The paper's section rule (Tian 2004) gives much less than a "
        "plane-stress finite-element model of the cracked tooth (on the 20-tooth pinion "
        "at 0.5 q1 from almost nothing at the first contact to 0.6 of FE's drop at the "
        "tip); the "
        "library's default crack model, 'fracture', adds the crack's own compliance from "
        "fracture mechanics and comes within 10 % of FE's drop on this pinion for 0.5-1.0 "
        "q1 at 45 deg (within 24 % at 0.25 q1; docs: mesh stiffness). One small "
        "study shows how much that moves the claims: root cracks at 45 deg on pinion "
        "tooth 0 of the 20/30 pair at "
        "30 Hz, the paper's tooth model, depths "
        + ", ".join(f"{f:g}" for f in plan.crack_fractions)
        + f" x q1 (q1 = {q1 * 1e3:.3f} mm) and healthy, {plan.revolutions} revolutions "
        f"averaged, {plan.realizations} noise realisations for each depth and SNR (a "
        "study of its own, not the set-up of Tables 5-6), SNR "
        + ", ".join(f"{s:g}" for s in plan.snr_db)
        + f" dB, seed {SEED}. Each depth and SNR has the same noise under both crack "
        "models. AUC: 0.1 q1 against healthy, oriented as the alarm (0.5 = no "
        "separation); detected: the smallest depth from which every deeper crack is in "
        f"alarm in at least half the realisations at {FALSE_ALARM:.0%} false alarms."
    )
    stiff = res["stiffness"]
    doc.table(Table(
        "crack_model_stiffness",
        ("crack depth [q1]", "section: min k / k_healthy", "fracture: min k / k_healthy"),
        tuple((f"{f:g}", fmt(stiff[("section", f)], 4, fixed=True),
               fmt(stiff[("fracture", f)], 4, fixed=True)) for f in plan.crack_fractions),
        caption="The smallest mesh-stiffness ratio to healthy over the revolution, 20/30 "
                "pair, paper's tooth model.",
        data=(("crack_fraction", "section_min_ratio", "fracture_min_ratio"),
              tuple((f, stiff[("section", f)], stiff[("fracture", f)])
                    for f in plan.crack_fractions)),
    ))
    header = ["indicator"]
    for snr in plan.snr_db:
        header += [f"{snr:g} dB: AUC section", f"{snr:g} dB: AUC fracture",
                   f"{snr:g} dB: detected section", f"{snr:g} dB: detected fracture"]
    rows, data, moved = [], [], []
    for ind in res["indicators"]:
        name = ind + (f" (level {plan.dwt_level})" if ind == "dwt_rms" else "")
        cells = [name]
        for snr in plan.snr_db:
            out = {m: _detection(res, plan, m, snr, ind) for m in CRACK_MODELS}
            cells += [fmt(out[m][0], 2, fixed=True) for m in CRACK_MODELS]
            cells += ["none" if out[m][1] is None else f"{out[m][1]:g} q1"
                      for m in CRACK_MODELS]
            for m in CRACK_MODELS:
                data.append((ind, snr, m, out[m][0], out[m][1], out[m][2]))
            if out["section"][1] != out["fracture"][1]:
                moved.append(f"{name} at {snr:g} dB")
        rows.append(tuple(cells))
    doc.table(Table(
        "crack_model_detection", tuple(header), tuple(rows),
        caption="Detection AUC at 0.1 q1 and smallest detected crack per indicator, "
                "section rule against fracture model, same noise.",
        data=(("indicator", "snr_db", "crack_model", "auc_0p1_q1",
               "smallest_detected_q1", "direction"), tuple(data)),
    ))
    softer = [f for f in plan.crack_fractions
              if stiff[("fracture", f)] < stiff[("section", f)]]
    doc.bullets([
        "The fracture model softens the mesh more than the section rule at "
        + (f"{len(softer)} of {len(plan.crack_fractions)} depths" if softer
           else "none of the depths")
        + " (first table); the smallest detected crack moves for "
        + (", ".join(moved) if moved else "no indicator") + ".",
        "The paper's tables above keep the section rule, the paper's model.",
    ])


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ...)
    return list(__all__)
