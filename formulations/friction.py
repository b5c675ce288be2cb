"""Coulomb friction at a point contact, as STCs (paper eq. (8)) or as CCs (paper eq. (1)).

Sign convention, fixed by dissipation: `slip` is the velocity of the other body (the pusher)
relative to the body that receives the force ft = ft_plus - ft_minus, along the tangent. When
the other body slips to +t it drags the body along +t (ft = +mu fn), so the friction force the
other body feels, -ft, does work -ft * slip <= 0 on the slip.
"""
from __future__ import annotations

from dataclasses import dataclass

from formulations.complementarity import add_complementarity
from formulations.nlp_builder import NlpBuilder
from formulations.stc import STC_FORMS, add_stc


@dataclass(frozen=True)
class FrictionModel:
    """How friction is modelled: kind 'cc' or 'stc' (with an STC form), slack weight, eps."""

    kind: str
    form: str = "smooth"
    eps: float = 1e-2
    slack_weight: float = 0.0  # 0: no slack variable, exact constraints

    def __post_init__(self) -> None:
        if self.kind not in ("cc", "stc"):
            raise ValueError(f"friction kind must be 'cc' or 'stc', got {self.kind!r}")
        if self.kind == "stc" and self.form not in STC_FORMS:
            raise ValueError(f"unknown STC form {self.form!r}; known: {', '.join(STC_FORMS)}")


def add_friction(b: NlpBuilder, fn, ft_plus, ft_minus, slip, mu: float,
                 model: FrictionModel) -> None:
    """Constrain (ft_plus, ft_minus) >= 0 by the friction law of `model` for one contact.

    A penalised slack s >= 0 (weight `model.slack_weight`, L1 exact penalty) relaxes the
    triggered or complementarity products when the weight is positive.
    """
    if model.slack_weight > 0:
        slack = b.var("slack", 1, lb=0.0)
        b.cost += model.slack_weight * slack
    else:
        slack = 0
    if model.kind == "stc":
        b.at_least(mu * fn - ft_plus - ft_minus)  # (8c), pyramidal boundary
        add_stc(b, -slip, mu * fn - ft_plus, model.form, slack, model.eps, name="sigma_plus")
        add_stc(b, slip, mu * fn - ft_minus, model.form, slack, model.eps, name="sigma_minus")
    else:
        gamma = b.var("gamma", 1, lb=0.0)
        add_complementarity(b, mu * fn - ft_plus - ft_minus, gamma, slack)   # (1a)
        add_complementarity(b, gamma - slip, ft_plus, slack)                 # (1b)
        add_complementarity(b, gamma + slip, ft_minus, slack)                # (1c)
