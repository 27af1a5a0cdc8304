"""Validation of the solver against linear theory: the cases (``cases``) and the report (``report``)."""
