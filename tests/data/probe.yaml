# Executor probe: trials that succeed, raise, crash and hang (tests only).
name: probe
seed: 7
trials: 3
time_limit_s: 2
task: {kind: probe}
conditions:
  - name: ok
    formulation: {kind: probe, behaviour: ok, sleep_s: 0.2}
  - name: raises
    formulation: {kind: probe, behaviour: raise}
  - name: crashes
    formulation: {kind: probe, behaviour: crash}
  - name: hangs
    formulation: {kind: probe, behaviour: hang}
