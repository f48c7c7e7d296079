/* check.h: the tests' one assertion. CHECK(cond, fmt, ...) counts the check
 * and, when cond is false, prints "FAIL file:line: message" and counts the
 * failure; a test program returns failures != 0. slurp() reads a whole file
 * (NULL if it cannot), for the tests that inspect what a command wrote. */
#ifndef RTG_TESTS_CHECK_H
#define RTG_TESTS_CHECK_H
#include <stdio.h>
#include <stdlib.h>

static int failures = 0; /* failed checks */
static int checks = 0;   /* checks made */

#define CHECK(cond, ...)                                \
    do {                                                \
        checks++;                                       \
        if (!(cond)) {                                  \
            failures++;                                 \
            printf("FAIL %s:%d: ", __FILE__, __LINE__); \
            printf(__VA_ARGS__);                        \
            printf("\n");                               \
            fflush(stdout);                             \
        }                                               \
    } while (0)

static inline char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *s = NULL;
    long n = -1;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0)
        s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    if (s)
        s[n] = '\0';
    fclose(f);
    return s;
}
#endif
