"""Loads on the gears.

Boundary-integral identities (``boundary``), the analytical method of thesis Chapter 2
(``analytical``), the pressure-load methods CM / PM1 / PM2 from the LP pressures
(``pressure_methods``, registered in ``LOAD_METHODS`` with their validity ranges; typed
inputs in ``inputs``), the helical thrust and tilting (``helical``), the mesh force and the
bushing loads (``mesh_force``) and the drag (``drag``).
"""
