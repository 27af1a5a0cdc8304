"""Structural models: the typical section (non-dimensional parameters, time-domain model), the
chordwise-flexible plate in the aerofoil's mode shapes, and the two carried together (one-way or two-way)."""

from .parameters import DimensionalSection, SectionParameters, hinge_fraction, pivot_fraction
from .plate import FlexiblePlate, SectionWithPlate, plate_mass_from_ratio
from .section import Spring, TypicalSection, check_aerofoil_matches, speed_index_to_omega_alpha
from .section_plate import CoupledSectionPlate, plate_rigid_mass_matrix, section_plate

__all__ = [
    "CoupledSectionPlate",
    "DimensionalSection",
    "FlexiblePlate",
    "SectionParameters",
    "SectionWithPlate",
    "Spring",
    "TypicalSection",
    "check_aerofoil_matches",
    "hinge_fraction",
    "plate_mass_from_ratio",
    "plate_rigid_mass_matrix",
    "pivot_fraction",
    "section_plate",
    "speed_index_to_omega_alpha",
]
