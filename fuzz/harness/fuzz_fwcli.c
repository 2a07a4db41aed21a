/*
 * fuzz_fwcli.c - fwcli's JSON lines through its dispatcher (tools/fwcli/fwcli_line.c), as
 * fwcli's main loop feeds them: the first byte picks the command, the rest is split into lines
 * at '\n' like getline does.
 *
 * Invariants: no crash; every line that is not blank gets exactly one answer, which is one line
 * (no newline in it) of a JSON object: the result, or {"error": "<non-empty string>"}.
 */
#include <string.h>

#include "fuzz_check.h"
#include "fwcli_line.h"

static void check_answer(const char *line, size_t len, const char *answer)
{
    FUZZ_REQUIRE(answer != NULL, "no answer to a %zu-byte line", len);
    FUZZ_REQUIRE(strchr(answer, '\n') == NULL, "the answer is more than one line: %.200s", answer);
    cJSON *a = cJSON_Parse(answer);
    FUZZ_REQUIRE(cJSON_IsObject(a), "the answer is not a JSON object: %.200s", answer);
    const cJSON *e = cJSON_GetObjectItemCaseSensitive(a, "error");
    FUZZ_REQUIRE(e == NULL || (cJSON_IsString(e) && e->valuestring[0] != '\0'), "empty error to %.*s", (int)len, line);
    cJSON_Delete(a);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1u || size > 16384u) {
        return 0;
    }
    const fwcli_command_t *cmd = &FWCLI_COMMAND_TABLE[data[0] % FWCLI_NUM_COMMANDS];
    const char *p = (const char *)data + 1;
    const char *end = (const char *)data + size;
    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        const size_t len = (nl != NULL) ? (size_t)(nl - p) + 1u : (size_t)(end - p);
        char line[16384];
        memcpy(line, p, len);
        line[len] = '\0'; /* getline's buffer is terminated after the bytes it read */
        if (!fwcli_line_is_blank(line, len)) {
            char *answer = fwcli_answer_line(cmd, line, len);
            check_answer(line, len, answer);
            cJSON_free(answer);
        }
        p += len;
    }
    return 0;
}
