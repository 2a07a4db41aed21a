/*
 * fwcli - the firmware's primitives from the command line (docs/DESIGN.md §11).
 *
 *   build/bin/fwcli <command>     reads one JSON object per line on stdin, writes one per line
 *
 * Every input line gets exactly one output line: the result, or {"error": "..."}. A bad line
 * never ends the session; the exit status is 0 at end of input (2 for a usage error).
 * It links the same firmware objects as everything else (build/host/libfw.a).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "fw_fault.h"

typedef fwcli_status_t (*fwcli_handler_t)(const cJSON *in, cJSON *out, fwcli_err_t *err);

typedef struct {
    const char *name;
    const char *help;
    fwcli_handler_t handler;
} fwcli_command_t;

#define FWCLI_ENTRY(name, help) {#name, help, fwcli_cmd_##name},
static const fwcli_command_t COMMANDS[] = {FWCLI_COMMANDS(FWCLI_ENTRY)};
#undef FWCLI_ENTRY
#define NUM_COMMANDS (sizeof COMMANDS / sizeof COMMANDS[0])

static void usage(FILE *f)
{
    fprintf(f, "usage: fwcli <command> < requests.jsonl\n"
               "Reads one JSON object per line and answers each with one JSON line\n"
               "(SI units, base frame, matrices as lists of rows; {\"error\": ...} on bad input).\n\n"
               "commands:\n");
    for (size_t i = 0; i < NUM_COMMANDS; i++) {
        fprintf(f, "  %-10s %s\n", COMMANDS[i].name, COMMANDS[i].help);
    }
}

static void print_error(const char *msg)
{
    cJSON *out = cJSON_CreateObject();
    cJSON_AddStringToObject(out, "error", msg);
    char *s = cJSON_PrintUnformatted(out);
    puts(s);
    cJSON_free(s);
    cJSON_Delete(out);
}

static bool is_blank(const char *s)
{
    return s[strspn(s, " \t\r\n")] == '\0';
}

static void handle_line(const fwcli_command_t *cmd, const char *line)
{
    cJSON *in = cJSON_Parse(line);
    if (in == NULL) {
        print_error("malformed JSON");
        return;
    }
    if (!cJSON_IsObject(in)) {
        cJSON_Delete(in);
        print_error("the input must be a JSON object");
        return;
    }
    cJSON *out = cJSON_CreateObject();
    fwcli_err_t err = {{0}};
    fw_fault_clear();
    if (cmd->handler(in, out, &err) == FWCLI_OK) {
        char *s = cJSON_PrintUnformatted(out);
        puts(s);
        cJSON_free(s);
    } else {
        print_error(err.msg);
    }
    cJSON_Delete(out);
    cJSON_Delete(in);
}

int main(int argc, char **argv)
{
    if ((argc != 2) || (strcmp(argv[1], "--help") == 0) || (strcmp(argv[1], "-h") == 0)) {
        usage((argc == 2) ? stdout : stderr);
        return (argc == 2) ? 0 : 2;
    }
    const fwcli_command_t *cmd = NULL;
    for (size_t i = 0; i < NUM_COMMANDS; i++) {
        if (strcmp(argv[1], COMMANDS[i].name) == 0) {
            cmd = &COMMANDS[i];
        }
    }
    if (cmd == NULL) {
        fprintf(stderr, "fwcli: unknown command \"%s\"\n\n", argv[1]);
        usage(stderr);
        return 2;
    }
    char *line = NULL;
    size_t cap = 0;
    while (getline(&line, &cap, stdin) >= 0) {
        if (!is_blank(line)) {
            handle_line(cmd, line);
            fflush(stdout);
        }
    }
    free(line);
    return 0;
}
