# mk/hostsim.mk - the ODE host simulator and its tests (tests/sim).
#
#   $(BUILD)/bin/hostsim                 the simulator (built by plain `make`)
#   $(BUILD)/sim/{host,asan}/libhostsim.a  everything but main.cpp, for the tests
#   $(BUILD)/sim/{host,asan}/test_*      CMocka tests from tests/sim/test_*.{c,cpp}; the ones
#                                        that run the binary (test_hostsim_*) are host only
# hostsim links the generated LCM types ($(LCMTYPES_LIB)), the project's C trace reader
# (firmware/port/host/trace_csv.c, compiled into libhostsim.a in each variant) and, from the
# firmware, what hrc_crc and the reader need ($(BUILD)/host/libfw.a). Ground truth: FCL.
include mk/lcmtypes.mk

HOSTSIM_SRCS     := $(sort $(wildcard hostsim/*.cpp))
HOSTSIM_LIB_SRCS := $(filter-out hostsim/main.cpp,$(HOSTSIM_SRCS))
HOSTSIM_BIN      := $(BUILD)/bin/hostsim
HOSTSIM_CXXFLAGS := -std=c++17 -O2 -g -Wall -Wextra -Werror -Wshadow -ffp-contract=off \
                    -isystem /usr/include/eigen3 -I. $(LCMTYPES_INC) $(FW_INC) -Ifirmware/port/host
HOSTSIM_PORT_SRCS := firmware/port/host/trace_csv.c
HOSTSIM_LIBS     := -lode -lfcl -lurdfdom_model -lcjson $(LCM_LIBS) -lpthread -lm

# $(1) = variant (host | asan), $(2) = extra flags, $(3) = lcmtypes library.
define HOSTSIM_VARIANT
hostsim_$(1)_OBJS := $$(patsubst hostsim/%.cpp,$(BUILD)/sim/$(1)/obj/%.o,$(HOSTSIM_LIB_SRCS)) \
                     $$(patsubst firmware/port/host/%.c,$(BUILD)/sim/$(1)/obj/port/%.o,$(HOSTSIM_PORT_SRCS))
hostsim_$(1)_LIB  := $(BUILD)/sim/$(1)/libhostsim.a

$(BUILD)/sim/$(1)/obj/port/%.o: firmware/port/host/%.c
	@mkdir -p $$(@D)
	@echo "  CC  [sim $(1)] $$<"
	$(Q)$$(CC) $(PORT_CFLAGS) $(2) -MMD -MP -c $$< -o $$@

$(BUILD)/sim/$(1)/obj/%.o: hostsim/%.cpp $(LCMTYPES_STAMP)
	@mkdir -p $$(@D)
	@echo "  CXX [sim $(1)] $$<"
	$(Q)$$(CXX) $(HOSTSIM_CXXFLAGS) $(2) -MMD -MP -c $$< -o $$@

$$(hostsim_$(1)_LIB): $$(hostsim_$(1)_OBJS)
	@rm -f $$@
	$(Q)ar rcs $$@ $$^

# C tests (LCM types, CRC, running the binary) and C++ tests (the simulator's parts).
$(BUILD)/sim/$(1)/test_%: tests/sim/test_%.c $$($(1)_SUP_OBJS) $(3) $(BUILD)/$(1)/libfw.a $(LCMTYPES_STAMP)
	@mkdir -p $$(@D)
	@echo "  CC  [sim $(1)] $$@"
	$(Q)$$(CC) $$(TEST_CFLAGS) $(2) $(LCMTYPES_INC) -DHOSTSIM_BIN='"$(HOSTSIM_BIN)"' -MMD -MP $$< \
	  $$($(1)_SUP_OBJS) $(3) $(BUILD)/$(1)/libfw.a $(LCM_LIBS) $$(TEST_LIBS) -o $$@

$(BUILD)/sim/$(1)/test_%: tests/sim/test_%.cpp $$($(1)_SUP_OBJS) $$(hostsim_$(1)_LIB) $(3) $(BUILD)/$(1)/libfw.a
	@mkdir -p $$(@D)
	@echo "  CXX [sim $(1)] $$@"
	$(Q)$$(CXX) $$(TEST_CXXFLAGS) $(2) $(HOSTSIM_CXXFLAGS) -MMD -MP $$< $$($(1)_SUP_OBJS) \
	  $$(hostsim_$(1)_LIB) $(3) $(BUILD)/$(1)/libfw.a $(HOSTSIM_LIBS) -lcmocka -o $$@

-include $$(hostsim_$(1)_OBJS:.o=.d)
endef

$(eval $(call HOSTSIM_VARIANT,host,,$(LCMTYPES_LIB)))
$(eval $(call HOSTSIM_VARIANT,asan,$(SAN_FLAGS),$(LCMTYPES_ASAN_LIB)))

$(HOSTSIM_BIN): hostsim/main.cpp $(hostsim_host_LIB) $(LCMTYPES_LIB) $(BUILD)/host/libfw.a
	@mkdir -p $(@D)
	@echo "  CXX [sim] $@"
	$(Q)$(CXX) $(HOSTSIM_CXXFLAGS) -MMD -MP $< $(hostsim_host_LIB) $(LCMTYPES_LIB) $(BUILD)/host/libfw.a \
	  $(HOSTSIM_LIBS) -o $@

-include $(HOSTSIM_BIN).d

# Tests: unit tests in both variants; the ones that start the binary in host only.
SIM_TEST_SRCS      := $(sort $(wildcard tests/sim/test_*.c tests/sim/test_*.cpp))
SIM_TEST_NAMES     := $(basename $(notdir $(SIM_TEST_SRCS)))
SIM_PROC_TESTS     := $(filter test_hostsim_%,$(SIM_TEST_NAMES))
SIM_TESTS := $(addprefix $(BUILD)/sim/host/,$(SIM_TEST_NAMES)) \
             $(addprefix $(BUILD)/sim/asan/,$(filter-out $(SIM_PROC_TESTS),$(SIM_TEST_NAMES)))
-include $(addsuffix .d,$(SIM_TESTS))

# The process tests run the binary.
$(addprefix $(BUILD)/sim/host/,$(SIM_PROC_TESTS)): $(HOSTSIM_BIN)

.PHONY: hostsim sim-test
hostsim: $(HOSTSIM_BIN)
sim-test: $(SIM_TESTS) $(HOSTSIM_BIN)
	@FW_BUILD=$(BUILD) scripts/run_tests.sh $(SIM_TESTS)

HOST_EXTRA += $(HOSTSIM_BIN)
ALL_TESTS  += $(SIM_TESTS)
host-all: $(HOSTSIM_BIN)

# The support objects are only prerequisites of pattern rules here: keep make from
# deleting them as intermediates.
.SECONDARY: $(host_SUP_OBJS) $(asan_SUP_OBJS)
