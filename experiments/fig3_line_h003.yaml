# Fig. 3 (line) with the step of Hogan & Rodriguez's own code: h = 0.03 s, same N = 35 and
# weights, so the horizon covers 1.05 s instead of 10.5 s and the controller runs every 0.03 s.
extends: fig3_line.yaml
name: fig3_line_h003
description: >
  As fig3_line with h = 0.03 s and a control period of 0.03 s (horizon 1.05 s).
task:
  horizon: {n: 35, h: 0.03}
  control_period_s: 0.03
