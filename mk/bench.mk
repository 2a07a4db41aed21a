# mk/bench.mk - make bench: host tick timing, the Eigen reference, callgrind instruction
# counts, the target's instruction count under emulation and the host-in-the-loop real-time
# factor, written to bench/results.md (issue 9 item 3). Not part of make test (a smoke run of
# the drivers is: bench/smoke.sh, about a second).
#
#   make bench                       the full run: 1e6 timed ticks, ~1200 callgrind ticks, the
#                                    target image and hostsim/fw_host built if needed (5-10 min
#                                    on 2 cores, depending on the load and on what is built)
#   make BENCH_TICKS=20000 bench     fewer timed ticks while iterating (the results file says so)
#   make BENCH_OUT=/tmp/r.md bench   write the results elsewhere
#   make BENCH_SEED=2 bench          other episodes and inputs (default 1: reproducible)
#
# The drivers are built with the firmware host build's code-generation flags (-O2, no
# -march=native, -ffp-contract=off, -fno-math-errno) against the unmodified $(BUILD)/host/libfw.a,
# with their own HAL (bench/bench_hal.c: CLOCK_MONOTONIC, a stopped clock, or a replay).
BENCH_BUILD     := $(BUILD)/bench
BENCH_TICKS     ?= 1000000
BENCH_CG_EPISODES ?= 12
BENCH_CG_MEASURE  ?= 100
BENCH_OUT       ?= bench/results.md
BENCH_SEED      ?= 1
BENCH_CFLAGS    := -std=gnu11 -O2 -g -ffp-contract=off -fno-math-errno -fno-common -Wall -Wextra -Werror \
                   $(FW_INC)
BENCH_CXXFLAGS  := -std=c++17 -O2 -g -ffp-contract=off -fno-math-errno -DNDEBUG -Wall -Wextra -Werror \
                   $(FW_INC) -isystem /usr/include/eigen3
BENCH_TICK_BIN  := $(BENCH_BUILD)/bench_tick
BENCH_EIGEN_BIN := $(BENCH_BUILD)/bench_eigen
BENCH_QUERY_BIN := $(BENCH_BUILD)/bench_query
BENCH_COMMON_OBJS := $(BENCH_BUILD)/obj/bench_episode.o $(BENCH_BUILD)/obj/bench_hal.o $(BENCH_BUILD)/obj/bench_util.o \
                     $(BENCH_BUILD)/obj/bench_adv.o

$(BENCH_BUILD)/obj/%.o: bench/%.c
	@mkdir -p $(@D)
	@echo "  CC  [bench] $<"
	$(Q)$(CC) $(BENCH_CFLAGS) -MMD -MP -c $< -o $@

$(BENCH_BUILD)/obj/%.o: bench/%.cpp
	@mkdir -p $(@D)
	@echo "  CXX [bench] $<"
	$(Q)$(CXX) $(BENCH_CXXFLAGS) -MMD -MP -c $< -o $@

$(BENCH_TICK_BIN): $(BENCH_BUILD)/obj/bench_tick.o $(BENCH_BUILD)/obj/bench_passes.o $(BENCH_COMMON_OBJS) $(BUILD)/host/libfw.a
	@echo "  LD  [bench] $@"
	$(Q)$(CC) $^ -lm -o $@

$(BENCH_EIGEN_BIN): $(BENCH_BUILD)/obj/bench_eigen.o $(BENCH_BUILD)/obj/bench_util.o $(BUILD)/host/libfw.a
	@echo "  LD  [bench] $@"
	$(Q)$(CXX) $^ -lm -o $@

# The query against FCL (issue 15): Debian's libfcl-dev (header-only use of Eigen, links libfcl).
$(BENCH_QUERY_BIN): $(BENCH_BUILD)/obj/bench_query.o $(BENCH_BUILD)/obj/bench_util.o $(BENCH_BUILD)/obj/bench_adv.o \
                    $(BUILD)/host/libfw.a
	@echo "  LD  [bench] $@"
	$(Q)$(CXX) $^ -lfcl -lccd -lm -o $@

-include $(wildcard $(BENCH_BUILD)/obj/*.d)

.PHONY: bench
bench: check-deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(BENCH_TICK_BIN) $(BENCH_EIGEN_BIN) $(BENCH_QUERY_BIN)
	@BUILD='$(BUILD)' MAKE='$(MAKE)' BENCH_TICKS='$(BENCH_TICKS)' BENCH_CG_EPISODES='$(BENCH_CG_EPISODES)' \
	  BENCH_CG_MEASURE='$(BENCH_CG_MEASURE)' BENCH_OUT='$(BENCH_OUT)' BENCH_SEED='$(BENCH_SEED)' CC='$(CC)' CXX='$(CXX)' \
	  FW_CFLAGS='$(FW_CFLAGS)' BENCH_CFLAGS='$(BENCH_CFLAGS)' BENCH_CXXFLAGS='$(BENCH_CXXFLAGS)' \
	  bench/run_bench.sh

# make test: the drivers' smoke run (bench/smoke.sh, ~1 s), built by make test through HOST_EXTRA;
# only when every module the drivers link is built (a narrowed FW_MODULES leaves them out).
BENCH_MODULES := core kin ik traj safety ctrl sim
ifeq ($(filter-out $(FW_MODULES),$(BENCH_MODULES)),)
HOST_EXTRA += $(BENCH_TICK_BIN) $(BENCH_EIGEN_BIN) $(BENCH_QUERY_BIN)
EXTRA_TEST_SCRIPTS += bench/smoke.sh
endif

# ---- the adversarial target image (issue 15): the Cortex-M7 qemu build with bench/cm_tick_adv.c
# (a person wrapped around the arm, a frame every tick) in place of cm_tick.c, for the target's
# instruction count of the worst case. The port objects are those of mk/target.mk (its
# pattern rules; that file is read after this one, so paths are spelled out here).
BENCH_ADV_ELF     := $(BUILD)/target/fw-qemu-adv.elf
BENCH_ADV_CM_OBJS := $(patsubst firmware/port/cortex-m/%.c,$(BUILD)/target/port-qemu/%.o,\
                     $(filter-out firmware/port/cortex-m/cm_tick.c,$(sort $(wildcard firmware/port/cortex-m/*.c))))
BENCH_ADV_TGT_OBJS := $(BUILD)/target/bench/cm_tick_adv.o $(BUILD)/target/bench/bench_adv.o

$(BUILD)/target/bench/%.o: bench/%.c
	@mkdir -p $(@D)
	@echo "  CC  [target-bench] $<"
	$(Q)$(ARM_CC) $(TARGET_CFLAGS) -Ifirmware/port/cortex-m -Ibench -c $< -o $@

$(BENCH_ADV_ELF): $(BENCH_ADV_CM_OBJS) $(BENCH_ADV_TGT_OBJS) $(BUILD)/target/libfw.a
	@echo "  LD  [target-qemu] $@"
	$(Q)$(ARM_CC) $(TARGET_LDFLAGS) $(BENCH_ADV_CM_OBJS) $(BENCH_ADV_TGT_OBJS) $(BUILD)/target/libfw.a \
	  $(TARGET_FW_LIBS) -o $@
