/*
 * fwcli_line.h - fwcli's dispatcher: the command table and the answer to one input line
 * (fwcli.c reads stdin and prints; fuzz/harness/fuzz_fwcli.c calls the same function).
 */
#ifndef FWCLI_LINE_H
#define FWCLI_LINE_H

#include <stddef.h>

#include "commands.h"

typedef fwcli_status_t (*fwcli_handler_t)(const cJSON *in, cJSON *out, fwcli_err_t *err);

typedef struct {
    const char *name;
    const char *help;
    fwcli_handler_t handler;
} fwcli_command_t;

/* The commands (FWCLI_COMMANDS, commands.h), and their count. */
extern const fwcli_command_t FWCLI_COMMAND_TABLE[];
extern const size_t FWCLI_NUM_COMMANDS;

/* The command called `name`, or NULL. */
const fwcli_command_t *fwcli_find_command(const char *name);

/* True for a line of blanks only (space, tab, CR, LF): it gets no answer. A line with a NUL byte
 * is not blank. */
int fwcli_line_is_blank(const char *line, size_t len);

/* The answer to one input line of `len` bytes (its newline, if any, included): the result object
 * or {"error": "..."}, one line without its newline, malloc'd (free it with cJSON_free). A line
 * with a NUL byte in it is an error (the JSON text would end there and the rest be ignored).
 * NULL only when out of memory. */
char *fwcli_answer_line(const fwcli_command_t *cmd, const char *line, size_t len);

#endif /* FWCLI_LINE_H */
