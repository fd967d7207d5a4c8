"""Independent NumPy references the tests compare casing against.

``reference.oscillator`` implements SPEC Part 1 (the casing oscillator) and
``reference.parallel_drive`` SPEC Part 2 (the parallel-drive arms). Neither
imports casing; this file imports neither, so importing one reference does
not pay for the other (``parallel_drive`` builds its model with sympy).
"""
