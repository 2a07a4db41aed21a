# mk/coverage.mk - make coverage: statement and branch coverage of firmware/ by the CMocka suites
# (issue 17 item 1; IEC 61508-3 Table B.2: statement and branch coverage at SIL 2-3).
#
#   make coverage                 build the suites with gcov into $(BUILD)/cov (-O0 --coverage),
#                                 run them, write $(COV_OUT)/coverage.html (per-file details),
#                                 coverage.txt (statements and branches per file), exclusions.md
#                                 (every GCOVR_EXCL marker with its reason) and fail when a
#                                 threshold is missed; the last line is the figure
#   make COV_OUT=/tmp/c coverage  the report elsewhere
#
# The build is the host double build's flags with -O0 --coverage (the strict warning set stays on
# firmware/), the tests are every C suite of tests/<module> and tests/port (the host port library
# built the same way). What is measured: firmware/{core,kin,ik,traj,safety,ctrl,sim} and
# firmware/port/host/*.c. Not measured here: firmware/port/host/fw_host (a separate process,
# exercised by the pytest suites over LCM), firmware/port/cortex-m (the target image, tested
# under qemu). Thresholds (assurance/coverage_check.py): firmware/safety and firmware/ctrl 100 %
# of statements and >= 95 % of branches; every other module >= 95 % of statements.
COV_BUILD := $(BUILD)/cov
COV_OUT   ?= $(COV_BUILD)/report
COV_FLAGS := -O0 --coverage
COV_TEST_SRCS := $(FW_TEST_SRCS) $(filter tests/port/%,$(TEST_C_SRCS))

$(eval $(call VARIANT,cov,$(COV_FLAGS),$(COV_FLAGS),--coverage $(PORT_LIBS),$(COV_TEST_SRCS),$(COV_BUILD)/libfwport.a))

# The host port library with coverage (more specific than the variant's firmware/% rule). At -O0
# gcc's -Wformat-truncation sees no bound on a path snprintf copies (scenario.c checks the length
# first): that one warning is off here, the -O2 builds keep it.
COV_PORT_OBJS := $(patsubst %.c,$(COV_BUILD)/obj/%.o,$(PORT_HOST_SRCS))
$(COV_BUILD)/obj/firmware/port/host/%.o: firmware/port/host/%.c
	@mkdir -p $(@D)
	@echo "  CC  [cov port] $<"
	$(Q)$(CC) $(PORT_CFLAGS) $(COV_FLAGS) -Wno-format-truncation -MMD -MP -c $< -o $@

$(COV_BUILD)/libfwport.a: $(COV_PORT_OBJS)
	@rm -f $@
	$(Q)ar rcs $@ $^

-include $(COV_PORT_OBJS:.o=.d)

COV_VENV := $(BUILD)/venv
GCOVR    := $(COV_VENV)/bin/gcovr

.PHONY: coverage coverage-build
coverage-build: check-deps $(COV_VENV)/.stamp
	@$(MAKE) --no-print-directory -j$(JOBS) $(cov_TESTS)

coverage: coverage-build
	@find $(COV_BUILD) -name '*.gcda' -delete
	@FW_BUILD=$(COV_BUILD) scripts/run_tests.sh $(cov_TESTS) > $(COV_BUILD)/tests.log 2>&1; \
	  rc=$$?; tail -n 1 $(COV_BUILD)/tests.log; \
	  if [ $$rc -ne 0 ]; then echo "coverage: a suite failed (see $(COV_BUILD)/tests.log)"; exit 1; fi
	@mkdir -p $(COV_OUT)
	$(Q)$(GCOVR) --root . --object-directory $(COV_BUILD)/obj \
	  --filter 'firmware/(core|kin|ik|traj|safety|ctrl|sim)/' --filter 'firmware/port/host/[^/]*\.c' \
	  --exclude-unreachable-branches \
	  --json-summary $(COV_OUT)/coverage.json --html-details $(COV_OUT)/coverage.html \
	  --txt $(COV_OUT)/coverage_lines.txt --print-summary > $(COV_OUT)/gcovr.log
	$(Q)$(COV_VENV)/bin/python assurance/coverage_check.py $(COV_OUT)/coverage.json --out $(COV_OUT)
