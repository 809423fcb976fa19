"""The lumped-parameter (LP) model of the pump (thesis §3.2).

The tooth spaces, the chambers and the delivery line are control volumes (CVs) whose pressures
follow the continuity equation in the driving-gear angle (thesis Eqn 27); the flows between
them are the Couette-Poiseuille and orifice laws (Eqns 30-31, :mod:`gearpump.fluid.flow_laws`).
The package holds the geometry tables over one mesh cycle (:mod:`~gearpump.lp.tables`,
:mod:`~gearpump.lp.mesh_cells`) and their on-disk cache (:mod:`~gearpump.lp.cache`), the
network (:mod:`~gearpump.lp.network`), its integrator (:mod:`~gearpump.lp.integrator`), the
periodic driver (:mod:`~gearpump.lp.solver`) and the post-processing
(:mod:`~gearpump.lp.postprocess`). The package imports nothing on its own: import the modules.
"""
