"""The plant: forward dynamics with rigid (closed-loop) or compliant grasps, the sensors, the
run loop and its log, and the feasibility of a motion before any run.
"""
