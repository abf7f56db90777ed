"""ialp: Instruction-Augmented Long-Horizon Planning for mobile manipulation."""

__version__ = "0.1.0"
