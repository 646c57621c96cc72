"""shader-grader: grades the fragment shaders of FER Virtual Environments Lab 1."""

__version__ = "0.1.0"
