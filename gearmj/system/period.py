"""The common period of the meshes of a train (DESIGN.md: shooting, Floquet and HBM need one).

Each mesh law repeats once per mesh cycle. Mesh k has the frequency z_pk Omega_k / 2 pi, and every shaft speed
is the drive speed times a ratio of tooth counts, so f_k / f_1 is a fraction: the meshes repeat together after
T = m t_1 with m the least common multiple of the reduced denominators of f_k / f_1; mesh k then completes
n_k = m f_k / f_1 cycles in T (31 and 28 for the two-stage reduction: one turn of the intermediate shaft over
gcd(31, 28)). Without tooth-to-tooth errors this is shorter than the hunting period of the gear pairs; with them a
mesh law repeats after its error period (gearmj.system.errors) and T is a whole number of those.
"""

from __future__ import annotations

import math
from fractions import Fraction

from gearmj.model.planetary import mesh_frequency_ratio, speed_ratio
from gearmj.model.train import GearTrain
from gearmj.system.model import Period

#: longest common period, in cycles of the first mesh, that shooting and HBM take on (beyond it: time domain)
MAX_COMMON_CYCLES = 256
#: the same with manufacturing errors, whose law repeats only after the hunting period (775 cycles for 25/31)
MAX_ERROR_CYCLES = 4096


def shaft_speed_ratios(train: GearTrain) -> dict[str, Fraction]:
    """Speed of every shaft over the drive speed, exactly (ratios of tooth counts)."""
    ratios = {train.drive.shaft: Fraction(1)}
    links = [(train.shaft_of(m.pinion).name, train.shaft_of(m.gear).name,
              Fraction(m.pair.pinion.teeth, m.pair.gear.teeth)) for m in train.meshes.values()]
    links += [(*c.shafts, Fraction(1)) for c in train.couplings.values()]
    links += [(*p.forward_shafts, abs(speed_ratio(p.pset.sun.teeth, p.pset.ring.teeth, p.fixed)))
              for p in train.planetary.values()]
    while len(ratios) < len(train.shafts):
        for a, b, ratio in links:
            if a in ratios and b not in ratios:
                ratios[b] = ratios[a] * ratio
            elif b in ratios and a not in ratios:
                ratios[a] = ratios[b] / ratio
    return ratios


def mesh_frequencies(train: GearTrain) -> list[tuple[str, Fraction]]:
    """Every mesh of the system in its order (the train's meshes, then per planetary set and planet its sun-planet and
    ring-planet mesh) with its frequency over the drive speed in revolutions per second, exactly."""
    ratios = shaft_speed_ratios(train)
    result = [(name, m.pair.pinion.teeth * ratios[train.shaft_of(m.pinion).name]) for name, m in train.meshes.items()]
    for name, part in train.planetary.items():
        pset = part.pset
        frequency = mesh_frequency_ratio(pset.sun.teeth, pset.ring.teeth, part.fixed) * ratios[part.forward_shafts[0]]
        result += [(f"{name}_{central}_planet{n + 1}", frequency) for n in range(part.planets)
                   for central in ("sun", "ring")]
    return result


def common_period(train: GearTrain, first_period: float, repeats: tuple[int, ...] | None = None) -> Period:
    """T and the cycles of each mesh in it (``first_period``: the mesh period of the first mesh, s), or
    ``Period(None, ...)`` with the reason when T exceeds :data:`MAX_COMMON_CYCLES` cycles of the first mesh.

    ``repeats``: the mesh cycles after which each mesh law repeats (1; with manufacturing errors their period, up to
    the hunting period lcm(z_p, z_g)): T then holds a whole number of those in every mesh, and the limit is
    :data:`MAX_ERROR_CYCLES` (shooting over T stays affordable; HBM over it does not, see gearmj.lumped.sweep)."""
    frequency = mesh_frequencies(train)
    repeats = (1,) * len(frequency) if repeats is None else repeats
    relative = [f / frequency[0][1] for _, f in frequency]
    multiple = math.lcm(*((r / n).denominator for r, n in zip(relative, repeats)))
    coefficients = math.lcm(*(r.denominator for r in relative))  # the period of K(t), C(t): divides T
    cycles = tuple(int(multiple * r) for r in relative)
    limit = MAX_COMMON_CYCLES if max(repeats) == 1 else MAX_ERROR_CYCLES
    if multiple > limit:
        names = ", ".join(f"{name}: {n}" for (name, _), n in zip(frequency, cycles))
        what = ("the meshes repeat together" if max(repeats) == 1 else
                "with their manufacturing errors the meshes repeat")
        return Period(None, cycles, f"{what} only after {multiple} cycles of mesh {frequency[0][0]!r} ({names}), "
                                    f"more than {limit}")
    return Period(multiple * first_period, cycles, repeats=multiple // coefficients)
