"""Powertrain excitation: engine-order forces at a body point.

An engine order k at crankshaft speed N [rpm] excites at ``f = k N / 60`` Hz. The
commercial-vehicle seed runs its powertrain at 1630–2040 rpm and names the third order,
81.5–102 Hz (its §4, powertrain-mount study). The force amplitude follows either a rotating
unbalance U [kg m] turning at the order's frequency, ``F = U (2π f)^2``, or is given
directly [N]. The seed publishes neither, so both are inputs.

Time domain: a run-up (or run-down) from ``rpm[0]`` to ``rpm[1]`` linear in time over the
record, ``F(t) = F_amp(t) cos(φ(t) + θ)`` with ``φ = 2π ∫ f dt``. Spectral: the steady
harmonic at each speed (:meth:`EngineOrderForce.harmonics`), for a frequency-response
solver.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridecomfort.errors import ModelError
from ridecomfort.excitation._base import finite_quantity, positive_quantity, sample_count

#: Commercial-vehicle seed §4: powertrain speed range [rpm] and the order studied.
COMMERCIAL_VEHICLE_SEED_ENGINE = {"rpm": (1630.0, 2040.0), "order": 3}


@dataclass(frozen=True)
class ForceSignals:
    """Force time histories at named body points.

    Attributes
    ----------
    t
        Time, shape ``(n_t,)``. [s]
    points
        Body point names (``"frame@engine_mount"``).
    directions
        Unit direction vector of each force in the vehicle frame, shape ``(n_points, 3)``.
    force
        Force along its direction, shape ``(n_points, n_t)``. [N]
    frequency
        Excitation frequency at each sample, shape ``(n_t,)``. [Hz]
    """

    t: NDArray[np.float64]
    points: tuple[str, ...]
    directions: NDArray[np.float64]
    force: NDArray[np.float64]
    frequency: NDArray[np.float64]

    def __getitem__(self, point: str) -> NDArray[np.float64]:
        return self.force[self.points.index(point)]


@dataclass(frozen=True)
class HarmonicForces:
    """Steady harmonic forces, one per engine speed: ``F = Re(amplitude e^{j 2π f t})``.

    Attributes
    ----------
    point
        Body point name.
    direction
        Unit direction vector, shape ``(3,)``.
    rpm
        Engine speeds, shape ``(n,)``. [rpm]
    frequency
        Order frequency ``k rpm / 60``, shape ``(n,)``. [Hz]
    amplitude
        Complex force amplitude (peak), shape ``(n,)``. [N]
    """

    point: str
    direction: NDArray[np.float64]
    rpm: NDArray[np.float64]
    frequency: NDArray[np.float64]
    amplitude: NDArray[np.complex128]


_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def _direction(value: Any) -> NDArray[np.float64]:
    if isinstance(value, str):
        if value not in _AXES:
            raise ModelError(
                f"direction must be 'x', 'y', 'z' or a vector, got {value!r}", field="direction"
            )
        return np.array(_AXES[value])
    vector = np.asarray(value, dtype=float)
    norm = float(np.linalg.norm(vector)) if vector.shape == (3,) else 0.0
    if not norm > 0.0 or not np.all(np.isfinite(vector)):
        raise ModelError(f"direction must be a non-zero 3-vector, got {value!r}", field="direction")
    return vector / norm


def order_frequency(rpm: ArrayLike, order: float) -> NDArray[np.float64]:
    """Frequency of engine order `order` at `rpm`: ``order rpm / 60``. [Hz]"""
    return order * np.asarray(rpm, dtype=float) / 60.0


def unbalance_force_amplitude(unbalance: float, frequency: ArrayLike) -> NDArray[np.float64]:
    """Force of an unbalance U [kg m] rotating at `frequency` [Hz]: ``U (2π f)^2``. [N]"""
    return unbalance * (2.0 * np.pi * np.asarray(frequency, dtype=float)) ** 2


@dataclass(frozen=True)
class EngineOrderForce:
    """An engine-order force at a body point.

    Parameters
    ----------
    point
        Where it acts: a body point name as the model writes it (``"frame@engine_mount"``,
        or a body name for its reference point).
    order
        Engine order k (3 in the commercial-vehicle seed). [-]
    rpm
        Crankshaft speed [rpm]: one value (steady) or ``(start, end)`` for a run-up over
        the record.
    unbalance
        Equivalent rotating unbalance U [kg m]; force ``U (2π f)^2``. Give this or
        `force_amplitude`.
    force_amplitude
        Constant force amplitude (peak). [N]
    direction
        ``"x"``, ``"y"``, ``"z"`` (default) or a vector in the vehicle frame.
    phase
        θ. [rad]
    """

    point: str
    order: float
    rpm: float | Sequence[float]
    unbalance: float | None = None
    force_amplitude: float | None = None
    direction: Any = "z"
    phase: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.point, str) or not self.point:
            raise ModelError(
                "point must name a body point, e.g. 'frame@engine_mount'", field="point"
            )
        order = positive_quantity(self.order, "dimensionless", "order")
        rpm = np.atleast_1d(np.asarray(self.rpm, dtype=float))
        if (
            rpm.ndim != 1
            or rpm.size not in (1, 2)
            or not np.all(np.isfinite(rpm))
            or np.any(rpm <= 0.0)
        ):
            raise ModelError(
                f"rpm must be one positive speed or (start, end), got {self.rpm!r}",
                field="rpm",
            )
        if (self.unbalance is None) == (self.force_amplitude is None):
            raise ModelError(
                "give the amplitude as unbalance= [kg m] or force_amplitude= [N], one of them",
                field="unbalance",
            )
        if self.unbalance is not None:
            object.__setattr__(self, "unbalance", _positive(self.unbalance, "unbalance [kg m]"))
        else:
            object.__setattr__(
                self,
                "force_amplitude",
                positive_quantity(self.force_amplitude, "force", "force_amplitude"),
            )
        object.__setattr__(self, "order", order)
        object.__setattr__(self, "rpm", tuple(float(value) for value in rpm))
        object.__setattr__(self, "direction", _direction(self.direction))
        object.__setattr__(self, "phase", finite_quantity(self.phase, "angle", "phase"))

    @property
    def frequency_range(self) -> tuple[float, float]:
        """Lowest and highest excitation frequency. [Hz]"""
        f = order_frequency(self.rpm, self.order)
        return float(f.min()), float(f.max())

    def amplitude_at(self, frequency: ArrayLike) -> NDArray[np.float64]:
        """Force amplitude (peak) at excitation frequency `frequency` [Hz]. [N]"""
        if self.unbalance is not None:
            return unbalance_force_amplitude(self.unbalance, frequency)
        return np.full(np.shape(frequency), float(self.force_amplitude))

    def harmonics(self, rpm: ArrayLike | None = None) -> HarmonicForces:
        """Steady harmonic force at each engine speed (default: 50 speeds across `rpm`)."""
        if rpm is None:
            low, high = min(self.rpm), max(self.rpm)
            rpm = np.linspace(low, high, 50) if high > low else np.array([low])
        rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
        if np.any(rpm <= 0.0) or not np.all(np.isfinite(rpm)):
            raise ModelError("engine speeds must be positive", field="rpm")
        f = order_frequency(rpm, self.order)
        return HarmonicForces(
            point=self.point,
            direction=self.direction,
            rpm=rpm,
            frequency=f,
            amplitude=self.amplitude_at(f) * np.exp(1j * self.phase),
        )

    def realise(self, duration: Any, fs: Any) -> ForceSignals:
        """The force over time: steady, or a run-up linear in rpm over `duration` [s].

        `fs` [Hz] must exceed twice the highest order frequency.
        """
        duration = positive_quantity(duration, "time", "duration")
        fs = positive_quantity(fs, "frequency", "fs")
        f_high = self.frequency_range[1]
        if fs <= 2.0 * f_high:
            raise ModelError(
                f"fs = {fs:g} Hz cannot carry order {self.order:g} up to {f_high:g} Hz: use "
                f"fs > {2.0 * f_high:g} Hz",
                field="fs",
            )
        t = np.arange(sample_count(duration, fs)) / fs
        start, end = self.rpm[0], self.rpm[-1]
        rpm = start + (end - start) * t / duration
        frequency = order_frequency(rpm, self.order)
        f0 = order_frequency(start, self.order)
        f1 = order_frequency(end, self.order)
        phase = 2.0 * np.pi * (f0 * t + 0.5 * (f1 - f0) * t**2 / duration)
        force = self.amplitude_at(frequency) * np.cos(phase + self.phase)
        return ForceSignals(
            t=t,
            points=(self.point,),
            directions=self.direction[None, :],
            force=force[None, :],
            frequency=frequency,
        )


def _positive(value: Any, name: str) -> float:
    number = float(value)
    if not (math.isfinite(number) and number > 0.0):
        raise ModelError(f"{name} must be positive, got {value!r}", field=name)
    return number
