"""The two cleaning tasks, in the order every model, data set and action space uses (index 0 wipe, 1 sweep),
and the most passes an episode makes."""

TASKS = ("wipe", "sweep")
# The metric of each task's cleaned fraction, in metrics.json's passes and the campaigns' rows.
CLEANED_KEY = {"wipe": "ink_removed_fraction", "sweep": "lentils_in_bin_fraction"}
# The most passes an episode makes, and the limit of "auto" (look again until clean): the paper makes 3; each
# pass is 12 s of simulated time, so a larger count plans minutes of simulation that cannot clean more.
MAX_PASSES = 6
PAPER_PASSES = 3  # the paper's: the gymnasium environment's pass limit, and its registered TimeLimit
