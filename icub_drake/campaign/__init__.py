"""Episode campaigns (`icub-drake evaluate`): many seeded episodes per (task, condition), summarised.

- `results` — the ``episodes.csv`` schema: one row per finished episode, appended whole, read back typed.
- `summary` — pure statistics over those rows: Wilson intervals, per-(task, condition) figures, the
  Markdown table and the cleaned-fraction-vs-pass figure.
- `episode` — what one worker does for one (task, condition, seed): build the estimator, simulate, make
  the row; and the ``blind`` baseline estimator.
- `executors` — running episodes in parallel: one spawned process per episode, or Ray tasks.

`icub_drake.evaluate` ties them together (planning, resuming, campaign.json).
"""
