# mk/fuzz.mk - coverage-guided fuzzing (issue 16): libFuzzer harnesses in fuzz/harness/, built
# with Debian's clang (-fsanitize=fuzzer,address,undefined), seed corpora in fuzz/corpus/<target>/,
# every crash or timeout ever found (minimised) in fuzz/regressions/<target>/.
#
#   make fuzz                      every target for FUZZ_SECONDS (default 600) each, one after the
#                                  other, one process (-jobs=1 -workers=1: the machine is shared);
#                                  the working corpus grows in $(BUILD)/fuzz/corpus/<target>/, a
#                                  crash lands in $(BUILD)/fuzz/artifacts/<target>/ and fails the run
#   make fuzz FUZZ_TARGETS=tick    only those targets; FUZZ_SECONDS=20 is CI's short run;
#                                  FUZZ_RUNS=10000000 stops a target after that many executions
#   make fuzz-long                 the long run of fuzz/results.md: every C target until
#                                  FUZZ_LONG_RUNS executions (1e7) or FUZZ_LONG_SECONDS (1800) each,
#                                  whichever comes first, under nice -n 19, one at a time; its own
#                                  working corpus and logs in $(BUILD)/fuzz/long/, one line per
#                                  target in $(BUILD)/fuzz/long/summary.txt
#   make fuzz-build                the binaries only: $(BUILD)/fuzz/bin/<target> (libFuzzer) and
#                                  $(BUILD)/fuzz/bin/<target>-replay (the same harness without the
#                                  fuzzer's main: replays files, fuzz/harness/standalone_main.c)
#
# make test runs fuzz/run_regressions.sh: every <target>-replay over fuzz/regressions/<target>/ and
# fuzz/corpus/<target>/ (one test per file), and the Python importers' check over theirs.
# The Python importers (tools/traces: bvh, kinect2, k4abt) are fuzzed with atheris (pinned in
# tools/requirements.txt): fuzz/py/fuzz_traces.py, targets py_bvh, py_kinect2, py_k4abt.

include mk/lcmtypes.mk

FUZZ_SECONDS ?= 600
FUZZ_RUNS    ?=
FUZZ_CC      ?= clang
FUZZ_CXX     ?= clang++
FUZZ_DIR     := $(BUILD)/fuzz
FUZZ_C_TARGETS  := scenario trace_csv cell_json fwcli fwh_raw fwh_struct replay_log tick
FUZZ_PY_TARGETS := py_bvh py_kinect2 py_k4abt
FUZZ_TARGETS ?= $(FUZZ_C_TARGETS) $(FUZZ_PY_TARGETS)

# Every object is instrumented for coverage (fuzzer-no-link) and the sanitizers; the two link
# steps add libFuzzer's engine (fuzz) or the standalone driver (replay).
FUZZ_SAN      := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_INST     := -fsanitize=fuzzer-no-link $(FUZZ_SAN)
FUZZ_INC      := $(FW_INC) -Ifirmware/port/host -Ifirmware/port/host/fw_host -I$(LCMTYPES_DIR)/c -Ilcmtypes \
                 -Itools/fwcli -Itools/replay -Ifuzz/harness -I.
# FUZZ_EXTRA: extra flags of a harness build (fuzz/check_breaks.sh: -DFUZZ_SKIP_I3)
FUZZ_EXTRA    ?=
FUZZ_CFLAGS   := -std=c11 -O1 -g -ffp-contract=off -fno-math-errno $(FUZZ_INST) $(FUZZ_INC) $(FUZZ_EXTRA)
FUZZ_CXXFLAGS := -std=c++17 -O1 -g -ffp-contract=off $(FUZZ_INST) $(FUZZ_INC) -isystem /usr/include/eigen3
# the harnesses themselves: warnings are errors
FUZZ_HARNESS_WARN := -Wall -Wextra -Werror

FUZZ_OBJ := $(FUZZ_DIR)/obj
fuzz_obj = $(patsubst %.c,$(FUZZ_OBJ)/%.o,$(patsubst %.cpp,$(FUZZ_OBJ)/%.o,$(1)))

$(FUZZ_OBJ)/fuzz/harness/%.o: fuzz/harness/%.c $(LCMTYPES_STAMP)
	@mkdir -p $(@D)
	@echo "  CC  [fuzz] $<"
	$(Q)$(FUZZ_CC) $(FUZZ_CFLAGS) $(FUZZ_HARNESS_WARN) -MMD -MP -c $< -o $@

$(FUZZ_OBJ)/fuzz/harness/%.o: fuzz/harness/%.cpp
	@mkdir -p $(@D)
	@echo "  CXX [fuzz] $<"
	$(Q)$(FUZZ_CXX) $(FUZZ_CXXFLAGS) $(FUZZ_HARNESS_WARN) -MMD -MP -c $< -o $@

$(FUZZ_OBJ)/$(LCMTYPES_DIR)/c/%.o: $(LCMTYPES_DIR)/c/%.c $(LCMTYPES_STAMP)
	@mkdir -p $(@D)
	@echo "  CC  [fuzz] $<"
	$(Q)$(FUZZ_CC) $(FUZZ_CFLAGS) -Wno-unused-parameter -MMD -MP -c $< -o $@

$(FUZZ_OBJ)/%.o: %.c $(LCMTYPES_STAMP)
	@mkdir -p $(@D)
	@echo "  CC  [fuzz] $<"
	$(Q)$(FUZZ_CC) $(FUZZ_CFLAGS) -MMD -MP -c $< -o $@

$(FUZZ_OBJ)/%.o: %.cpp
	@mkdir -p $(@D)
	@echo "  CXX [fuzz] $<"
	$(Q)$(FUZZ_CXX) $(FUZZ_CXXFLAGS) -MMD -MP -c $< -o $@

# Archives: the firmware cores, the host port, the LCM types with CRC and authentication.
FUZZ_FW_LIB   := $(FUZZ_DIR)/libfw.a
FUZZ_PORT_LIB := $(FUZZ_DIR)/libport.a
FUZZ_LCM_LIB  := $(FUZZ_DIR)/liblcmt.a
FUZZ_PORT_SRCS := firmware/port/host/cfg_ini.c firmware/port/host/scenario.c firmware/port/host/trace_csv.c \
                  firmware/port/host/fw_host/fwh_core.c
FUZZ_LCM_SRCS  := $(LCMTYPES_GEN_C) lcmtypes/hrc_crc.c lcmtypes/hrc_auth.c lcmtypes/hrc_counts.c

$(FUZZ_FW_LIB): $(call fuzz_obj,$(FW_SRCS))
	@rm -f $@
	$(Q)ar rcs $@ $^
$(FUZZ_PORT_LIB): $(call fuzz_obj,$(FUZZ_PORT_SRCS))
	@rm -f $@
	$(Q)ar rcs $@ $^
$(FUZZ_LCM_LIB): $(call fuzz_obj,$(FUZZ_LCM_SRCS))
	@rm -f $@
	$(Q)ar rcs $@ $^

FUZZ_COMMON := fuzz/harness/fuzz_hal.c
# Per target: its sources (harness first) and libraries, after the archives.
fuzz_srcs_scenario   := fuzz/harness/fuzz_scenario.c
fuzz_libs_scenario   := $(FUZZ_PORT_LIB) $(FUZZ_FW_LIB) -lm
fuzz_srcs_trace_csv  := fuzz/harness/fuzz_trace_csv.c
fuzz_libs_trace_csv  := $(FUZZ_PORT_LIB) $(FUZZ_FW_LIB) -lm
fuzz_srcs_cell_json  := fuzz/harness/fuzz_cell_json.cpp hostsim/cell.cpp
fuzz_libs_cell_json  := -lcjson -lm
fuzz_srcs_fwcli      := fuzz/harness/fuzz_fwcli.c $(filter-out tools/fwcli/fwcli.c,$(FWCLI_SRCS))
fuzz_libs_fwcli      := $(FUZZ_FW_LIB) -lcjson -lm
fuzz_srcs_fwh_raw    := fuzz/harness/fuzz_fwh_raw.c
fuzz_libs_fwh_raw    := $(FUZZ_PORT_LIB) $(FUZZ_LCM_LIB) $(FUZZ_FW_LIB) -llcm -lsodium -lm
fuzz_srcs_fwh_struct := fuzz/harness/fuzz_fwh_struct.c
fuzz_libs_fwh_struct := $(FUZZ_PORT_LIB) $(FUZZ_LCM_LIB) $(FUZZ_FW_LIB) -llcm -lsodium -lm
fuzz_srcs_replay_log := fuzz/harness/fuzz_replay_log.c tools/replay/replay_check.c tools/replay/replay_fields.c
fuzz_libs_replay_log := $(FUZZ_LCM_LIB) $(FUZZ_FW_LIB) -llcm -lsodium -lm
fuzz_srcs_tick       := fuzz/harness/fuzz_tick.c
fuzz_libs_tick       := $(FUZZ_FW_LIB) -lm

# $(1) = target: $(FUZZ_DIR)/bin/$(1) and $(FUZZ_DIR)/bin/$(1)-replay
define FUZZ_TARGET
fuzz_objs_$(1) := $$(call fuzz_obj,$$(fuzz_srcs_$(1)) $(FUZZ_COMMON))
$(FUZZ_DIR)/bin/$(1): $$(fuzz_objs_$(1)) $(FUZZ_PORT_LIB) $(FUZZ_LCM_LIB) $(FUZZ_FW_LIB)
	@mkdir -p $$(@D)
	@echo "  LD  [fuzz] $$@"
	$(Q)$(FUZZ_CXX) -fsanitize=fuzzer $(FUZZ_SAN) $$(fuzz_objs_$(1)) $$(fuzz_libs_$(1)) -o $$@
$(FUZZ_DIR)/bin/$(1)-replay: $$(fuzz_objs_$(1)) $(FUZZ_OBJ)/fuzz/harness/standalone_main.o $(FUZZ_PORT_LIB) \
                             $(FUZZ_LCM_LIB) $(FUZZ_FW_LIB)
	@mkdir -p $$(@D)
	@echo "  LD  [fuzz] $$@"
	$(Q)$(FUZZ_CXX) $(FUZZ_SAN) $$(fuzz_objs_$(1)) $(FUZZ_OBJ)/fuzz/harness/standalone_main.o $$(fuzz_libs_$(1)) -o $$@
-include $$(fuzz_objs_$(1):.o=.d)
endef
$(foreach t,$(FUZZ_C_TARGETS),$(eval $(call FUZZ_TARGET,$(t))))
FUZZ_DEP_OBJS := $(call fuzz_obj,$(FW_SRCS) $(FUZZ_PORT_SRCS) fuzz/harness/standalone_main.c)
-include $(FUZZ_DEP_OBJS:.o=.d)

FUZZ_BINS        := $(addprefix $(FUZZ_DIR)/bin/,$(FUZZ_C_TARGETS))
FUZZ_REPLAY_BINS := $(addsuffix -replay,$(FUZZ_BINS))

FUZZ_LONG_RUNS    ?= 10000000
FUZZ_LONG_SECONDS ?= 1800
FUZZ_LONG_TARGETS ?= $(FUZZ_C_TARGETS)

.PHONY: fuzz fuzz-long fuzz-build
fuzz-build: check-deps $(FUZZ_BINS) $(FUZZ_REPLAY_BINS)

fuzz: check-deps $(BUILD)/venv/.stamp
	@$(MAKE) --no-print-directory -j$(JOBS) $(FUZZ_BINS)
	@FUZZ_DIR=$(FUZZ_DIR) VENV_PY=$(BUILD)/venv/bin/python FUZZ_RUNS=$(FUZZ_RUNS) fuzz/run.sh $(FUZZ_SECONDS) $(FUZZ_TARGETS)

fuzz-long: check-deps $(BUILD)/venv/.stamp
	@$(MAKE) --no-print-directory -j$(JOBS) $(FUZZ_BINS)
	@FUZZ_DIR=$(FUZZ_DIR) FUZZ_WORK=$(FUZZ_DIR)/long VENV_PY=$(BUILD)/venv/bin/python FUZZ_RUNS=$(FUZZ_LONG_RUNS) \
	  nice -n 19 fuzz/run.sh $(FUZZ_LONG_SECONDS) $(FUZZ_LONG_TARGETS)

# make test: the regression inputs and seeds through the replay binaries (after the CMocka tests)
ifneq ($(FW_FULL),)
HOST_EXTRA += $(FUZZ_REPLAY_BINS)
EXTRA_TEST_SCRIPTS += fuzz/run_regressions.sh
endif
export FUZZ_DIR
