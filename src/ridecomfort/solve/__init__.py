"""Solvers on a LinearSystem: static equilibrium, modes, frequency response."""

from ridecomfort.solve.frequency import FrequencyResponse, frequency_response, transfer_zeros
from ridecomfort.solve.modal import ModalResult, modal_analysis
from ridecomfort.solve.static import StaticResult, static_equilibrium

__all__ = [
    "FrequencyResponse",
    "frequency_response",
    "transfer_zeros",
    "ModalResult",
    "modal_analysis",
    "StaticResult",
    "static_equilibrium",
]
