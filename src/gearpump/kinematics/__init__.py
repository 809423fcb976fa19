"""Kinematics of the gear pair over a revolution.

Tooth-space volumes, kinematic flow, trapped volume, flank distance, displacement (numerical
and closed form).
"""

from gearpump.kinematics.analysis import analyse_kinematics
from gearpump.kinematics.closed_form import (
    displacement_closed_form,
    kinematic_flow_closed_form,
)

__all__ = ["analyse_kinematics", "displacement_closed_form", "kinematic_flow_closed_form"]
