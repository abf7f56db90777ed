"""CLI commands of the LLM layer and the closed loop (registered by :mod:`ialp.cli`)."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction, bsub: argparse._SubParsersAction) -> None:
    """Add ``ialp run`` and the LLM/loop benchmarks to the parser."""
