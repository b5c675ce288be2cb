"""Coulomb friction at a point contact, as STCs (paper eq. (8)) or as CCs (paper eq. (1)).

Sign convention, fixed by dissipation: `slip` is the velocity of the other body (the pusher)
relative to the body that receives the force ft = ft_plus - ft_minus, along the tangent. When
the other body slips to +t it drags the body along +t (ft = +mu fn), so the friction force the
other body feels, -ft, does work -ft * slip <= 0 on the slip.
"""
from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, model_validator

from formulations.complementarity import add_complementarity
from formulations.nlp_builder import NlpBuilder
from formulations.schema import Strict
from formulations.stc import add_stc


class CCFriction(Strict):
    """Complementarity friction (1), relaxed by slacks with L1 weight `slack_weight`."""

    kind: Literal["cc"]
    slack_weight: float = Field(1e3, ge=0)


class STCFriction(Strict):
    """STC friction (8) in one of the forms of formulations.stc, smoothing width `eps`.

    `homotopy`: smoothing widths solved first, in order, each solve starting from the previous
    solution, before the final solve at `eps` (smooth and squared forms only).
    """

    kind: Literal["stc"]
    form: Literal["literal", "smooth", "squared", "aux"]
    eps: float = Field(1e-2, gt=0)
    slack_weight: float = Field(0.0, ge=0)
    homotopy: tuple[float, ...] = ()

    @model_validator(mode="after")
    def _homotopy_decreasing(self):
        if not self.homotopy:
            return self
        if self.form not in ("smooth", "squared"):
            raise ValueError(f"homotopy needs a smoothed form (smooth, squared), not {self.form!r}")
        widths = [*self.homotopy, self.eps]
        if any(b >= a for a, b in zip(widths, widths[1:])):
            raise ValueError(f"homotopy widths must decrease to eps: got {widths}")
        return self


Friction = Annotated[Union[CCFriction, STCFriction], Field(discriminator="kind")]


def friction_label(friction: CCFriction | STCFriction) -> str:
    """'cc' or 'stc-<form>'."""
    return friction.kind + (f"-{friction.form}" if friction.kind == "stc" else "")


def add_friction(b: NlpBuilder, fn, ft_plus, ft_minus, slip, mu: float,
                 friction: CCFriction | STCFriction) -> None:
    """Constrain (ft_plus, ft_minus) >= 0 by the friction law `friction` for one contact.

    A penalised slack s >= 0 (weight `slack_weight`, L1 exact penalty) relaxes the triggered or
    complementarity products when the weight is positive.
    """
    if friction.slack_weight > 0:
        slack = b.var("slack", 1, lb=0.0)
        b.cost += friction.slack_weight * slack
    else:
        slack = 0
    if friction.kind == "stc":
        b.at_least(mu * fn - ft_plus - ft_minus)  # (8c), pyramidal boundary
        add_stc(b, -slip, mu * fn - ft_plus, friction.form, slack, friction.eps,
                name="sigma_plus")
        add_stc(b, slip, mu * fn - ft_minus, friction.form, slack, friction.eps,
                name="sigma_minus")
    else:
        gamma = b.var("gamma", 1, lb=0.0)
        add_complementarity(b, mu * fn - ft_plus - ft_minus, gamma, slack)   # (1a)
        add_complementarity(b, gamma - slip, ft_plus, slack)                 # (1b)
        add_complementarity(b, gamma + slip, ft_minus, slack)                # (1c)
