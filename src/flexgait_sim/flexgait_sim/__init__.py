"""flexgait_sim."""
