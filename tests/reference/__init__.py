"""Independent NumPy references the tests compare casing against.

``reference.oscillator`` implements docs/model.md (the casing oscillator),
``reference.parallel_drive`` docs/parallel_drive.md (the parallel-drive arms). Neither
imports casing, and this file imports neither: import the one you need.
"""
