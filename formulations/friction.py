"""Coulomb friction at a point contact, as STCs (paper eq. (8)) or as CCs (paper eq. (1)).

Sign convention, fixed by dissipation: `slip` is the velocity of the other body (the pusher)
relative to the body that receives the force ft = ft_plus - ft_minus, along the tangent. When
the other body slips to +t it drags the body along +t (ft = +mu fn), so the friction force the
other body feels, -ft, does work -ft * slip <= 0 on the slip.
"""
from __future__ import annotations

from typing import Annotated, Literal, Union

import casadi as ca
from pydantic import Field, model_validator

from formulations.complementarity import add_complementarity
from formulations.nlp_builder import NlpBuilder
from common.schema import Strict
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
                 friction: CCFriction | STCFriction, slack_scale=1.0) -> None:
    """Constrain the tangential components ft_plus[j], ft_minus[j] >= 0 along each direction
    j of a tangent basis by the friction law `friction` for one contact; `ft_plus`,
    `ft_minus` and `slip` are sequences with one entry per direction (or one expression each
    for a single direction).

    The boundary (8c) is the pyramid sum_j (ft_plus[j] + ft_minus[j]) <= mu fn. STC (8):
    slipping along +t_j drags the body along +t_j, so the force is on the boundary with no
    -t_j part: slip[j] > 0 => mu fn - sum + ft_minus[j] <= 0 (both terms are >= 0, so both
    vanish), and symmetrically for slip[j] < 0; with one direction these are (8a)-(8b). With
    several directions the force takes the pyramid's vertex of the dominant slip, as the
    maximal-dissipation law: |slip[k]| < |slip[j]| => ft_plus[k] + ft_minus[k] <= 0, with
    |.| smoothed as sqrt(. ^ 2 + eps ^ 2) (equal slips trigger nothing). CC (1) with one gamma
    shared by the directions (the polyhedral maximal-dissipation law itself). A
    penalised slack s >= 0 (weight `slack_weight`, L1 exact penalty) relaxes the triggered or
    complementarity products when the weight is positive; `slack_scale` multiplies the weight
    (a number, or a parameter: a step of a homotopy on the slack weights).
    """
    ft_plus, ft_minus, slip = (list(v) if isinstance(v, (list, tuple)) else [v]
                               for v in (ft_plus, ft_minus, slip))
    if friction.slack_weight > 0:
        slack = b.var("slack", 1, lb=0.0)
        b.cost += slack_scale * friction.slack_weight * slack
    else:
        slack = 0
    parts = [f for pair in zip(ft_plus, ft_minus) for f in pair]
    if friction.kind == "stc":
        b.at_least(_minus_sum(mu * fn, parts))  # (8c), pyramidal boundary
        for j, s_j in enumerate(slip):
            suffix = "" if len(slip) == 1 else f"_{j}"
            add_stc(b, -s_j, _minus_sum(mu * fn, parts, skip=ft_minus[j]), friction.form,
                    slack, friction.eps, name="sigma_plus" + suffix)
            add_stc(b, s_j, _minus_sum(mu * fn, parts, skip=ft_plus[j]), friction.form,
                    slack, friction.eps, name="sigma_minus" + suffix)
        speed = [ca.sqrt(s_j * s_j + friction.eps ** 2) for s_j in slip]
        for k, j in ((k, j) for k in range(len(slip)) for j in range(len(slip)) if k != j):
            add_stc(b, speed[k] - speed[j], ft_plus[k] + ft_minus[k], friction.form, slack,
                    friction.eps, name=f"sigma_dominance_{k}_{j}")
    else:
        gamma = b.var("gamma", 1, lb=0.0)
        add_complementarity(b, _minus_sum(mu * fn, parts), gamma, slack)   # (1a)
        for s_j, plus, minus in zip(slip, ft_plus, ft_minus):
            add_complementarity(b, gamma - s_j, plus, slack)               # (1b)
            add_complementarity(b, gamma + s_j, minus, slack)              # (1c)


def _minus_sum(head, terms, skip=None):
    """head - t_1 - t_2 - ..., leaving out the term `skip` (compared by identity)."""
    out = head
    for t in terms:
        if t is not skip:
            out = out - t
    return out
