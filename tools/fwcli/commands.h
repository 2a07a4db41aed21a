/*
 * commands.h - the fwcli command table (docs/DESIGN.md §11). One line per command:
 *     X(name, "one-line description")
 * and a handler `fwcli_status_t fwcli_cmd_<name>(const cJSON *in, cJSON *out, fwcli_err_t *err)`
 * in cmd_<name>.c. Add a command by adding its line here and its file beside this one.
 */
#ifndef FWCLI_COMMANDS_H
#define FWCLI_COMMANDS_H

#include "json_io.h"

#define FWCLI_COMMANDS(X)                                                                   \
    X(fk, "{\"q\":[7]} -> {\"T_flange\":4x4, \"T_tcp\":4x4, \"frames\":[8 x 4x4: L1..L7, F]}") \
    X(svd, "{\"A\":mxn} (m, n <= 7) -> {\"s\":[min(m,n)], \"U\":mxm, \"V\":nxn}")             \
    X(dls, "{\"J\":mxn, \"xdot\":[m], \"lambda\":x} -> {\"qdot\":[n], \"N\":nxn}")           \
    X(lspb, "{\"D\",\"theta\",\"v_max\",\"a_max\",\"w_max\",\"alpha_max\",\"j_max\",\"dt\",\"ticks\":n,\"pause\":[[k0,k1],...]} -> {\"s\":[n],\"sdot\":[n]}") \
    X(jacobian, "{\"q\":[7], \"frame\":\"base\"|\"tool\"} -> {\"J\":6x7} at the TCP")    \
    X(distance, "{\"p\",\"a\",\"b\",\"r\"} or {\"a1\",\"b1\",\"r1\",\"a2\",\"b2\",\"r2\"} -> {\"d\",\"w1\",\"w2\"}") \
    X(supervisor, "{\"cfg\":{...}, \"d_min\":[m per tick], \"valid\":[...]} -> {\"mode\",\"task_enabled\",\"speed_scale\"}") \
    X(capsules, "{\"q\":[7], \"T_W_B\":4x4, \"skeleton\":11x3, \"T_W_S\":4x4, \"human\":{radii}} (all optional) -> {\"proxies_L\", \"human_cfg\", \"links_W\", \"robot\", \"human\"}")

#define FWCLI_DECLARE(name, help) \
    fwcli_status_t fwcli_cmd_##name(const cJSON *in, cJSON *out, fwcli_err_t *err);
FWCLI_COMMANDS(FWCLI_DECLARE)
#undef FWCLI_DECLARE

#endif /* FWCLI_COMMANDS_H */
