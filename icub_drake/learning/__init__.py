"""Trajectory learning, pure numpy/scipy: GMM, GMR, TP-GMM, task frames, metrics.

This package imports neither pydrake nor torch (a test checks it).
"""
