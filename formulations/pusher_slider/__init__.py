"""Quasi-static single-point pusher-slider (Hogan & Rodriguez conventions)."""
