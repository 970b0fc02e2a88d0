"""CMA-ES optimization of walking parameter sets (paper section 3, MODEL_REFERENCE section 6)."""
