"""Structural models of the typical section (parameters now; the time-domain model builds on them)."""

from .parameters import DimensionalSection, SectionParameters, hinge_fraction, pivot_fraction

__all__ = ["DimensionalSection", "SectionParameters", "hinge_fraction", "pivot_fraction"]
