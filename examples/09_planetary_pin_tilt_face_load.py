"""A helical planetary set's face load against its planet pins' tilting stiffness (the bundled planetary_helical).

Each planet of a single-helical set carries two opposite axial mesh forces, a couple that tilts it on its pin. A
soft pin lets the planet tilt until the load along each face runs from overloaded at one end to pulling at the
other (the linear 12-DOF law lets it pull; real teeth lift). gearmj's face check evaluates the load per unit
contact-line length at the ends of every contact line (:mod:`gearmj.system.helical_set_faces`). This script sweeps
the pins' tilting stiffness and plots the static face load factor (largest / mean line load, ISO 6336-1's K_Hbeta read
off the linear law) and the smallest line load, marking where part of the faces would pull.

Check (independent of the face code): pins rigid in tilt take the whole couple, so every contact line carries the
uniform load N(t) / L(t) -- the mesh's normal load over its contact lines' total length (He 6.9) -- and the face
load factor is max(N/L) / mean(N/L) over the mesh cycle, from the geometry and the normal loads alone (1e-6).
"""

import numpy as np
from _example import agree, figure, options, save

from gearmj.bundled import model_path
from gearmj.model.loader import load_train
from gearmj.system import compile_system, static_state
from gearmj.system.helical_set_faces import line_roll, static_face_loads


def face(tilt: float) -> tuple[dict, object, np.ndarray]:
    """The static face loads of the bundled set with pins of ``tilt`` N m/rad, its system and static state."""
    train = load_train(model_path("planetary_helical"), [f'planetary.stage.planet.tilt_stiffness="{tilt:g} N*m/rad"'])
    system = compile_system(train, 12)
    q = static_state(system).q
    return static_face_loads(system, q)["stage"], system, q


def uniform_factor(system, q: np.ndarray) -> float:
    """max / mean of N(t) / L(t) over every mesh and table sample (the uniform line load of rigid pins)."""
    record = system.planetary[0]
    direction = record.part.pset.operating.direction
    loads = []
    for name, law in record.line_laws.items():
        rows = record.normal_rows[name][0]
        geometry, roll = line_roll(record, law, np.arange(len(rows)) / len(rows), direction)
        loads.append((rows @ q) / geometry.contact_lines(roll).length.sum(axis=0))
    loads = np.concatenate(loads)
    return float(loads.max() / np.mean([row.mean() for row in np.split(loads, len(record.line_laws))]))


def main() -> None:
    args = options(__doc__)
    stiffnesses = np.logspace(3, 8, 6 if args.quick else 16)
    results = [face(k)[0] for k in stiffnesses]
    factor = np.array([r["face_load_factor"] for r in results])
    lowest = np.array([r["min_line_load_n_per_m"] for r in results])
    for k, f, low in zip(stiffnesses, factor, lowest):
        print(f"pin tilt stiffness {k:9.3g} N m/rad: face load factor {f:6.3f}, smallest line load {low:11.4g} N/m"
              + ("  (part of the faces would pull)" if low < 0 else ""))
    rigid, system, q = face(1e12)
    expected = uniform_factor(system, q)
    print(f"rigid pins: face load factor {rigid['face_load_factor']:.6f}, max/mean of N/L {expected:.6f}")
    agree("rigid pins: face load factor vs the uniform line load N/L (independent)",
          abs(rigid["face_load_factor"] / expected - 1), 1e-6)

    fig, axes = figure(1, 2)
    axes[0, 0].semilogx(stiffnesses, factor, "o-")
    axes[0, 0].axhline(2.0, color="0.5", ls="--", label="K_Hbeta = 2: partial contact (ISO 6336-1)")
    axes[0, 0].set(xlabel="planet pin tilting stiffness (N m/rad)", ylabel="face load factor (largest / mean)",
                   title="planetary_helical: static face load")
    axes[0, 0].legend(fontsize=8)
    axes[0, 1].semilogx(stiffnesses, lowest / 1e3, "o-")
    axes[0, 1].axhline(0.0, color="0.5", ls="--")
    axes[0, 1].set(xlabel="planet pin tilting stiffness (N m/rad)", ylabel="smallest line load (kN/m)",
                   title="below zero: the linear law lets part of a face pull")
    save(fig, args, __file__)


if __name__ == "__main__":
    main()
