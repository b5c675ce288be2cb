# Every target bootstraps the virtual environment it needs from nothing (pinned versions in
# pyproject.toml). Results go to results/<experiment>/; results/reference/ is read-only.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
EXPERIMENTS := experiments/qs_planning.yaml experiments/fig3_line.yaml experiments/fig3_eight.yaml \
               experiments/fig3_eight_tracking.yaml experiments/eight_at_speed.yaml \
               experiments/eight_at_speed_mujoco.yaml \
               experiments/fig3_line_mujoco.yaml \
               experiments/fig3_eight_mujoco.yaml experiments/table1_contact_activation.yaml \
               experiments/table1_friction.yaml experiments/table1_start_faces.yaml \
               experiments/table1_stage_solver.yaml experiments/table1_execution_activation.yaml \
               experiments/table1_execution_friction.yaml \
               experiments/table1_gap_rate_activation.yaml experiments/table1_gap_rate_friction.yaml \
               experiments/table1_gap_rate_snopt_activation.yaml \
               experiments/table1_gap_rate_snopt_friction.yaml \
               experiments/table1_gap_rate_paper_activation.yaml \
               experiments/table1_gap_rate_paper_friction.yaml \
               experiments/table1_closed_loop_paper_friction.yaml \
               experiments/table1_trapezoidal_activation.yaml \
               experiments/table1_trapezoidal_friction.yaml \
               experiments/table1_closed_loop_activation.yaml \
               experiments/table1_closed_loop_friction.yaml \
               experiments/contact_candidates.yaml experiments/hw_line.yaml \
               experiments/hw_circle.yaml experiments/hw_letters.yaml \
               experiments/hw_camera_study.yaml experiments/snopt_mpc_step.yaml \
               experiments/hw_ipopt_steps.yaml
HARDWARE := experiments/hw_line.yaml experiments/hw_circle.yaml experiments/hw_letters.yaml
EXP ?= qs_planning
RUN_FLAGS ?=
BENCH_FLAGS ?=

.PHONY: setup test test-all qs-planning fig3 fig3-h003 fig3-mujoco fig4 tracking-at-speed table1 table1-strict table1-execution table1-start-faces table1-stage-solver candidates hardware-sim hardware-steps hardware-camera reproduce report reference bench view screenshots check clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --upgrade pip
	$(VENV)/bin/pip install --quiet -e '.[snopt]'
	touch $@

setup: $(STAMP)

test: setup                       ## fast test suite (a few minutes)
	$(PY) -m pytest

test-slow: setup                  ## the slow tests only (real-time rig trials, long runs)
	$(PY) -m pytest -m slow

test-all: setup                   ## every test, the slow ones included
	$(PY) -m pytest -m ""

check: setup                      ## validate every experiment file, print the run matrices
	@for f in $(EXPERIMENTS); do $(PY) -m pipeline check $$f || exit 1; done

qs-planning: setup                ## quasi-static planning table (paper sections 3.3, 3.4)
	$(PY) -m pipeline run experiments/qs_planning.yaml $(RUN_FLAGS)

fig3: setup                       ## Fig. 3: line (100 perturbed starts) and eight, NLP-STC vs NLP-CC vs MIQP
	$(PY) -m pipeline run experiments/fig3_line.yaml $(RUN_FLAGS)
	$(PY) -m pipeline run experiments/fig3_eight.yaml $(RUN_FLAGS)
	$(PY) -m pipeline run experiments/fig3_eight_tracking.yaml $(RUN_FLAGS)
	$(PY) -m pipeline.figures fig3 experiments/fig3_line.yaml experiments/fig3_eight.yaml

fig3-h003: setup                  ## Fig. 3 with h = 0.03 s (Hogan & Rodriguez's step); tables only
	$(PY) -m pipeline run experiments/fig3_line_h003.yaml $(RUN_FLAGS)
	$(PY) -m pipeline run experiments/fig3_eight_h003.yaml $(RUN_FLAGS)

fig3-mujoco: setup                ## Fig. 3's experiments against the MuJoCo plant; tables only
	$(PY) -m pipeline run experiments/fig3_line_mujoco.yaml $(RUN_FLAGS)
	$(PY) -m pipeline run experiments/fig3_eight_mujoco.yaml $(RUN_FLAGS)

fig4: setup                       ## Fig. 4(a): the eight's reference and actual paths (reuses fig3's episodes)
	$(PY) -m pipeline run experiments/fig3_eight.yaml $(RUN_FLAGS)
	$(PY) -m pipeline.figures fig4 experiments/fig3_eight.yaml

tracking-at-speed: setup         ## the eight at 0.18 m/s: the paper's input cost against the tracking variant (deviation cost)
	$(PY) -m pipeline run experiments/eight_at_speed.yaml $(RUN_FLAGS)
	$(PY) -m pipeline run experiments/eight_at_speed_mujoco.yaml $(RUN_FLAGS)

table1: setup                     ## Table 1 as the paper ran it: IFOPT's solver settings, activation (5) as written (100 goals a column)
	@start=$$(date +%s); \
	$(PY) -m pipeline run experiments/table1_contact_activation.yaml --only 'paper_*' $(RUN_FLAGS) || exit 1; \
	$(PY) -m pipeline run experiments/table1_friction.yaml --only 'paper_*' $(RUN_FLAGS) || exit 1; \
	echo "make table1: total $$(( $$(date +%s) - start )) s"

table1-strict: setup              ## Table 1's strict columns: exact-Hessian IPOPT and SNOPT at 1e-6, every variant (100 goals a column)
	@start=$$(date +%s); \
	$(PY) -m pipeline run experiments/table1_contact_activation.yaml --only '[!p]*' $(RUN_FLAGS) || exit 1; \
	$(PY) -m pipeline run experiments/table1_friction.yaml --only '[!p]*' $(RUN_FLAGS) || exit 1; \
	echo "make table1-strict: total $$(( $$(date +%s) - start )) s"

# the three-way table's experiments in threes: today's, the variant's, the closed loop's (- where
# none was run), per Table 1 half and setup (strict IPOPT, strict SNOPT, the paper's)
WAYS := experiments/table1_contact_activation.yaml experiments/table1_gap_rate_activation.yaml \
          experiments/table1_closed_loop_activation.yaml \
        experiments/table1_contact_activation.yaml experiments/table1_gap_rate_snopt_activation.yaml - \
        experiments/table1_contact_activation.yaml experiments/table1_gap_rate_paper_activation.yaml - \
        experiments/table1_friction.yaml experiments/table1_gap_rate_friction.yaml \
          experiments/table1_closed_loop_friction.yaml \
        experiments/table1_friction.yaml experiments/table1_gap_rate_snopt_friction.yaml - \
        experiments/table1_friction.yaml experiments/table1_gap_rate_paper_friction.yaml \
          experiments/table1_closed_loop_paper_friction.yaml

table1-execution: setup           ## why Table 1's plans fail in MuJoCo (the paper's IPOPT columns replayed five ways, each without one cause); plans that execute: the gap-rate and trapezoidal variants, closed loop; the three-way table
	@for half in activation friction; do \
	  for f in execution gap_rate gap_rate_snopt gap_rate_paper trapezoidal closed_loop; do \
	    $(PY) -m pipeline run experiments/table1_$${f}_$${half}.yaml $(RUN_FLAGS) || exit 1; done; done
	$(PY) -m pipeline run experiments/table1_closed_loop_paper_friction.yaml $(RUN_FLAGS)
	$(PY) -m pipeline.figures execution experiments/table1_execution_activation.yaml experiments/table1_execution_friction.yaml
	$(PY) -m pipeline.figures ways $(WAYS)

table1-start-faces: setup         ## Table 1's translation task with the tip starting beside a side face
	$(PY) -m pipeline run experiments/table1_start_faces.yaml $(RUN_FLAGS)

table1-stage-solver: setup        ## Table 1's friction task on its stage-structured form: IPOPT against Fatrop
	$(PY) -m pipeline run experiments/table1_stage_solver.yaml $(RUN_FLAGS)

candidates: setup                 ## time and success against the number of contact candidates (results/candidates.png)
	$(PY) -m pipeline run experiments/contact_candidates.yaml $(RUN_FLAGS)
	$(PY) -m pipeline.figures candidates experiments/contact_candidates.yaml

hardware-sim: setup               ## the hardware trials against the simulated rig, in real time (Fig. 4(b), 5, 6; results/fig5.png, fig6.png)
	@for f in $(HARDWARE); do $(PY) -m pipeline run $$f $(RUN_FLAGS) || exit 1; done
	$(PY) -m pipeline.figures paths fig5 experiments/hw_line.yaml experiments/hw_circle.yaml
	$(PY) -m pipeline.figures paths fig6 experiments/hw_letters.yaml

hardware-steps: setup             ## the rig's controllers offline, every step kept: SNOPT's and IPOPT's step, where IPOPT's grows
	$(PY) -m pipeline run experiments/snopt_mpc_step.yaml $(RUN_FLAGS)
	$(PY) -m pipeline run experiments/hw_ipopt_steps.yaml $(RUN_FLAGS)

hardware-camera: setup            ## tracking error against the tracker's latency and noise (a grid, the simulated rig)
	$(PY) -m pipeline run experiments/hw_camera_study.yaml $(RUN_FLAGS)
	$(PY) -m pipeline.figures camera experiments/hw_camera_study.yaml

reproduce: setup                  ## every implemented table and figure, then results/REPORT.md
	@start=$$(date +%s); \
	for f in $(EXPERIMENTS); do $(PY) -m pipeline run $$f $(RUN_FLAGS) || exit 1; done; \
	$(PY) -m pipeline.figures fig3 experiments/fig3_line.yaml experiments/fig3_eight.yaml; \
	$(PY) -m pipeline.figures fig4 experiments/fig3_eight.yaml; \
	$(PY) -m pipeline.figures candidates experiments/contact_candidates.yaml; \
	$(PY) -m pipeline.figures paths fig5 experiments/hw_line.yaml experiments/hw_circle.yaml; \
	$(PY) -m pipeline.figures paths fig6 experiments/hw_letters.yaml; \
	$(PY) -m pipeline.figures camera experiments/hw_camera_study.yaml; \
	$(PY) -m pipeline.figures execution experiments/table1_execution_activation.yaml experiments/table1_execution_friction.yaml; \
	$(PY) -m pipeline.figures ways $(WAYS); \
	$(PY) -m pipeline.summary $(EXPERIMENTS); \
	echo "make reproduce: total $$(( $$(date +%s) - start )) s"

report: setup                     ## rebuild results/REPORT.md from stored rows
	$(PY) -m pipeline.summary $(EXPERIMENTS)

reference: setup                  ## regenerate results/reference/EXP from a fresh run: make reference EXP=fig3_line [ONLY='nlp_*']
	$(PY) -m pipeline run experiments/$(EXP).yaml $(if $(ONLY),--only '$(ONLY)') $(RUN_FLAGS)
	$(PY) -m pipeline.reference experiments/$(EXP).yaml $(if $(ONLY),--only '$(ONLY)')

bench: setup                      ## speed figures, side by side in one run
	$(PY) -m pipeline.bench $(BENCH_FLAGS)

view: setup                       ## open the recordings of one experiment: make view EXP=qs_planning
	$(VENV)/bin/rerun results/$(EXP)/*.rrd

screenshots: setup                ## docs/screenshots/: each recording kind's default layout in the Rerun web viewer (headless Chromium)
	cd tools/screenshots && npm ci --no-audit --no-fund --silent
	$(PY) tools/screenshots/take.py

clean:                            ## remove fresh results (keeps results/reference)
	find results -mindepth 1 -maxdepth 1 ! -name reference ! -name README.md -exec rm -rf {} +
