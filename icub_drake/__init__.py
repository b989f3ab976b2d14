"""icub_drake: "iCub, clean the table!" re-implemented in Python on Drake."""

__version__ = "0.1.0"
