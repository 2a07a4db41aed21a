/* fwcli_line.c - the command table and the answer to one line (see fwcli_line.h). */
#include "fwcli_line.h"

#include <string.h>

#include "fw_fault.h"

#define FWCLI_ENTRY(name, help) {#name, help, fwcli_cmd_##name},
const fwcli_command_t FWCLI_COMMAND_TABLE[] = {FWCLI_COMMANDS(FWCLI_ENTRY)};
#undef FWCLI_ENTRY
const size_t FWCLI_NUM_COMMANDS = sizeof FWCLI_COMMAND_TABLE / sizeof FWCLI_COMMAND_TABLE[0];

const fwcli_command_t *fwcli_find_command(const char *name)
{
    for (size_t i = 0; i < FWCLI_NUM_COMMANDS; i++) {
        if (strcmp(name, FWCLI_COMMAND_TABLE[i].name) == 0) {
            return &FWCLI_COMMAND_TABLE[i];
        }
    }
    return NULL;
}

int fwcli_line_is_blank(const char *line, size_t len)
{
    for (size_t i = 0; i < len; i++) {
        if (strchr(" \t\r\n", line[i]) == NULL || line[i] == '\0') {
            return 0;
        }
    }
    return 1;
}

static char *error_line(const char *msg)
{
    cJSON *out = cJSON_CreateObject();
    if (out == NULL || cJSON_AddStringToObject(out, "error", msg) == NULL) {
        cJSON_Delete(out);
        return NULL;
    }
    char *s = cJSON_PrintUnformatted(out);
    cJSON_Delete(out);
    return s;
}

char *fwcli_answer_line(const fwcli_command_t *cmd, const char *line, size_t len)
{
    if (memchr(line, '\0', len) != NULL) {
        return error_line("the line contains a NUL byte");
    }
    cJSON *in = cJSON_ParseWithLength(line, len);
    if (in == NULL) {
        return error_line("malformed JSON");
    }
    if (!cJSON_IsObject(in)) {
        cJSON_Delete(in);
        return error_line("the input must be a JSON object");
    }
    cJSON *out = cJSON_CreateObject();
    fwcli_err_t err = {{0}};
    fw_fault_clear();
    char *s = NULL;
    if (out == NULL) {
        s = error_line("out of memory");
    } else if (cmd->handler(in, out, &err) == FWCLI_OK) {
        s = cJSON_PrintUnformatted(out);
    } else {
        s = error_line(err.msg);
    }
    cJSON_Delete(out);
    cJSON_Delete(in);
    return s;
}
