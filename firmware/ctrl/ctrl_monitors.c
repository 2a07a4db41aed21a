/* ctrl_monitors.c - names of the runtime monitor bits, generated from FW_CTRL_MON_LIST (ctrl.h),
 * and the compile-time checks that the list is a set of distinct bits of a uint32_t. */
#include "ctrl.h"

#define MON_BIT_OK_(name, bit, what) _Static_assert(((bit) >= 0) && ((bit) < 32), "monitor " #name ": bit out of uint32_t");
FW_CTRL_MON_LIST(MON_BIT_OK_)
#undef MON_BIT_OK_
/* distinct bits: their sum equals their OR exactly when no bit appears twice */
#define MON_SUM_(name, bit, what) +(1ULL << (bit))
_Static_assert((0ULL FW_CTRL_MON_LIST(MON_SUM_)) == (unsigned long long)FW_CTRL_MON_ALL,
               "two monitors share a bit in FW_CTRL_MON_LIST");
#undef MON_SUM_

#define MON_NAME_(name, bit, what) if (b == (uint32_t)FW_CTRL_MON_##name) { return "MON_" #name; }
const char *fw_ctrl_monitor_name(uint32_t b)
{
    FW_CTRL_MON_LIST(MON_NAME_)
    return "?";
}
#undef MON_NAME_
