# Top-level Makefile: HRC safety supervisor and controller firmware for the Franka Panda.
#
#   make          host (double) firmware library, fwcli, tools and tests into build/
#   make test     build and run every test: double, float and ASan+UBSan builds
#   make target   cross-compile the firmware cores for a Cortex-M7 (float) and print sizes
#   make lint     cppcheck (+ MISRA addon) and the strict warning set over firmware/
#   make urdf     regenerate data/panda.urdf, tools/panda_facts.py and tools/hrc_channels.py from the
#                 firmware's constants and lcmtypes/hrc_channels.h
#   make deps     install missing Debian packages (the other targets do this themselves)
#   make clean
#
# Variants (each in build/<variant>/): host = double, float = FW_REAL_FLOAT on the host,
# asan = double with AddressSanitizer + UndefinedBehaviorSanitizer, target = Cortex-M7.

BUILD   ?= build
CC      ?= cc
CXX     ?= c++
ARM_CC  ?= arm-none-eabi-gcc
ARM_AR  ?= arm-none-eabi-ar
ARM_SIZE ?= arm-none-eabi-size
JOBS    ?= 2
V       ?= 0
# Quiet by default ("  CC  file"); make V=1 prints the full commands.
ifeq ($(V),1)
Q :=
else
Q := @
endif

# ---- firmware sources: every .c in the pure cores (ports are built by their own rules) ----
# FW_MODULES and TEST_DIRS may be narrowed on the command line to build a subset while another
# module is being worked on, e.g. make BUILD=build-ik FW_MODULES="core kin ik" TEST_DIRS=ik test
ALL_FW_MODULES := core kin ik traj safety ctrl sim
FW_MODULES ?= $(ALL_FW_MODULES)
# FW_FULL is 1 when every module is built: the host port, fwcli, fwsim, fw_host and the tools
# need all of them, so a narrowed build leaves them (and their tests) out.
FW_FULL    := $(if $(filter-out $(FW_MODULES),$(ALL_FW_MODULES)),,1)
# (tests/sim holds the host simulator's tests, built by mk/hostsim.mk, not firmware/sim's)
TEST_DIRS  ?= $(filter-out sim,$(FW_MODULES)) $(if $(FW_FULL),port tools)
FW_DIRS    := $(addprefix firmware/,$(FW_MODULES))
# The archives depend on the module set: a narrowed build followed by a full one in the same
# BUILD directory must re-archive (the objects alone would look up to date).
FW_SET_STAMP := $(BUILD)/.fw_modules
$(shell mkdir -p $(BUILD) && (echo "$(FW_MODULES)" | cmp -s - $(FW_SET_STAMP) || echo "$(FW_MODULES)" > $(FW_SET_STAMP)))
FW_SRCS    := $(sort $(foreach d,$(FW_DIRS),$(wildcard $(d)/*.c)))
FW_INC     := $(addprefix -Ifirmware/,$(ALL_FW_MODULES))

# The strict warning set is the firmware's lint floor: it applies to every build of the cores.
# -Wswitch-enum: a switch over an enum names every value (a new supervisor mode, SAFETY_MODE_LIST,
# does not build until the transition function has its case).
FW_WARN := -Wall -Wextra -Werror -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion \
           -pedantic -Wstrict-prototypes -Wmissing-prototypes -Wvla -Wcast-qual -Wundef -Wswitch-enum
# No FMA contraction: the same source gives the same bits on every build of one arithmetic.
FW_CFLAGS := -std=c11 -O2 -g $(FW_WARN) -ffp-contract=off -fno-math-errno -fno-common $(FW_INC)

# ---- tests: tests/<module>/test_*.c (C, CMocka) and tests/**/test_*.cpp (C++, Eigen/urdfdom) ----
TEST_C_SRCS   := $(sort $(foreach d,$(TEST_DIRS),$(wildcard tests/$(d)/test_*.c)))
# Tests of the tools (they run the host binaries) are built in the host variant only.
HOST_ONLY_TEST_SRCS := $(filter tests/tools/% tests/port/%,$(TEST_C_SRCS))
FW_TEST_SRCS  := $(filter-out $(HOST_ONLY_TEST_SRCS),$(TEST_C_SRCS))
TEST_CXX_SRCS := $(sort $(foreach d,$(TEST_DIRS),$(wildcard tests/$(d)/test_*.cpp)))
SUPPORT_SRCS  := $(sort $(wildcard tests/support/*.c))
TEST_INC      := $(FW_INC) -Ifirmware/port/host -Itests/support
TEST_CFLAGS   := -std=c11 -O2 -g -Wall -Wextra -Werror -Wno-unused-function -ffp-contract=off $(TEST_INC)
TEST_CXXFLAGS := -std=c++17 -O2 -g -Wall -Wextra -Werror -ffp-contract=off $(TEST_INC) \
                 -isystem /usr/include/eigen3
TEST_LIBS     := -lcjson -lcmocka -lm
TEST_CXX_LIBS := -lurdfdom_model -lcmocka -lm

SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer

# ---- host port (files, configuration, LCM glue): host C, may use stdio and the heap ----
PORT_HOST_SRCS := $(sort $(wildcard firmware/port/host/*.c))
PORT_HOST_OBJS := $(patsubst %.c,$(BUILD)/host/obj/%.o,$(PORT_HOST_SRCS))
PORT_CFLAGS    := -std=c11 -O2 -g -Wall -Wextra -Werror -Wshadow -ffp-contract=off -fno-math-errno \
                  $(FW_INC) -Ifirmware/port/host
PORT_LIBS      := -lsodium   # sha256.c (libsodium's SHA-256)

$(BUILD)/host/obj/firmware/port/host/%.o: firmware/port/host/%.c
	@mkdir -p $(@D)
	@echo "  CC  [port] $<"
	$(Q)$(CC) $(PORT_CFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/host/libfwport.a: $(PORT_HOST_OBJS)
	@rm -f $@
	$(Q)ar rcs $@ $^

-include $(PORT_HOST_OBJS:.o=.d)

# ---- tools ----
FWCLI_SRCS   := $(sort $(wildcard tools/fwcli/*.c))
URDFGEN_SRCS := $(sort $(wildcard tools/urdfgen/*.c))
TOOL_CFLAGS  := -std=c11 -O2 -g -Wall -Wextra -Werror -Wshadow -ffp-contract=off $(FW_INC)
CJSON_LIBS   := -lcjson

.PHONY: all deps test target lint urdf clean check-deps host-all
.DEFAULT_GOAL := all

all: check-deps host-all

check-deps:
	@scripts/deps.sh

deps:
	@scripts/deps.sh

# ---------------------------------------------------------------------------------------------
# Variant template: $(1) = name, $(2) = extra firmware flags, $(3) = extra test flags,
# $(4) = extra link flags, $(5) = test sources. Produces $(BUILD)/$(1)/libfw.a and the tests.
define VARIANT
$(1)_FW_OBJS   := $$(patsubst %.c,$(BUILD)/$(1)/obj/%.o,$(FW_SRCS))
$(1)_SUP_OBJS  := $$(patsubst %.c,$(BUILD)/$(1)/obj/%.o,$(SUPPORT_SRCS))
$(1)_TESTS     := $$(patsubst tests/%.c,$(BUILD)/$(1)/tests/%,$(5))

$(BUILD)/$(1)/obj/firmware/%.o: firmware/%.c
	@mkdir -p $$(@D)
	@echo "  CC  [$(1)] $$<"
	$(Q)$$(CC) $$(FW_CFLAGS) $(2) -MMD -MP -c $$< -o $$@

$(BUILD)/$(1)/obj/tests/%.o: tests/%.c
	@mkdir -p $$(@D)
	@echo "  CC  [$(1)] $$<"
	$(Q)$$(CC) $$(TEST_CFLAGS) $(3) -MMD -MP -c $$< -o $$@

$(BUILD)/$(1)/libfw.a: $$($(1)_FW_OBJS) $(FW_SET_STAMP)
	@rm -f $$@
	$(Q)ar rcs $$@ $$($(1)_FW_OBJS)

$(BUILD)/$(1)/tests/%: $(BUILD)/$(1)/obj/tests/%.o $$($(1)_SUP_OBJS) $(6) $(BUILD)/$(1)/libfw.a
	@mkdir -p $$(@D)
	@echo "  LD  [$(1)] $$@"
	$(Q)$$(CC) $(3) $$< $$($(1)_SUP_OBJS) $(6) $(BUILD)/$(1)/libfw.a $(4) $$(TEST_LIBS) -o $$@

-include $$($(1)_FW_OBJS:.o=.d) $$($(1)_SUP_OBJS:.o=.d)
endef

$(eval $(call VARIANT,host,,,$(PORT_LIBS),$(TEST_C_SRCS),$(if $(PORT_HOST_SRCS),$(BUILD)/host/libfwport.a)))
$(eval $(call VARIANT,float,-DFW_REAL_FLOAT,-DFW_REAL_FLOAT,,$(FW_TEST_SRCS)))
$(eval $(call VARIANT,asan,$(SAN_FLAGS),$(SAN_FLAGS),$(SAN_FLAGS),$(FW_TEST_SRCS)))

# C++ tests (Eigen references, urdfdom): host double build, and under the sanitizers.
host_CXX_TESTS := $(patsubst tests/%.cpp,$(BUILD)/host/tests/%,$(TEST_CXX_SRCS))
asan_CXX_TESTS := $(patsubst tests/%.cpp,$(BUILD)/asan/tests/%,$(TEST_CXX_SRCS))

$(BUILD)/host/tests/%: tests/%.cpp $(host_SUP_OBJS) $(BUILD)/host/libfw.a
	@mkdir -p $(@D)
	@echo "  CXX [host] $<"
	$(Q)$(CXX) $(TEST_CXXFLAGS) -MMD -MP $< $(host_SUP_OBJS) $(BUILD)/host/libfw.a $(TEST_CXX_LIBS) -o $@

$(BUILD)/asan/tests/%: tests/%.cpp $(asan_SUP_OBJS) $(BUILD)/asan/libfw.a
	@mkdir -p $(@D)
	@echo "  CXX [asan] $<"
	$(Q)$(CXX) $(TEST_CXXFLAGS) $(SAN_FLAGS) -MMD -MP $< $(asan_SUP_OBJS) $(BUILD)/asan/libfw.a $(TEST_CXX_LIBS) -o $@

# ---------------------------------------------------------------------------------------------
# Tools (host double firmware).
$(BUILD)/bin/fwcli: $(FWCLI_SRCS) $(wildcard tools/fwcli/*.h) $(BUILD)/host/libfw.a
	@mkdir -p $(@D)
	@echo "  CC  [tool] $@"
	$(Q)$(CC) $(TOOL_CFLAGS) $(FWCLI_SRCS) $(BUILD)/host/libfw.a $(CJSON_LIBS) -lm -o $@

$(BUILD)/bin/urdfgen: $(URDFGEN_SRCS) $(wildcard tools/urdfgen/*.h) lcmtypes/hrc_channels.h $(BUILD)/host/libfw.a
	@mkdir -p $(@D)
	@echo "  CC  [tool] $@"
	$(Q)$(CC) $(TOOL_CFLAGS) -Ilcmtypes $(URDFGEN_SRCS) $(BUILD)/host/libfw.a -lm -o $@

FWSIM_SRCS := $(sort $(wildcard tools/fwsim/*.c))

# fwsim --campaign-seed links the campaign's episode loop (mk/campaign.mk: libcampaign.a)
$(BUILD)/bin/fwsim: $(FWSIM_SRCS) $(wildcard tools/fwsim/*.h) $(BUILD)/tools/fwcampaign/libcampaign.a \
                    $(BUILD)/host/libfwport.a $(BUILD)/host/libfw.a
	@mkdir -p $(@D)
	@echo "  CC  [tool] $@"
	$(Q)$(CC) $(TOOL_CFLAGS) -Ifirmware/port/host -Itools/fwcampaign $(FWSIM_SRCS) $(BUILD)/tools/fwcampaign/libcampaign.a \
	  $(BUILD)/host/libfwport.a $(BUILD)/host/libfw.a $(CJSON_LIBS) $(PORT_LIBS) -lm -o $@

TOOLS := $(if $(FW_FULL),$(if $(FWCLI_SRCS),$(BUILD)/bin/fwcli) $(if $(FWSIM_SRCS),$(BUILD)/bin/fwsim)) \
         $(if $(URDFGEN_SRCS),$(BUILD)/bin/urdfgen)

# The generated files (committed): urdfgen's output for each, by the option that writes it.
GENERATED := data/panda.urdf: tools/panda_facts.py:--python tools/hrc_channels.py:--channels

urdf: check-deps $(BUILD)/bin/urdfgen
	@for g in $(GENERATED); do $(BUILD)/bin/urdfgen $${g#*:} > $${g%%:*} && echo "wrote $${g%%:*}"; done

# Second expansion: HOST_EXTRA is appended to by mk/*.mk, which are included at the end.
.SECONDEXPANSION:
host-all: $(BUILD)/host/libfw.a $$(TOOLS) $(host_TESTS) $(host_CXX_TESTS) $$(HOST_EXTRA)

# ---------------------------------------------------------------------------------------------
# make test: every C test in three builds, C++ tests in two, plus the firmware symbol check.
ALL_TESTS := $(host_TESTS) $(host_CXX_TESTS) $(float_TESTS) $(asan_TESTS) $(asan_CXX_TESTS)

test: check-deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(ALL_TESTS) $(TOOLS) $(HOST_EXTRA) $(BUILD)/host/libfw.a \
	  $(BUILD)/float/libfw.a
	@scripts/check_fw_symbols.sh $(host_FW_OBJS) $(float_FW_OBJS)
	@for g in $(GENERATED); do f=$${g%%:*}; $(BUILD)/bin/urdfgen $${g#*:} | cmp -s - $$f && \
	  echo "urdf: $$f matches the firmware (tools/urdfgen $${g#*:})" || \
	  { echo "urdf: $$f is stale or edited by hand: run make urdf"; exit 1; }; done
	@FW_BUILD=$(BUILD) FWCLI=$(BUILD)/bin/fwcli FWSIM=$(BUILD)/bin/fwsim EXTRA_TEST_SCRIPTS='$(EXTRA_TEST_SCRIPTS)' \
	  scripts/run_tests.sh $(ALL_TESTS)

# ---------------------------------------------------------------------------------------------
# make target (Cortex-M7 cross build) lives in mk/target.mk.

# ---------------------------------------------------------------------------------------------
lint: check-deps
	@scripts/lint.sh $(FW_DIRS)

clean:
	rm -rf $(BUILD)

# ---------------------------------------------------------------------------------------------
# Sub-builds (hostsim, LCM types, Python tools, ...) live in mk/*.mk. A fragment may append to
# ALL_TESTS (CMocka binaries run by make test), EXTRA_TEST_SCRIPTS (executable scripts run after
# them; each prints a closing "N passed, N failed" line and exits non-zero on failure), TOOLS and
# HOST_EXTRA (built by plain `make`).
-include $(sort $(wildcard mk/*.mk))
