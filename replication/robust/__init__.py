"""Robust-control engine: mu bounds, H-infinity and DK-iteration synthesis,
uncertainty covers, controller reduction (MATLAB names where MATLAB has them).

Frequency data are shaped (outputs, inputs, nfreq).
"""

from .mu import MuResult, mussv
from .structure import Block, BlockStructure

__all__ = ["Block", "BlockStructure", "MuResult", "mussv"]
