"""Campaigns: seeded trials of the experiments on Dask, a Parquet results store, reports and replay."""
