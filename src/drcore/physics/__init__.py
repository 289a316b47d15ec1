"""The physics of one aircraft, beside the paper's equation numbers, compiled with numba.

Every function here takes and returns plain floats, complexes and tuples for a single aircraft;
:mod:`drcore.kernel` runs them over columns. Nothing else in drcore computes a number of the
report.
"""
