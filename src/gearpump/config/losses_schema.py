"""Pump-file section ``[losses]``: the optional friction terms of the shaft torque.

The tip, face and bearing shear torques follow from the geometry, the clearances and the oil
and need no key (docs/torque.md); this section adds what the model cannot know.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from gearpump.config.validators import _PlainNumber, _Section, _within


class LossesInput(_Section):
    """Optional shaft-torque terms (section ``[losses]``)."""

    mesh_friction_coefficient: Annotated[_PlainNumber, _within(0.0, 0.3, low_inclusive=True,
                                                               high_inclusive=True)] = Field(
        0.0, description="Sliding friction coefficient of the tooth flanks [-], with "
                         "Ohlendorf's gear-loss factor H_v; 0 (default) leaves mesh friction "
                         "out; [0, 0.3] (lubricated steel gears: 0.03-0.1).")
    drag_fit: str | None = Field(
        None, description="A saved `gearpump fit-drag` result (.json or .nc, relative to the "
                          "pump file): adds the Chapter 2 empirical drag torque c r_b^2 omega "
                          "(thesis Eqn 15) of both gears to the shaft torque. It already "
                          "holds every friction the tests measured: use it instead of, not "
                          "on top of, mesh_friction_coefficient.")


__all__ = ["LossesInput"]
