"""flexgait_bringup."""
