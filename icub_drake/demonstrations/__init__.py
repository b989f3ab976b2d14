"""Demonstrations: the scripted teacher, recording its motion on the robot, and the dataset on disk.

`teacher` is pure numpy (a plan from a dirt spec and a random generator); `recording` executes a plan
through differential IK on the station's plant; `dataset` writes and reads the 1000-demo dataset.
"""
