"""flexgait_supraspinal."""
