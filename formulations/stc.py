"""State-triggered constraints (STCs):  g(x, u) < 0  =>  c(x, u) <= 0   (paper eq. (3)).

Forms, all added to an NlpBuilder:
- "literal":  -min(g, 0) * c <= 0 (the continuous STC of section 3.1), optionally relaxed by a
  slack s >= 0 (the caller penalises it, as the exact penalty of (2e)).
- "smooth":   m_eps(-g) * c <= s with the same-sign smooth max
  m_eps(z) = (z + sqrt(z^2 + eps^2) - eps) / 2, which is 0 at z = 0, positive for z > 0 and
  negative for z < 0. For c >= 0 (our friction constraints) its feasible set with s = 0 equals
  the literal STC's; eps only smooths the derivatives.
- "squared":  max(-g, 0)^2 / eps * c <= s, a smoothing that weakens the trigger near g = 0.
- "aux":      the auxiliary-variable form (4a)-(4b): sigma >= 0, g + sigma >= 0,
  sigma (g + sigma) <= s, sigma c <= s.
"""
from __future__ import annotations

import casadi as ca

from formulations.nlp_builder import NlpBuilder

STC_FORMS = ("literal", "smooth", "squared", "aux")


def smooth_max0(z, eps: float):
    """Same-sign smooth approximation of max(z, 0): zero at z = 0, exact as eps -> 0."""
    return 0.5 * (z + ca.sqrt(z * z + eps * eps) - eps)


def add_stc(b: NlpBuilder, g, c, form: str, slack, eps: float = 1e-2, name: str = "sigma") -> None:
    """Add the STC  g < 0 => c <= 0  in `form`; `slack` is an SX expression (or 0 for none)."""
    if form == "literal":
        b.at_most(-ca.fmin(g, 0) * c - slack)
    elif form == "smooth":
        b.at_most(smooth_max0(-g, eps) * c - slack)
    elif form == "squared":
        b.at_most(ca.fmax(-g, 0) ** 2 / eps * c - slack)
    elif form == "aux":
        sigma = b.var(name, 1, lb=0.0)
        b.at_least(g + sigma)
        b.at_most(sigma * (g + sigma) - slack)
        b.at_most(sigma * c - slack)
    else:
        raise ValueError(f"unknown STC form {form!r}; known: {', '.join(STC_FORMS)}")
