"""dpdesign: certified control design for dynamically positioned ships.

Built from K.-P. W. Lindegaard, *Acceleration Feedback in Dynamic Positioning*,
PhD thesis, NTNU, 2003.  Equation numbers in docstrings refer to that thesis.
"""

__version__ = "0.1.0"
