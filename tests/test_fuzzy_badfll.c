/* test_fuzzy_badfll.c: a malformed FLL file is rejected with the expected
 * "file:line: what is wrong". The file's first line states the expectation:
 *     # expect: LINE TEXT
 * usage: test_fuzzy_badfll FILE.fll */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzzy.h"

int main(int argc, char **argv)
{
    if (argc != 2)
        return 2;
    FILE *f = fopen(argv[1], "r");
    char line[512];
    int want_line = 0;
    if (!f || !fgets(line, sizeof line, f) || sscanf(line, "# expect: %d", &want_line) != 1) {
        printf("FAIL: %s: no '# expect: LINE TEXT' header\n", argv[1]);
        return 1;
    }
    fclose(f);
    line[strcspn(line, "\n")] = '\0';
    const char *text = strchr(line + 10, ' ') + 1;
    fz_engine *e = fz_engine_load(argv[1]);
    char prefix[1024];
    snprintf(prefix, sizeof prefix, "%s:%d: ", argv[1], want_line);
    const char *err = fz_engine_error(e);
    printf("error: %s\n", err);
    int ok = fz_engine_status(e) == FZ_ERR_PARSE && !strncmp(err, prefix, strlen(prefix)) && strstr(err, text);
    if (!ok)
        printf("FAIL: want status %d, prefix '%s' and '%s'\n", FZ_ERR_PARSE, prefix, text);
    fz_engine_free(e);
    return ok ? 0 : 1;
}
