# mk/lcmtypes.mk - LCM message types (lcmtypes/*.lcm, one struct per file, named
# <package>_<struct>.lcm) generated with lcm-gen into $(BUILD)/lcmtypes/:
#   c/       C types (drake_lcmt_panda_status.{c,h}, hrc_lcmt_*.{c,h})
#   cpp/     C++ types (drake/lcmt_panda_status.hpp, hrc/lcmt_*.hpp; --cpp-std=c++11)
#   python/  Python types (drake/, hrc/ packages)
# and the C library of the types plus the crc32 helper (lcmtypes/hrc_crc.h):
#   $(LCMTYPES_LIB) (host) and $(LCMTYPES_ASAN_LIB) (ASan+UBSan); link them before
#   $(BUILD)/<variant>/libfw.a (hrc_crc uses fw_crc32) and add $(LCM_LIBS).
# Users: CFLAGS += $(LCMTYPES_INC); prerequisites: $(LCMTYPES_STAMP) (headers generated).
# Another mk/ fragment that needs these variables at parse time includes this file first
# (`include mk/lcmtypes.mk`); the guard makes the second inclusion a no-op.
ifndef LCMTYPES_MK_INCLUDED
LCMTYPES_MK_INCLUDED := 1

LCM_GEN        ?= lcm-gen
LCM_DEFS       := $(sort $(wildcard lcmtypes/*.lcm))
LCMTYPES_DIR   := $(BUILD)/lcmtypes
LCMTYPES_STAMP := $(LCMTYPES_DIR)/.generated
LCMTYPES_GEN_C := $(patsubst lcmtypes/%.lcm,$(LCMTYPES_DIR)/c/%.c,$(LCM_DEFS))
LCMTYPES_INC   := -I$(LCMTYPES_DIR)/c -I$(LCMTYPES_DIR)/cpp -Ilcmtypes
LCMTYPES_LIB      := $(LCMTYPES_DIR)/liblcmtypes.a
LCMTYPES_ASAN_LIB := $(LCMTYPES_DIR)/liblcmtypes-asan.a
LCM_LIBS       := -llcm -lsodium

# Generated C is lcm-gen's, so it gets -Wall -Wextra but not the firmware's full set.
LCMTYPES_CFLAGS := -std=c11 -O2 -g -Wall -Wextra -Werror -Wno-unused-parameter -ffp-contract=off \
                   $(LCMTYPES_INC) $(FW_INC)

$(LCMTYPES_STAMP): $(LCM_DEFS)
	@echo "  GEN [lcm] $(LCMTYPES_DIR)/{c,cpp,python}"
	@rm -rf $(LCMTYPES_DIR)/c $(LCMTYPES_DIR)/cpp $(LCMTYPES_DIR)/python
	@mkdir -p $(LCMTYPES_DIR)/c $(LCMTYPES_DIR)/cpp $(LCMTYPES_DIR)/python
	$(Q)$(LCM_GEN) --c --c-cpath $(LCMTYPES_DIR)/c --c-hpath $(LCMTYPES_DIR)/c $(LCM_DEFS)
	$(Q)$(LCM_GEN) --cpp --cpp-std=c++11 --cpp-hpath $(LCMTYPES_DIR)/cpp $(LCM_DEFS)
	$(Q)$(LCM_GEN) --python --ppath $(LCMTYPES_DIR)/python $(LCM_DEFS)
	@touch $@

$(LCMTYPES_GEN_C): $(LCMTYPES_STAMP) ;

LCMTYPES_OBJS      := $(patsubst $(LCMTYPES_DIR)/c/%.c,$(LCMTYPES_DIR)/obj/host/%.o,$(LCMTYPES_GEN_C)) \
                      $(LCMTYPES_DIR)/obj/host/hrc_crc.o $(LCMTYPES_DIR)/obj/host/hrc_auth.o \
                      $(LCMTYPES_DIR)/obj/host/hrc_counts.o
LCMTYPES_ASAN_OBJS := $(patsubst $(LCMTYPES_DIR)/c/%.c,$(LCMTYPES_DIR)/obj/asan/%.o,$(LCMTYPES_GEN_C)) \
                      $(LCMTYPES_DIR)/obj/asan/hrc_crc.o $(LCMTYPES_DIR)/obj/asan/hrc_auth.o \
                      $(LCMTYPES_DIR)/obj/asan/hrc_counts.o

$(LCMTYPES_DIR)/obj/host/%.o: $(LCMTYPES_DIR)/c/%.c $(LCMTYPES_STAMP)
	@mkdir -p $(@D)
	@echo "  CC  [lcm] $<"
	$(Q)$(CC) $(LCMTYPES_CFLAGS) -c $< -o $@

$(LCMTYPES_DIR)/obj/asan/%.o: $(LCMTYPES_DIR)/c/%.c $(LCMTYPES_STAMP)
	@mkdir -p $(@D)
	@echo "  CC  [lcm asan] $<"
	$(Q)$(CC) $(LCMTYPES_CFLAGS) $(SAN_FLAGS) -c $< -o $@

# The crc32 and authentication helpers get the firmware's strict warning set.
$(LCMTYPES_DIR)/obj/host/hrc_%.o: lcmtypes/hrc_%.c lcmtypes/hrc_%.h lcmtypes/hrc_crc.h
	@mkdir -p $(@D)
	@echo "  CC  [lcm] $<"
	$(Q)$(CC) $(FW_CFLAGS) -Ilcmtypes -c $< -o $@

$(LCMTYPES_DIR)/obj/asan/hrc_%.o: lcmtypes/hrc_%.c lcmtypes/hrc_%.h lcmtypes/hrc_crc.h
	@mkdir -p $(@D)
	@echo "  CC  [lcm asan] $<"
	$(Q)$(CC) $(FW_CFLAGS) $(SAN_FLAGS) -Ilcmtypes -c $< -o $@

$(LCMTYPES_LIB): $(LCMTYPES_OBJS)
	@rm -f $@
	$(Q)ar rcs $@ $^

$(LCMTYPES_ASAN_LIB): $(LCMTYPES_ASAN_OBJS)
	@rm -f $@
	$(Q)ar rcs $@ $^

.PHONY: lcmtypes
lcmtypes: $(LCMTYPES_STAMP) $(LCMTYPES_LIB)

HOST_EXTRA += $(LCMTYPES_STAMP) $(LCMTYPES_LIB)
# host-all's prerequisite list was expanded before this fragment was read.
host-all: $(LCMTYPES_STAMP) $(LCMTYPES_LIB)

endif
