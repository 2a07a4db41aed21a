# mk/campaign.mk - the safety campaign (issue 13).
#
#   $(BUILD)/bin/fwcampaign   seeded closed-loop episodes + oracles O1-O7, JSON lines
#                             (tools/fwcampaign: the generator and the loop in C on the host
#                             firmware and port libraries; ground truth and oracles in C++ on
#                             hostsim's URDF chain and FCL truth, $(BUILD)/sim/host/libhostsim.a)
#   make campaign             CAMPAIGN_N episodes (default 30000) on Dask (campaign/, README)
#   make campaign-smoke       200 episodes (CI), exits non-zero on a violation inside the assumption
FWCAMPAIGN_C_SRCS   := $(sort $(filter-out tools/fwcampaign/campaign_hal.c,$(wildcard tools/fwcampaign/*.c)))
FWCAMPAIGN_CXX_SRCS := $(sort $(wildcard tools/fwcampaign/*.cpp))
FWCAMPAIGN_OBJDIR   := $(BUILD)/tools/fwcampaign/obj
FWCAMPAIGN_LIB_OBJS := $(patsubst tools/fwcampaign/%.c,$(FWCAMPAIGN_OBJDIR)/%.o,$(FWCAMPAIGN_C_SRCS))
FWCAMPAIGN_OBJS     := $(FWCAMPAIGN_LIB_OBJS) $(FWCAMPAIGN_OBJDIR)/campaign_hal.o \
                       $(patsubst tools/fwcampaign/%.cpp,$(FWCAMPAIGN_OBJDIR)/%.o,$(FWCAMPAIGN_CXX_SRCS))
FWCAMPAIGN_BIN      := $(BUILD)/bin/fwcampaign
FWCAMPAIGN_CFLAGS    = $(PORT_CFLAGS) -Itools/fwcampaign -Wshadow -Wconversion -Wno-sign-conversion
FWCAMPAIGN_CXXFLAGS  = $(HOSTSIM_CXXFLAGS) -Itools/fwcampaign
# (recursive: mk/hostsim.mk, included after this file, defines HOSTSIM_CXXFLAGS and HOSTSIM_LIBS)
# the episode loop without the HAL: fwsim links it with its own (--campaign-seed)
FWCAMPAIGN_LIB      := $(BUILD)/tools/fwcampaign/libcampaign.a

$(FWCAMPAIGN_OBJDIR)/%.o: tools/fwcampaign/%.c
	@mkdir -p $(@D)
	@echo "  CC  [campaign] $<"
	$(Q)$(CC) $(FWCAMPAIGN_CFLAGS) -MMD -MP -c $< -o $@

$(FWCAMPAIGN_OBJDIR)/%.o: tools/fwcampaign/%.cpp
	@mkdir -p $(@D)
	@echo "  CXX [campaign] $<"
	$(Q)$(CXX) $(FWCAMPAIGN_CXXFLAGS) -MMD -MP -c $< -o $@

$(FWCAMPAIGN_LIB): $(FWCAMPAIGN_LIB_OBJS)
	@rm -f $@
	$(Q)ar rcs $@ $^

$(FWCAMPAIGN_BIN): $(FWCAMPAIGN_OBJS) $(BUILD)/sim/host/libhostsim.a $(BUILD)/host/libfwport.a $(BUILD)/host/libfw.a
	@mkdir -p $(@D)
	@echo "  LD  [tool] $@"
	$(Q)$(CXX) $(FWCAMPAIGN_OBJS) $(BUILD)/sim/host/libhostsim.a $(BUILD)/host/libfwport.a $(BUILD)/host/libfw.a \
	  $(HOSTSIM_LIBS) $(PORT_LIBS) -o $@

-include $(FWCAMPAIGN_OBJS:.o=.d)

.PHONY: fwcampaign
fwcampaign: $(FWCAMPAIGN_BIN)

ifneq ($(FW_FULL),)
HOST_EXTRA += $(FWCAMPAIGN_BIN)
endif
host-all: $(FWCAMPAIGN_BIN)

# ---- the campaign on Dask (campaign/, Python in the venv) ----
CAMPAIGN_N         ?= 30000
CAMPAIGN_SCHEDULER ?=
CAMPAIGN_WORKERS   ?=
CAMPAIGN_ARGS      ?=
CAMPAIGN_PY         = PYTHONPATH=$(abspath .) MPLBACKEND=Agg $(VENV_PY) -m campaign

.PHONY: campaign campaign-smoke
campaign: $(FWCAMPAIGN_BIN) $(BUILD)/bin/fwsim $(VENV_STAMP)
	$(CAMPAIGN_PY) --n $(CAMPAIGN_N) $(if $(CAMPAIGN_SCHEDULER),--scheduler $(CAMPAIGN_SCHEDULER)) \
	  $(if $(CAMPAIGN_WORKERS),--workers $(CAMPAIGN_WORKERS)) --work $(abspath $(BUILD))/campaign $(CAMPAIGN_ARGS)

# CI: 200 episodes; exit 1 on a violation inside the assumption that campaign/known_findings.json
# does not list (the reported findings; a new one fails)
campaign-smoke: $(FWCAMPAIGN_BIN) $(VENV_STAMP)
	$(CAMPAIGN_PY) --n 200 --chunk 50 --no-progress --check-inside --known campaign/known_findings.json \
	  --out $(abspath $(BUILD))/campaign-smoke \
	  --work $(abspath $(BUILD))/campaign $(CAMPAIGN_ARGS)

# make test: the campaign's pytest suite (generator, truth, broken configurations, Dask)
ifneq ($(FW_FULL),)
EXTRA_TEST_SCRIPTS += tests/campaign/run_pytest.sh
endif
