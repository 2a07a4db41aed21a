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

-include $(wildcard $(BENCH_BUILD)/obj/*.d)

.PHONY: bench
bench: check-deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(BENCH_TICK_BIN) $(BENCH_EIGEN_BIN)
	@BUILD='$(BUILD)' MAKE='$(MAKE)' BENCH_TICKS='$(BENCH_TICKS)' BENCH_CG_EPISODES='$(BENCH_CG_EPISODES)' \
	  BENCH_CG_MEASURE='$(BENCH_CG_MEASURE)' BENCH_OUT='$(BENCH_OUT)' BENCH_SEED='$(BENCH_SEED)' CC='$(CC)' CXX='$(CXX)' \
	  FW_CFLAGS='$(FW_CFLAGS)' BENCH_CFLAGS='$(BENCH_CFLAGS)' BENCH_CXXFLAGS='$(BENCH_CXXFLAGS)' \
	  bench/run_bench.sh

# make test: the drivers' smoke run (bench/smoke.sh, ~1 s), built by make test through HOST_EXTRA;
# only when every module the drivers link is built (a narrowed FW_MODULES leaves them out).
BENCH_MODULES := core kin ik traj safety ctrl sim
ifeq ($(filter-out $(FW_MODULES),$(BENCH_MODULES)),)
HOST_EXTRA += $(BENCH_TICK_BIN) $(BENCH_EIGEN_BIN)
EXTRA_TEST_SCRIPTS += bench/smoke.sh
endif
