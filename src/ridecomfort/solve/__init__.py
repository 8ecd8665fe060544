"""Solvers on a LinearSystem: static equilibrium, modes, frequency response, spectral
random response, linear and nonlinear time simulation."""

from ridecomfort.solve.frequency import FrequencyResponse, frequency_response, transfer_zeros
from ridecomfort.solve.modal import ModalResult, modal_analysis
from ridecomfort.solve.simulate import simulate
from ridecomfort.solve.spectral import SpectralResponse, random_response
from ridecomfort.solve.static import StaticResult, static_equilibrium
from ridecomfort.solve.time_linear import TimeResponse

__all__ = [
    "FrequencyResponse",
    "frequency_response",
    "transfer_zeros",
    "ModalResult",
    "modal_analysis",
    "StaticResult",
    "static_equilibrium",
    "random_response",
    "SpectralResponse",
    "simulate",
    "TimeResponse",
]
