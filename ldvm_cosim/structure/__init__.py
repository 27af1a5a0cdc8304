"""Structural models of the typical section: the non-dimensional parameters and the time-domain model."""

from .parameters import DimensionalSection, SectionParameters, hinge_fraction, pivot_fraction
from .section import Spring, TypicalSection, check_aerofoil_matches, speed_index_to_omega_alpha

__all__ = [
    "DimensionalSection",
    "SectionParameters",
    "Spring",
    "TypicalSection",
    "check_aerofoil_matches",
    "hinge_fraction",
    "pivot_fraction",
    "speed_index_to_omega_alpha",
]
