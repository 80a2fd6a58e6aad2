"""Natural modes of the time-averaged Lin & Parker model and their classification (Lin & Parker 1999).

For equally spaced planets every mode is of one of three kinds (Lin & Parker 1999, Sec. 3):

* rotational (multiplicity 1): the central members only rotate, every planet moves identically;
* translational (multiplicity 2): the central members only translate;
* planet (multiplicity N - 3, N >= 4): the central members are at rest.

With the carrier turning (Omega_c != 0) the gyroscopic system M q'' + Omega_c G q' + K q = 0 is solved in
first-order form; the frequencies are |Im lambda| / (2 pi) in the rotating frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from gearmj.planetary.lumped import LumpedPlanetary, averaged_matrices, central_index, gyroscopic_matrix
from gearmj.planetary.reduction import free_basis

KINDS = ("rigid", "rotational", "translational", "planet")
#: frequencies below this fraction of the highest are the rigid-body rotation (numerically zero)
RIGID_FRACTION = 1e-7


@dataclass(frozen=True)
class PlanetaryModes:
    """Natural frequencies (Hz, ascending), mode shapes (columns) and the kind of each mode."""

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    kinds: tuple[str, ...]

    def groups(self, rtol: float = 1e-7) -> list[tuple[float, int, str]]:
        """(frequency Hz, multiplicity, kind) of every distinct frequency."""
        result: list[tuple[float, int, str]] = []
        for f, kind in zip(self.frequencies_hz, self.kinds):
            if result and abs(f - result[-1][0]) <= rtol * max(f, 1.0) and kind == result[-1][2]:
                result[-1] = (result[-1][0], result[-1][1] + 1, kind)
            else:
                result.append((float(f), 1, kind))
        return result


def _central(shape: np.ndarray, axes: tuple[int, ...]) -> np.ndarray:
    return np.array([shape[central_index(m) + a] for m in ("sun", "ring", "carrier") for a in axes])


def mode_kind(shape: np.ndarray, planets: int, tol: float = 1e-6) -> str:
    """Kind of a (real) elastic mode shape by Lin & Parker's definitions (or ``"mixed"``)."""
    scale = np.abs(shape).max()
    translation = np.abs(_central(shape, (0, 1))).max() / scale
    rotation = np.abs(_central(shape, (2,))).max() / scale
    planet_motion = shape[9:].reshape(planets, 3)
    identical = np.abs(planet_motion - planet_motion[0]).max() / scale
    return mode_class(translation, rotation, identical, tol, ("planet", "rotational", "translational"))


def mode_class(translation: float, rotation: float, identical: float, tol: float, kinds: tuple[str, str, str]) -> str:
    """Lin & Parker's classes from a shape's largest central translation and rotation and the largest difference
    between the planets' motions (each relative to the shape): ``kinds`` = (planet, rotational, translational) mode
    names, or ``"mixed"``. Planet modes move no central member; rotational modes move the planets alike and the
    central members without translation; translational modes have no central rotation."""
    if translation < tol and rotation < tol:
        return kinds[0]
    if translation < tol and identical < tol:
        return kinds[1]
    if rotation < tol:
        return kinds[2]
    return "mixed"


def natural_modes(params: LumpedPlanetary) -> PlanetaryModes:
    """Undamped modes of the time-averaged model (no Coriolis term: ``carrier_speed`` must be 0)."""
    if params.carrier_speed != 0:
        raise ValueError("natural_modes needs carrier_speed = 0; use rotating_frequencies for Omega_c != 0.")
    mass, _, stiffness = averaged_matrices(params)
    return classified_modes(mass, stiffness, free_basis(params), lambda shape: mode_kind(shape, params.planets))


def classified_modes(mass: np.ndarray, stiffness: np.ndarray, basis: np.ndarray, kind) -> PlanetaryModes:
    """Undamped modes of M q'' + K q = 0 on the columns of ``basis`` (the coordinates left free), each named by
    ``kind(shape)`` or ``"rigid"`` below :data:`RIGID_FRACTION` of the highest frequency."""
    values, vectors = scipy.linalg.eigh(basis.T @ stiffness @ basis, basis.T @ mass @ basis)
    vectors = basis @ vectors
    frequencies = np.sqrt(np.clip(values, 0.0, None)) / (2 * np.pi)
    rigid = frequencies < RIGID_FRACTION * frequencies.max()
    kinds = tuple("rigid" if rigid[i] else kind(vectors[:, i]) for i in range(len(frequencies)))
    return PlanetaryModes(frequencies, vectors, kinds)


def rotating_frequencies(params: LumpedPlanetary) -> np.ndarray:
    """Natural frequencies (Hz, ascending) of M q'' + Omega_c G q' + K q = 0 in the carrier frame."""
    basis = free_basis(params)
    mass, _, stiffness = (basis.T @ a @ basis for a in averaged_matrices(params))
    gyro = params.carrier_speed * basis.T @ gyroscopic_matrix(params) @ basis
    n = basis.shape[1]
    inverse = np.linalg.inv(mass)
    state = np.block([[np.zeros((n, n)), np.eye(n)], [-inverse @ stiffness, -inverse @ gyro]])
    magnitudes = np.sort(np.abs(np.linalg.eigvals(state).imag))
    return magnitudes[::2] / (2 * np.pi)   # eigenvalues come in pairs +-i omega
