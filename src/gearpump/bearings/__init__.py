"""Journal bearings: the finite-difference Reynolds reference, the fast corrected model, mobility."""
