# Fig. 3 and 4(a) (eight) with h = 0.03 s, as in Hogan & Rodriguez's code; see fig3_line_h003.
extends: fig3_eight.yaml
name: fig3_eight_h003
description: >
  As fig3_eight with h = 0.03 s and a control period of 0.03 s (horizon 1.05 s).
task:
  horizon: {n: 35, h: 0.03}
  control_period_s: 0.03
