# mk/fwhost.mk - the firmware host port: build/bin/fw_host (LCM process) from
# firmware/port/host/fw_host/ on the LCM types (mk/lcmtypes.mk), the host port library and the
# firmware.
include mk/lcmtypes.mk

FWHOST_SRCS := $(sort $(wildcard firmware/port/host/fw_host/*.c))
FWHOST_CORE := firmware/port/host/fw_host/fwh_core.c firmware/port/host/fw_host/fwh_hal.c
FWHOST_CFLAGS := $(PORT_CFLAGS) $(LCMTYPES_INC) -Ifirmware/port/host/fw_host

$(BUILD)/bin/fw_host: $(FWHOST_SRCS) $(wildcard firmware/port/host/fw_host/*.h) $(LCMTYPES_LIB) \
                      $(BUILD)/host/libfwport.a $(BUILD)/host/libfw.a
	@mkdir -p $(@D)
	@echo "  CC  [tool] $@"
	$(Q)$(CC) $(FWHOST_CFLAGS) $(FWHOST_SRCS) $(LCMTYPES_LIB) $(BUILD)/host/libfwport.a $(BUILD)/host/libfw.a \
	  $(LCM_LIBS) $(CJSON_LIBS) -pthread -lm -o $@

# needs every firmware module (FW_FULL, top-level Makefile)
ifneq ($(FW_FULL),)
HOST_EXTRA += $(BUILD)/bin/fw_host
endif
