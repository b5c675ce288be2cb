"""Complementarity constraints  0 <= a  _|_  b >= 0, relaxed as a b <= s (paper eq. (2e))."""
from __future__ import annotations

from formulations.nlp_builder import NlpBuilder


def add_complementarity(b: NlpBuilder, a, c, slack) -> None:
    """a >= 0, c >= 0 and a * c <= slack (slack = 0 gives the exact complementarity)."""
    b.at_least(a)
    b.at_least(c)
    b.at_most(a * c - slack)
