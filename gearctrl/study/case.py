"""One simulated case: a gearbox at its speed, a crack (or none) and the case options.

Both :mod:`gearctrl.study` and :mod:`gearctrl.datasets` sweep configurations, speeds and
crack depths. Each point of the sweep is a :class:`Case`: a typed, frozen object that
carries the :class:`~gearctrl.Gearbox`, the :class:`~gearctrl.Crack` itself (its tooth
included) and the options that define what is computed. It travels as itself to the
workers (it pickles); it becomes JSON only at the boundary where a text form is needed:
the key of the result store and the hash behind the case's seed
(:meth:`Case.to_json`, :meth:`Case.from_json`).
"""

from __future__ import annotations

import dataclasses
import functools
import types
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from .._validate import check_integer
from ..gear import GearPair
from ..gearbox import Gearbox
from ..mesh import Crack, MeshStiffness, mesh_stiffness
from ..mesh.faults import check_faults, fault_from_dict, fault_to_dict
from .store import canonical_json, case_key

__all__ = [
    "Case",
    "CASE_SCHEMA",
    "as_gearbox",
    "as_gearboxes",
    "seed_int",
    "gearbox_to_dict",
    "gearbox_from_dict",
    "case_seed_sequence",
]

CASE_SCHEMA = 2
"""Version of the JSON form of a :class:`Case` (2: the crack's tooth is part of it)."""


def _label(box: Gearbox) -> str:
    return f"{box.pair.n_pinion}/{box.pair.n_gear}"


@dataclass(frozen=True, eq=False)
class Case:
    """One case of a sweep: a gearbox at its input speed, a crack and the case options.

    Parameters
    ----------
    gearbox : Gearbox
        The gearbox, at the case's input speed.
    crack : Crack or None
        The root crack (depth, angle and tooth), or None for a healthy pinion.
    options : mapping, optional
        JSON-able options of what is computed for the case (sampling, noise, ...): they
        are part of its identity (store key, seed).
    faults : tuple of tooth faults (Crack, Spall, ToothBreakage, ...), optional
        Further tooth faults acting with ``crack`` (keyword only; see
        :func:`gearctrl.mesh_stiffness`). A case without them keeps the JSON form, store
        key and seed it had before faults existed.

    Examples
    --------
    >>> import gearctrl as gc
    >>> from gearctrl.study import Case
    >>> box = gc.configuration(20, 30)
    >>> case = Case(box, gc.Crack(1e-3, tooth=4), {"revolutions": 5})
    >>> again = Case.from_json(case.to_json())
    >>> again.crack.tooth, again.gearbox == box, again.options["revolutions"]
    (4, True, 5)
    >>> again.key == case.key  # the store key and the seed survive the round trip
    True
    """

    gearbox: Gearbox
    crack: Crack | None = None
    options: Mapping[str, object] = field(default_factory=dict)
    # faults besides the crack
    faults: tuple = field(default=(), kw_only=True)

    def __post_init__(self) -> None:
        if not isinstance(self.gearbox, Gearbox):
            raise TypeError(f"gearbox must be a Gearbox, got {type(self.gearbox).__name__}")
        if self.crack is not None:
            if not isinstance(self.crack, Crack):
                raise TypeError(f"crack must be a Crack or None, got {self.crack!r}")
            self.crack.check_fits(self.gearbox.pair)
        # every fault checked against the pair, one of each kind per tooth
        faults = tuple(self.faults)
        check_faults(self.gearbox.pair, self.crack, faults)
        object.__setattr__(self, "faults", faults)
        # a read-only copy: the options are part of the case's identity
        object.__setattr__(self, "options", types.MappingProxyType(dict(self.options)))

    def __reduce__(self) -> tuple:
        # the read-only options view does not pickle; a process pool needs the case
        if self.faults:  # only when present: crack-only keys and seeds stay as they were
            return (functools.partial(type(self), faults=self.faults),
                    (self.gearbox, self.crack, dict(self.options)))
        return (type(self), (self.gearbox, self.crack, dict(self.options)))

    @property
    def label(self) -> str:
        """``"n_pinion/n_gear"``, the configuration's name in tables."""
        return _label(self.gearbox)

    @property
    def crack_depth(self) -> float:
        """[m] Crack depth, 0 for a healthy pinion."""
        return 0.0 if self.crack is None else self.crack.depth

    def mesh_stiffness(self) -> MeshStiffness:
        """The mesh stiffness curve of this case's pair and faults (the gearbox's model)."""
        return mesh_stiffness(self.gearbox.pair, crack=self.crack, faults=self.faults or None,
                              model=self.gearbox.mesh_model)

    def to_json(self) -> dict[str, object]:
        """The JSON-able form: what the store keys and the seeds hash."""
        crack = None if self.crack is None else {
            "depth_m": self.crack.depth, "angle_deg": self.crack.angle,
            "tooth": self.crack.tooth,
        }
        # a gear-side or part-width crack keys its own cases; the through-width
        # pinion crack keeps its JSON (and so its store keys and seeds)
        if crack is not None and self.crack.wheel != "pinion":
            crack["wheel"] = self.crack.wheel
        if crack is not None and self.crack.width is not None:
            crack["width_m"] = self.crack.width
        out = {
            "schema": CASE_SCHEMA,
            "gearbox": gearbox_to_dict(self.gearbox),
            "configuration": self.label,
            "crack": crack,
            "options": dict(self.options),
        }
        if self.faults:  # only then, so older cases keep their keys
            out["faults"] = [fault_to_dict(f) for f in self.faults]
        return out

    @classmethod
    def from_json(cls, data: Mapping[str, object]) -> Case:
        """The inverse of :meth:`to_json`."""
        if data.get("schema") != CASE_SCHEMA:
            raise ValueError(
                f"case schema {data.get('schema')!r} is not {CASE_SCHEMA}; rerun the case"
            )
        c = data["crack"]
        crack = None if c is None else Crack(c["depth_m"], angle=c["angle_deg"],
                                             tooth=c["tooth"],
                                             wheel=c.get("wheel", "pinion"),
                                             width=c.get("width_m"))
        faults = tuple(fault_from_dict(f) for f in data.get("faults", ()))
        return cls(gearbox_from_dict(data["gearbox"]), crack, dict(data["options"]),
                   faults=faults)

    def __repr__(self) -> str:
        # one line: the study's options run to dozens of keys, the key names the rest
        faults = ([self.crack] if self.crack is not None else []) + list(self.faults)
        what = ", ".join(repr(f) for f in faults) or "healthy"
        return (f"Case({self.label} at {self.gearbox.input_speed:g} Hz, {what}; "
                f"{len(self.options)} options, key {self.key[:12]})")

    @property
    def key(self) -> str:
        """SHA-256 hex digest of the canonical JSON form (:func:`case_key`)."""
        return case_key(self.to_json())

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Case):
            return NotImplemented
        return canonical_json(self.to_json()) == canonical_json(other.to_json())

    def __hash__(self) -> int:
        return hash(self.key)


def as_gearbox(cfg: object) -> Gearbox:
    """A Gearbox as given, or the baseline scaled to an ``(n_pinion, n_gear)`` pair."""
    if isinstance(cfg, Gearbox):
        return cfg
    if isinstance(cfg, tuple | list) and len(cfg) == 2:
        from ..presets import configuration

        n1 = check_integer("n_pinion", cfg[0], minimum=1)
        return configuration(n1, check_integer("n_gear", cfg[1], minimum=1))
    raise TypeError(
        f"configurations must hold Gearbox objects or (n_pinion, n_gear) pairs, got {cfg!r}"
    )


def as_gearboxes(configurations: object) -> tuple[Gearbox, ...]:
    """The gearboxes of ``configurations``: an iterable of Gearbox or (n_pinion, n_gear).

    One Gearbox on its own, a string or a number is refused naming the argument (it
    would otherwise fail inside the iteration).
    """
    if isinstance(configurations, Gearbox):
        raise TypeError("configurations must be a list of gearboxes, got one Gearbox: "
                        "pass [box]")
    if isinstance(configurations, str | bytes | Mapping) or not isinstance(
            configurations, Iterable):
        raise TypeError(
            "configurations must be a list of Gearbox or (n_pinion, n_gear) pairs, got "
            f"{configurations!r:.80} ({type(configurations).__name__})")
    return tuple(as_gearbox(c) for c in configurations)


def seed_int(rng: object) -> int:
    """The run seed: an integer >= 0, or one integer drawn from a Generator."""
    if isinstance(rng, np.random.Generator):
        return int(rng.integers(2**63))  # reproducible from the Generator's state
    return check_integer("rng", rng, minimum=0)


def gearbox_to_dict(box: Gearbox) -> dict[str, object]:
    """Every field of a gearbox (and its pair) as a JSON-able dict."""
    out = {f.name: getattr(box, f.name) for f in dataclasses.fields(box) if f.name != "pair"}
    # the default tooth model is left out: the keys and seeds of cases on the default
    # model stay those from before the field existed, so their tables do not change
    if out.get("mesh_model") == "improved":
        del out["mesh_model"]
    out["pair"] = {f.name: getattr(box.pair, f.name) for f in dataclasses.fields(box.pair)}
    return out


def gearbox_from_dict(data: Mapping[str, object]) -> Gearbox:
    """The inverse of :func:`gearbox_to_dict`."""
    data = dict(data)
    pair = dict(data.pop("pair"))
    n1, n2 = pair.pop("n_pinion"), pair.pop("n_gear")
    return Gearbox(pair=GearPair(n1, n2, **pair), **data)


def case_seed_sequence(params: Mapping[str, object], seed: int) -> np.random.SeedSequence:
    """Seed sequence of one case: the run seed and the SHA-256 of the case's parameters.

    Independent of the order cases run in, and adding a case leaves the others' seeds.
    """
    digest = case_key(params)
    words = [int(digest[i : i + 8], 16) for i in range(0, 64, 8)]
    return np.random.SeedSequence([int(seed), *words])


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, Callable...)
    return list(__all__)
