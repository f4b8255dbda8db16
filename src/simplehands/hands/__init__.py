"""Frozen hand specs and their MJCF (the simple hand of Sec. 1.1)."""

from simplehands.hands.mjcf import HandMJCF, hand_mjcf
from simplehands.hands.simple_hand import COUPLINGS, SimpleHandSpec

__all__ = ["COUPLINGS", "HandMJCF", "SimpleHandSpec", "hand_mjcf"]
