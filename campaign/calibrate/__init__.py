"""Threshold and dwell calibration on the campaign engine (issue 14).

A sweep of the supervisor and SSM parameters (design.py), every point run on the same seeded
subset of campaign episodes as Dask tasks through campaign/runner.py (sweep.py), per-point
metrics from the episodes' JSON lines (metrics.py), the feasible set and the multi-objective
choice (select.py), and the outputs: results.json, results.md, plots, the recommended overlay
(output.py, plots.py). `python -m campaign.calibrate --help` (make calibrate).
"""
