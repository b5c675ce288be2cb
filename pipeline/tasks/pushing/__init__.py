"""What the pushing task kinds share: references, tracking metrics, their recording."""
