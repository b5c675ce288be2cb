"""Arm models: the UR3e (ur3e.urdf) and its dynamics (ur3e.py)."""
