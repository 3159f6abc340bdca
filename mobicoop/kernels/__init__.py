"""The report's formulas and the numerical kernels they need, compiled with Numba: linear
algebra, SO(3) and SE(3) maps, forward kinematics of the chains, the grasp maps (eqs. 3-5,
16, 22-25), the platform's coordinates, the object's wrench (eq. 2), orientation
parametrisations and the load distributions. They import nothing from the layers above.
"""
