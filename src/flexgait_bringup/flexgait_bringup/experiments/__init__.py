"""Experiments: scripted studies on the in-process runner (each module runs with ``python -m``)."""
