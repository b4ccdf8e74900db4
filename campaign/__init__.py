"""Fault campaigns of AerostatFTC.fmu: N seeded fault scenarios, each run for every requested
configuration (pinv and qp, with the compensation modes, or any configuration of
`campaign/configurations.json`) on a Dask cluster, one JSON row per run, a summary per
configuration and paired qp - pinv differences. `python -m campaign --help`; the details are
in campaign/README.md.
"""
