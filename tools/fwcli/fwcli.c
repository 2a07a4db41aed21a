/*
 * fwcli - the firmware's primitives from the command line (docs/DESIGN.md §11).
 *
 *   build/bin/fwcli <command>     reads one JSON object per line on stdin, writes one per line
 *
 * Every input line but a blank one gets exactly one output line: the result, or {"error": "..."}
 * (a line with a NUL byte in it too: an error). A bad line
 * never ends the session; the exit status is 0 at end of input (2 for a usage error).
 * It links the same firmware objects as everything else (build/host/libfw.a).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fwcli_line.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: fwcli <command> < requests.jsonl\n"
               "Reads one JSON object per line and answers each with one JSON line\n"
               "(SI units, base frame, matrices as lists of rows; {\"error\": ...} on bad input).\n\n"
               "commands:\n");
    for (size_t i = 0; i < FWCLI_NUM_COMMANDS; i++) {
        fprintf(f, "  %-10s %s\n", FWCLI_COMMAND_TABLE[i].name, FWCLI_COMMAND_TABLE[i].help);
    }
}

int main(int argc, char **argv)
{
    if ((argc != 2) || (strcmp(argv[1], "--help") == 0) || (strcmp(argv[1], "-h") == 0)) {
        usage((argc == 2) ? stdout : stderr);
        return (argc == 2) ? 0 : 2;
    }
    const fwcli_command_t *cmd = fwcli_find_command(argv[1]);
    if (cmd == NULL) {
        fprintf(stderr, "fwcli: unknown command \"%s\"\n\n", argv[1]);
        usage(stderr);
        return 2;
    }
    char *line = NULL;
    size_t cap = 0;
    ssize_t n;
    while ((n = getline(&line, &cap, stdin)) >= 0) {
        if (!fwcli_line_is_blank(line, (size_t)n)) {
            char *answer = fwcli_answer_line(cmd, line, (size_t)n);
            puts((answer != NULL) ? answer : "{\"error\":\"out of memory\"}");
            cJSON_free(answer);
            fflush(stdout);
        }
    }
    free(line);
    return 0;
}
