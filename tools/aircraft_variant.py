"""Rewrite the aircraft variant's generated files (``kss747.aircraft.variant.texts``):
``python tools/aircraft_variant.py`` after a change to ``loading`` or ``recorder``."""
from kss747.aircraft import variant

if __name__ == "__main__":
    variant.write_variant()
