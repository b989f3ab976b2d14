"""The two cleaning tasks, in the order every model, data set and action space uses (index 0 wipe, 1 sweep)."""

TASKS = ("wipe", "sweep")
# The metric of each task's cleaned fraction, in metrics.json's passes and the campaigns' rows.
CLEANED_KEY = {"wipe": "ink_removed_fraction", "sweep": "lentils_in_bin_fraction"}
