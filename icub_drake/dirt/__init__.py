"""Dirt on the table: marker scribbles (an ink field) and lentils (bodies), their spec files and samplers.

Pure numpy (and OpenCV for rasterising): no pydrake, so dirt can be made and checked anywhere.
"""
