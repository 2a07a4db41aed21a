# mk/calibrate.mk - threshold and dwell calibration (issue 14) on the campaign engine.
#
#   make calibrate     the thesis' settings, T_release = 0 and CALIBRATE_POINTS seeded
#                      Latin-hypercube points, CALIBRATE_N episodes each (campaign/calibrate,
#                      README "Calibrating a cell"), into campaign/calibration/<date>-<commit>/
#   make calibrate CALIBRATE_ARGS="--overlay cell.ini --confirm 30000"   a cell's own keys under
#                      every point, and the confirmation campaign at the recommendation
# (mk/*.mk are read in name order: this file comes before campaign.mk and python.mk, so the
# prerequisites are spelled out rather than taken from their variables.)
CALIBRATE_POINTS ?= 24
CALIBRATE_N      ?= 500
CALIBRATE_ARGS   ?=
CALIBRATE_PY      = PYTHONPATH=$(abspath .) MPLBACKEND=Agg $(BUILD)/venv/bin/python -m campaign.calibrate

.PHONY: calibrate
calibrate: $(BUILD)/bin/fwcampaign $(BUILD)/venv/.stamp
	$(CALIBRATE_PY) --points $(CALIBRATE_POINTS) --n $(CALIBRATE_N) \
	  $(if $(CAMPAIGN_SCHEDULER),--scheduler $(CAMPAIGN_SCHEDULER)) $(if $(CAMPAIGN_WORKERS),--workers $(CAMPAIGN_WORKERS)) \
	  --work $(abspath $(BUILD))/calibrate $(CALIBRATE_ARGS)

# make test: the calibration's pytest suite (a 3-point sweep with a deliberately infeasible point)
ifneq ($(FW_FULL),)
EXTRA_TEST_SCRIPTS += tests/calibrate/run_pytest.sh
endif
