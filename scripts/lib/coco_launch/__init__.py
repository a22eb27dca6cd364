"""coco-launch: a small process supervisor for CoCo-TAMP launch sets (see docs/supervisor.md).

config.py reads and validates a launch file (no processes, no I/O beyond reading the file)
into spec.py's dataclasses; supervisor.py runs one event loop over child pipes, signals and
timers (with heartbeat.py, stopping.py and status_report.py as parts of its Supervisor, and
osutil.py, child.py and printer.py beside it); status.py formats the status table and the
status file; cli.py parses flags and handles --isolated.
"""
