"""Row statuses that are no result of their trial, so the next run recomputes them and the
report leaves them out of every statistic (a module of its own: the task kinds, the sandbox,
the store and the report all read it)."""

MACHINE = "machine"  # the machine's doing: killed from outside the trial, or starved of CPU
INTERRUPTED = "interrupted"  # stopped by Ctrl-C
RETRIED = (MACHINE, INTERRUPTED)
