"""Frozen hand specs and their MJCF (the simple hand of Sec. 1.1)."""

from simplehands.hands.mjcf import HandMJCF, hand_mjcf
from simplehands.hands.simple_hand import COUPLINGS, Coupling, SimpleHandSpec, bin_hand

__all__ = ["COUPLINGS", "Coupling", "HandMJCF", "SimpleHandSpec", "bin_hand", "hand_mjcf"]
