"""The colours (RGB, 0-255) every pushing recording and the live view draw the reference, the
plan and the plant (or the rig) in, so a recording and a live trial read alike."""

COLORS = {"reference": [150, 150, 150], "plan": [230, 140, 30], "plant": [40, 110, 220]}
