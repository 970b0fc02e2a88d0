"""flexgait_spinal."""
