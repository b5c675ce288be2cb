# Fig. 3 and 4(a) (eight) with h = 0.03 s, as in Hogan & Rodriguez's code; see fig3_line_h003.
extends: fig3_eight.yaml
name: fig3_eight_h003
description: >
  As fig3_eight with h = 0.03 s and a control period of 0.03 s (horizon 1.05 s).
task:
  horizon: {n: 35, h: 0.03}
  control_period_s: 0.03
# the real-time iterations at this step: 4 per step, HPIPM's own residual tolerances (1e-8).
# The QP steps are ten times smaller than at h = 0.3, so the base's 1e-6 is ten times coarser
# against them (12 paired line episodes: 3-4 of 12 successes with 2-8 iterations at 1e-6,
# 7 of 12 with these, IPOPT 8 of 12; docs/results.md)
condition_changes:
  nlp_stc_rti:
    solver:
      max_iter: 4
      options: {qpsol_options: {hpipm: {res_g_max: 1.0e-8, res_b_max: 1.0e-8, res_d_max: 1.0e-8,
                                        res_m_max: 1.0e-8}}}
# the paper's SNOPT controller is left to fig3_line.yaml and fig3_eight.yaml: with its
# derivative check at every step, ten times the steps cost hours here
drop_conditions: [paper_nlp_stc_snopt]
