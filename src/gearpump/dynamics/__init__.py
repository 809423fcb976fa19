"""Chapter 2 nonlinear dynamic model: 6-DOF transverse-torsional gear pair with backlash.

Journal-bearing stiffness and damping, input shaft, drag and pressure loads (thesis Eqns 1-24).
"""
