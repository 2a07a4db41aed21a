# mk/run.mk - make run: the host-in-the-loop scenario (default S4) with its report.
#   make run                 S4, lockstep (bit-reproducible)
#   make run SCENARIO=s2     any data/scenarios/<name>.ini (or a path)
#   make run MODE=free-run   real-time pacing, fw_host on the real clock (SCHED_FIFO if permitted)
#   make run OVERLAY=FILE    scenario keys over the scenario's (e.g. make calibrate's recommended.ini)
#   make spy LOG=FILE        the LCM spy on a log (or live: make spy)
SCENARIO ?= s4
MODE     ?= lockstep
OVERLAY  ?=

.PHONY: run spy
run: check-deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(BUILD)/bin/fw_host $(BUILD)/bin/hostsim $(VENV_STAMP) $(LCMTYPES_STAMP) \
	  $(if $(OVERLAY),$(BUILD)/bin/fwsim)
	@MODE=$(MODE) OVERLAY="$(OVERLAY)" VENV_PY=$(VENV_PY) scripts/run_scenario.sh $(SCENARIO) $(BUILD)

spy: check-deps $(BUILD)/bin/spy
	@$(BUILD)/bin/spy $(LOG)
