"""The exact plant's mode decision on cases with a known answer, and its integration."""
import numpy as np

from formulations.pusher_slider.model import SliderParams, dynamics
from plants.exact_plant import (SEPARATE, SLIDE_LEFT, SLIDE_RIGHT, STICK,
                                              ExactPlant, contact_stiffness, solve_contact)

P = SliderParams()


def test_central_normal_push_sticks_with_no_tangential_force():
    sol = solve_contact(np.array([0.05, 0.0]), 0.0, P)
    assert sol.mode == STICK and abs(sol.ft) < 1e-12 and sol.fn > 0


def test_pulling_away_separates():
    assert solve_contact(np.array([-0.01, 0.02]), 0.0, P).mode == SEPARATE


def test_mostly_tangential_motion_slides_in_its_direction():
    left = solve_contact(np.array([0.01, 0.08]), 0.0, P)
    right = solve_contact(np.array([0.01, -0.08]), 0.0, P)
    assert left.mode == SLIDE_LEFT and left.dpy > 0
    assert right.mode == SLIDE_RIGHT and right.dpy < 0
    # on the cone's edge, the force follows the slip (dissipation)
    assert np.isclose(left.ft, P.mu_pusher * left.fn) and np.isclose(right.ft, -P.mu_pusher * right.fn)


def test_sticking_boundary_matches_motion_cone_edge():
    # the velocity produced by a force on the cone edge is exactly on the boundary
    k = contact_stiffness(0.01, P)
    edge = k @ np.array([1.0, P.mu_pusher])
    inside = solve_contact(edge * 0.1 + k @ np.array([1.0, 0.0]) * 1e-4, 0.01, P)
    outside = solve_contact(edge * 0.1 + np.array([0.0, 1e-4]), 0.01, P)
    assert inside.mode == STICK and outside.mode == SLIDE_LEFT


def test_plant_sticking_step_matches_model_dynamics():
    # hold the pusher velocity that a sticking input implies; the plant moves as the model does
    x = np.array([0.0, 0.0, 0.0, 0.01])
    fn, ft = 0.5, 0.05
    k = contact_stiffness(x[3], P)
    v_body = k @ np.array([fn, ft])
    plant = ExactPlant(P, substep=1e-6)
    dt = 1e-5
    x1, gap, modes = plant.step(x, 0.0, v_body, dt)
    rate = (x1 - x) / dt
    np.testing.assert_allclose(rate, dynamics(x, [fn, ft, 0.0], P, np), rtol=1e-4, atol=1e-12)
    assert set(modes) == {STICK} and gap == 0.0


def test_pusher_sliding_past_the_face_end_leaves_the_slider():
    # regression: the contact model was applied beyond the corner and the state blew up
    plant = ExactPlant(P)
    x = np.array([0.0, 0.0, 0.0, 0.04])
    x1, gap, modes = plant.step(x, 0.0, np.array([0.001, 0.1]), 1.0)
    assert np.all(np.isfinite(x1)) and x1[3] > P.side / 2
    assert modes[-1] == SEPARATE
    np.testing.assert_allclose(x1[:3], plant.step(x, 0.0, np.array([0.001, 0.1]), 0.06)[0][:3],
                               atol=1e-3)  # the slider stops moving once the pusher is past


def test_a_push_on_the_cone_edge_sticks_instead_of_finding_no_mode():
    # regression: |ft| exceeded mu fn by one rounding error, and the sliding mode it then
    # tried had dpy = +3e-18 of the wrong sign, so no mode was consistent (8 MIQP episodes of
    # fig3_line_h003 crashed with ArithmeticError)
    sol = solve_contact((0.05588309678552299, -0.023854975687416326), 0.010458804100526463,
                        SliderParams())
    assert sol.mode == STICK and sol.dpy == 0.0


def test_a_plant_with_a_stiffer_limit_surface_turns_less_for_the_same_push():
    from plants.exact_plant import MotionConePlantConfig, make
    x0 = np.array([0.0, 0.0, 0.0, 0.02])  # off-centre contact: the push turns the slider
    push = np.array([0.05, 0.0])  # m/s, world frame
    turned = {}
    for c in (None, 0.057):
        cfg = MotionConePlantConfig(kind="motion_cone", limit_surface_c_m=c)
        plant = make(cfg, SliderParams(), x0, 1e-3)
        assert plant.describe()["plant_limit_surface_c_m"] == (c or SliderParams().c)
        plant.command(push)
        plant.advance(0.3)
        turned[c] = plant.measurement().state[2]
    # a larger moment capacity (c = m_max / f_max) resists rotation
    assert 0 < turned[0.057] < turned[None] or 0 > turned[0.057] > turned[None]
