/* safety_names.c - names and properties of the supervisor modes and causes, generated from
 * SAFETY_MODE_LIST and SAFETY_CAUSE_LIST (safety.h): stable names for logs, telemetry, fwcli. */
#include "safety.h"

bool safety_cause_is_fault(safety_cause_t c)
{
#define CAUSE_FAULT_(name, text, fault) (fault),
    static const bool CAUSE_IS_FAULT[SAFETY_CAUSE_COUNT] = {SAFETY_CAUSE_LIST(CAUSE_FAULT_)};
#undef CAUSE_FAULT_
    return ((uint32_t)c < (uint32_t)SAFETY_CAUSE_COUNT) && CAUSE_IS_FAULT[c];
}

const char *safety_cause_name(safety_cause_t c)
{
#define CAUSE_NAME_(name, text, fault) text,
    static const char *const CAUSE_NAMES[SAFETY_CAUSE_COUNT] = {SAFETY_CAUSE_LIST(CAUSE_NAME_)};
#undef CAUSE_NAME_
    return ((uint32_t)c < (uint32_t)SAFETY_CAUSE_COUNT) ? CAUSE_NAMES[c] : "?";
}

const char *safety_mode_name(safety_mode_t m)
{
#define MODE_NAME_(name, task, speed, gain, moves) #name,
    static const char *const MODE_NAMES[SAFETY_MODE_COUNT] = {SAFETY_MODE_LIST(MODE_NAME_)};
#undef MODE_NAME_
    return ((uint32_t)m < (uint32_t)SAFETY_MODE_COUNT) ? MODE_NAMES[m] : "?";
}

bool safety_mode_moves(safety_mode_t m)
{
#define MODE_MOVES_(name, task, speed, gain, moves) (moves),
    static const bool MODE_MOVES[SAFETY_MODE_COUNT] = {SAFETY_MODE_LIST(MODE_MOVES_)};
#undef MODE_MOVES_
    return ((uint32_t)m < (uint32_t)SAFETY_MODE_COUNT) && MODE_MOVES[m];
}
