"""Independent NumPy references the tests compare casing against.

``reference.oscillator`` implements SPEC Part 1 (the casing oscillator),
``reference.parallel_drive`` SPEC Part 2 (the parallel-drive arms). Neither
imports casing, and this file imports neither: import the one you need.
"""
