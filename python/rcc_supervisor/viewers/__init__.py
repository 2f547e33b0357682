"""Views of a run for roboticists: the MCAP export for Foxglove (`rcc log export`), the Rerun
recording (`rcc view`), the top-down animation of every run folder, and the log's completeness
(gaps). All read the run's lcm-logger log through run_log.RunLog and draw the scene of scene.py."""
