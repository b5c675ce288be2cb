# Reference rows that a fresh run is not expected to reproduce, and why; `python -m pipeline
# diff` lists them apart instead of comparing them. Found on 2026-12-16 by diffing trials 0-9
# of every condition of every experiment at dcbdcf3 and at the restructured code, and the full
# matrices of the six `make reproduce` experiments at 7c3b329 (docs/results.md,
# "Reproducibility"). Rows that differed for a cause that could be removed are not here: the
# cause was fixed or the rows regenerated (`make reference`), as docs/results.md says.
# Trials cut by a wall-clock limit on either side are left out by diff without being listed.
qs_planning:
  - condition: cc-snopt
    trials: [8, 9, 17, 36, 56, 58, 79, 85, 98]
    reason: >
      SNOPT runs these for 12-20 s, against the trial's time limit of 20 s (SNOPT's own Time
      limit 18 s), so whether it converges, stops at its 1000-iteration limit, stops at its
      time limit or is killed by the sandbox depends on the machine's speed: trial 9 timed
      out in the reference and stopped by iterations in a run here, 56 the other way round,
      8 (12.5 s and converged in the reference) timed out in a run with both cores loaded;
      the others ran longer than half the limit.
hw_line: &real_time
  - condition: "*"
    trials: [0]
    reason: >
      A hardware trial runs in real time against the simulated rig: the controller acts on the
      poses that reached it by each period's deadline, so the path, every metric and whether a
      stop rule fires depend on the machine's load. Over two full runs (765ea98, 6d0a373) the
      real-time iterations and the tracking variant's second form kept every outcome; the
      paper's controller by IPOPT (30 and 15 Hz) changed on five of twelve trials, the first
      tracking form on one of six (docs/results.md, "Fig. 4(b), 5, 6").
hw_circle: *real_time
hw_letters: *real_time
