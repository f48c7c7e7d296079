/* json.c: the one JSON writer of rtg (plan, fuzzy, tune, bench, geomext
 * summaries). Non-finite numbers become null: JSON has no NaN. */
#include <math.h>
#include <stdio.h>

#include "rtg_util.h"

#define JSON_MAX_DEPTH 16

void rtg_json_init(rtg_json *j, FILE *f)
{
    j->f = f;
    j->depth = 0;
    for (int i = 0; i < JSON_MAX_DEPTH; i++) {
        j->count[i] = 0;
        j->close[i] = '}';
    }
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"': fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\n': fputs("\\n", f); break;
        case '\r': fputs("\\r", f); break;
        case '\t': fputs("\\t", f); break;
        default:
            if (*p < 0x20 || *p == 0x7f)
                fprintf(f, "\\u%04x", *p);
            else
                fputc(*p, f);
        }
    }
    fputc('"', f);
}

/* separator, indentation and key of the next value */
static void json_lead(rtg_json *j, const char *key)
{
    if (j->depth > 0) {
        int d = j->depth - 1;
        fputs(j->count[d] ? ",\n" : "\n", j->f);
        j->count[d]++;
        for (int i = 0; i < j->depth; i++)
            fputs("  ", j->f);
    }
    if (key) {
        json_string(j->f, key);
        fputs(": ", j->f);
    }
}

static void json_open(rtg_json *j, const char *key, char open, char close)
{
    if (j->depth >= JSON_MAX_DEPTH)
        return; /* a programming error: nothing sensible to write */
    json_lead(j, key);
    fputc(open, j->f);
    j->count[j->depth] = 0;
    j->close[j->depth] = close;
    j->depth++;
}

void rtg_json_object(rtg_json *j, const char *key) { json_open(j, key, '{', '}'); }
void rtg_json_array(rtg_json *j, const char *key) { json_open(j, key, '[', ']'); }

void rtg_json_end(rtg_json *j)
{
    if (j->depth <= 0)
        return;
    j->depth--;
    if (j->count[j->depth]) {
        fputc('\n', j->f);
        for (int i = 0; i < j->depth; i++)
            fputs("  ", j->f);
    }
    fputc(j->close[j->depth], j->f);
    if (j->depth == 0)
        fputc('\n', j->f);
}

void rtg_json_num(rtg_json *j, const char *key, double v, int prec)
{
    json_lead(j, key);
    if (isfinite(v))
        fprintf(j->f, "%.*g", prec, v);
    else
        fputs("null", j->f);
}

void rtg_json_fixed(rtg_json *j, const char *key, double v, int dec)
{
    json_lead(j, key);
    if (isfinite(v))
        fprintf(j->f, "%.*f", dec, v);
    else
        fputs("null", j->f);
}

void rtg_json_int(rtg_json *j, const char *key, long long v)
{
    json_lead(j, key);
    fprintf(j->f, "%lld", v);
}

void rtg_json_bool(rtg_json *j, const char *key, int v)
{
    json_lead(j, key);
    fputs(v ? "true" : "false", j->f);
}

void rtg_json_str(rtg_json *j, const char *key, const char *s)
{
    json_lead(j, key);
    if (s)
        json_string(j->f, s);
    else
        fputs("null", j->f);
}

void rtg_json_null(rtg_json *j, const char *key)
{
    json_lead(j, key);
    fputs("null", j->f);
}
