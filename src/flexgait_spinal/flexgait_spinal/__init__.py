"""flexgait_spinal: the spinal cord of the flexgait model (docs/SPINAL.md).

cord.SpinalCord is the ROS-free core; parameters.SpinalParameters the parameter sets;
stretch_reflex the one shared stretch-reflex definition (also used by the inverse model).
"""
