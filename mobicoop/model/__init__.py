"""The system being controlled and its task: arm descriptions and the URDF of the whole system,
Pinocchio models, the named systems, actuators and their limits, model errors, grasp models
and the environment contact, trajectories and their reachability, the state of one instant.
"""
