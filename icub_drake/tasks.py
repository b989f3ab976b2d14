"""The two cleaning tasks, in the order every model, data set and action space uses (index 0 wipe, 1 sweep)."""

TASKS = ("wipe", "sweep")
