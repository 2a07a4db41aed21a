# mk/assure.mk - make trace, make verify, make mutate (issue 17; make coverage is mk/coverage.mk).
#
#   make trace    docs/requirements.md against the "verifies: REQ-..." tags of the tests and the
#                 spin model (assurance/trace.py); fails on an untested requirement or an unknown
#                 id; writes $(BUILD)/trace/matrix.md
#   make verify   spin over assurance/spin/supervisor.pml (assurance/spin/run_spin.sh: the LTL
#                 properties, no deadlock, every mode reachable, two broken models caught), the
#                 conformance test (the firmware's safety_sup_step against the model's step on
#                 1e6 seeded sequences), then Frama-C EVA over firmware/safety
#                 (assurance/eva/run_eva.sh, alarms justified in docs/eva.md); report in
#                 $(BUILD)/verify
#   make mutate   universalmutator over firmware/safety and firmware/ctrl (assurance/mutate.py):
#                 MUTATE_SAMPLE=N mutants run per file, drawn in the order MUTATE_SEED gives (default 20 and 17; 0:
#                 all; stillborn and equivalent ones are not counted), each built and run against the
#                 safety and ctrl suites only, at nice 19;
#                 MUTATE_FILES="a.c b.c" narrows the files; report in $(BUILD)/mutate
.PHONY: trace verify verify-spin verify-eva mutate

trace:
	@$(PYTHON3) assurance/trace.py --out $(BUILD)/trace

VERIFY_OUT := $(BUILD)/verify
CONF_TEST  := $(BUILD)/host/tests/safety/test_sup_conformance

verify-spin:
	@assurance/spin/run_spin.sh $(VERIFY_OUT)

verify-eva:
	@assurance/eva/run_eva.sh $(VERIFY_OUT)

verify: check-deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(CONF_TEST)
	@assurance/spin/run_spin.sh $(VERIFY_OUT)
	@$(CONF_TEST) > $(VERIFY_OUT)/conformance.log 2>&1; rc=$$?; grep '^conformance:' $(VERIFY_OUT)/conformance.log; \
	  if [ $$rc -ne 0 ]; then tail -n 30 $(VERIFY_OUT)/conformance.log; exit 1; fi
	@assurance/eva/run_eva.sh $(VERIFY_OUT)
	@echo "verify: spin, conformance and EVA passed (reports in $(VERIFY_OUT))"

MUTATE_SAMPLE ?= 20
MUTATE_SEED   ?= 17
MUTATE_FILES  ?=
mutate: check-deps $(VENV_STAMP)
	@nice -n 19 $(VENV_PY) assurance/mutate.py --sample $(MUTATE_SAMPLE) --seed $(MUTATE_SEED) \
	  --out $(BUILD)/mutate --venv $(VENV_DIR) $(if $(MUTATE_FILES),--files $(MUTATE_FILES))
