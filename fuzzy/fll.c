/* fll.c: fuzzylite 6.0 FLL reader and writer, for Mamdani engines.
 *
 * FLL is line oriented: "Engine: name", then "InputVariable: name",
 * "OutputVariable: name", "RuleBlock: name" sections, each followed by
 * indented "key: value" lines; '#' starts a comment. Supported subset (the
 * rest is rejected with "file:line: what is wrong", never ignored):
 *   InputVariable   description enabled range lock-range term
 *   OutputVariable  the same and aggregation (Maximum) defuzzifier
 *                   (Centroid [N]) default lock-previous
 *   RuleBlock       description enabled conjunction (none Minimum
 *                   AlgebraicProduct) disjunction (none Maximum AlgebraicSum)
 *                   implication (Minimum AlgebraicProduct) activation
 *                   (General) rule
 *   term: NAME Triangle a b c [h] | Trapezoid a b c d [h] | Ramp s e [h]
 *   rule: if V is [not] T {and|or V is [not] T} then W is T {and W is T}
 *         [with weight]
 * Rules are resolved after the whole file is read, so their variables may
 * be declared anywhere.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fz_impl.h"
#include "crane.h"

typedef struct pending_rule {
    int block;
    int line;
    char *text;
} pending_rule;

typedef struct parser {
    fz_engine *e;
    const char *name;
    int line;
    pending_rule *pend;
    int npend, cappend;
    int *block_has_impl;
} parser;

static int perr(parser *P, int line, const char *fmt, ...)
{
    char msg[FZ_ERRLEN / 2];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (P->e->status == FZ_OK) {
        snprintf(P->e->err, sizeof P->e->err, "%s:%d: %s", P->name, line, msg);
        P->e->status = FZ_ERR_PARSE;
    }
    return -1;
}

static int nomem(parser *P)
{
    if (P->e->status == FZ_OK) {
        snprintf(P->e->err, sizeof P->e->err, "%s: out of memory", P->name);
        P->e->status = FZ_ERR_NOMEM;
    }
    return -1;
}

/* grow *arr (element size sz) to hold n + 1 */
static int grow(void **arr, int n, size_t sz)
{
    void *p = rtg_realloc(*arr, (size_t)(n + 1) * sz);
    if (!p)
        return -1;
    *arr = p;
    memset((char *)p + (size_t)n * sz, 0, sz);
    return 0;
}

static int parse_num(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == '\0' && errno != ERANGE ? 0 : -1;
}

static int parse_bool(const char *s, int *b)
{
    if (!strcmp(s, "true")) {
        *b = 1;
        return 0;
    }
    if (!strcmp(s, "false")) {
        *b = 0;
        return 0;
    }
    return -1;
}

/* split s in place at whitespace into at most max tokens; returns count */
static int tokens(char *s, char **tok, int max)
{
    int n = 0;
    char *p = s;
    while (*p) {
        while (isspace((unsigned char)*p))
            p++;
        if (!*p)
            break;
        if (n == max)
            return max + 1;
        tok[n++] = p;
        while (*p && !isspace((unsigned char)*p))
            p++;
        if (*p)
            *p++ = '\0';
    }
    return n;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    return s;
}

static int parse_term(parser *P, fz_var *v, char *val)
{
    char *tok[8];
    int n = tokens(val, tok, 7);
    if (n < 2)
        return perr(P, P->line, "term: expected 'term: NAME Kind parameters...'");
    static const struct { const char *name; fz_kind kind; int np; } kinds[] = {
        {"Triangle", FZ_TRIANGLE, 3}, {"Trapezoid", FZ_TRAPEZOID, 4}, {"Ramp", FZ_RAMP, 2}};
    int ki = -1;
    for (int i = 0; i < 3; i++)
        if (!strcmp(tok[1], kinds[i].name))
            ki = i;
    if (ki < 0)
        return perr(P, P->line, "term '%s': unsupported term type '%s' (Triangle, Trapezoid, Ramp)",
                    tok[0], tok[1]);
    int np = kinds[ki].np, got = n - 2;
    if (n > 7 || (got != np && got != np + 1))
        return perr(P, P->line, "term '%s': %s takes %d parameters and an optional height, got %d",
                    tok[0], tok[1], np, n > 7 ? n - 2 : got);
    for (int k = 0; k < v->nterms; k++)
        if (!strcmp(v->terms[k].name, tok[0]))
            return perr(P, P->line, "term '%s' defined twice in variable '%s'", tok[0], v->name);
    fz_term t = {0};
    t.kind = kinds[ki].kind;
    t.np = np;
    t.height = 1.0;
    for (int k = 0; k < got; k++) {
        double x;
        if (parse_num(tok[2 + k], &x))
            return perr(P, P->line, "term '%s': '%s' is not a number", tok[0], tok[2 + k]);
        if (k < np)
            t.p[k] = x;
        else {
            t.height = x;
            t.has_height = 1;
        }
    }
    const char *why = fz_term_check(&t);
    if (*why)
        return perr(P, P->line, "term '%s': %s", tok[0], why);
    if (grow((void **)&v->terms, v->nterms, sizeof(fz_term)))
        return nomem(P);
    t.name = fz_strdup(tok[0]);
    if (!t.name)
        return nomem(P);
    v->terms[v->nterms++] = t;
    return 0;
}

static int parse_op(const char *s, int kind, fz_op *op)
{
    /* kind 0: t-norm (conjunction/implication), 1: s-norm */
    if (!strcmp(s, "none") || !*s) {
        *op = FZ_OP_NONE;
        return 0;
    }
    if (kind == 0 && !strcmp(s, "Minimum")) {
        *op = FZ_OP_MINIMUM;
        return 0;
    }
    if (kind == 0 && !strcmp(s, "AlgebraicProduct")) {
        *op = FZ_OP_PRODUCT;
        return 0;
    }
    if (kind == 1 && !strcmp(s, "Maximum")) {
        *op = FZ_OP_MAXIMUM;
        return 0;
    }
    if (kind == 1 && !strcmp(s, "AlgebraicSum")) {
        *op = FZ_OP_SUM;
        return 0;
    }
    return -1;
}

static int var_name_taken(fz_engine *e, const char *name)
{
    return fz_engine_input_index(e, name) >= 0 || fz_engine_output_index(e, name) >= 0;
}

static int find_term(const fz_var *v, const char *name)
{
    for (int k = 0; k < v->nterms; k++)
        if (!strcmp(v->terms[k].name, name))
            return k;
    return -1;
}

static int is_hedge(const char *s)
{
    static const char *h[] = {"very", "somewhat", "extremely", "seldom", "any", NULL};
    for (int i = 0; h[i]; i++)
        if (!strcmp(s, h[i]))
            return 1;
    return 0;
}

/* Parse one rule into block b. */
static int parse_rule(parser *P, int b, int line, const char *text)
{
    fz_engine *e = P->e;
    fz_block *bl = &e->blocks[b];
    char buf[2048];
    if (strlen(text) >= sizeof buf)
        return perr(P, line, "rule too long");
    strcpy(buf, text);
    char *tok[256];
    int n = tokens(buf, tok, 255);
    if (n > 255)
        return perr(P, line, "rule too long");
    if (n < 1 || strcmp(tok[0], "if"))
        return perr(P, line, "rule must start with 'if'");
    fz_rule ru = {0};
    ru.weight = 1.0;
    int i = 1, then_seen = 0, conn = 0; /* conn: 1 and, 2 or */
    for (;;) {
        /* proposition: VAR is [not] TERM */
        if (i >= n) {
            rtg_free(ru.ante);
            rtg_free(ru.cons);
            return perr(P, line, "rule: incomplete proposition after '%s'", tok[i - 1]);
        }
        const char *vn = tok[i];
        if (i + 1 >= n || strcmp(tok[i + 1], "is")) {
            rtg_free(ru.ante);
            rtg_free(ru.cons);
            return perr(P, line, "rule: expected 'is' after '%s'", vn);
        }
        int neg = 0, j = i + 2;
        if (j < n && !then_seen && !strcmp(tok[j], "not")) {
            neg = 1;
            j++;
        }
        if (j >= n) {
            rtg_free(ru.ante);
            rtg_free(ru.cons);
            return perr(P, line, "rule: missing term after '%s is'", vn);
        }
        const char *tn = tok[j];
        int vi = then_seen ? fz_engine_output_index(e, vn) : fz_engine_input_index(e, vn);
        if (vi < 0) {
            rtg_free(ru.ante);
            rtg_free(ru.cons);
            if (then_seen && fz_engine_input_index(e, vn) >= 0)
                return perr(P, line, "rule: '%s' is an input, not an output", vn);
            if (!then_seen && fz_engine_output_index(e, vn) >= 0)
                return perr(P, line, "rule: output '%s' in the antecedent is not supported", vn);
            return perr(P, line, "rule: unknown variable '%s'", vn);
        }
        const fz_var *v = then_seen ? &e->out[vi] : &e->in[vi];
        int ti = find_term(v, tn);
        if (ti < 0) {
            rtg_free(ru.ante);
            rtg_free(ru.cons);
            if (is_hedge(tn))
                return perr(P, line, "rule: hedge '%s' is not supported", tn);
            return perr(P, line, "rule: unknown term '%s' of variable '%s'", tn, vn);
        }
        fz_prop pr = {vi, ti, neg};
        if (then_seen) {
            if (grow((void **)&ru.cons, ru.ncons, sizeof pr)) {
                rtg_free(ru.ante);
                rtg_free(ru.cons);
                return nomem(P);
            }
            ru.cons[ru.ncons++] = pr;
        } else {
            if (grow((void **)&ru.ante, ru.nante, sizeof pr)) {
                rtg_free(ru.ante);
                rtg_free(ru.cons);
                return nomem(P);
            }
            ru.ante[ru.nante++] = pr;
        }
        i = j + 1;
        if (i >= n) {
            if (!then_seen) {
                rtg_free(ru.ante);
                rtg_free(ru.cons);
                return perr(P, line, "rule: missing 'then'");
            }
            break;
        }
        if (!then_seen && !strcmp(tok[i], "then")) {
            then_seen = 1;
            i++;
            continue;
        }
        if (then_seen && !strcmp(tok[i], "with")) {
            if (i + 2 != n || parse_num(tok[i + 1], &ru.weight) || !(ru.weight >= 0.0 && ru.weight <= 1.0)) {
                rtg_free(ru.ante);
                rtg_free(ru.cons);
                return perr(P, line, "rule: 'with' needs one weight in [0, 1] at the end");
            }
            ru.has_weight = 1;
            break;
        }
        int c = !strcmp(tok[i], "and") ? 1 : !strcmp(tok[i], "or") ? 2 : 0;
        if (!c || (then_seen && c == 2)) {
            rtg_free(ru.ante);
            rtg_free(ru.cons);
            return perr(P, line, "rule: unexpected '%s'", tok[i]);
        }
        if (!then_seen) {
            if (conn && c != conn) {
                rtg_free(ru.ante);
                rtg_free(ru.cons);
                return perr(P, line, "rule: mixing 'and' and 'or' is not supported");
            }
            conn = c;
        }
        i++;
        if (i >= n) {
            rtg_free(ru.ante);
            rtg_free(ru.cons);
            return perr(P, line, "rule: incomplete proposition after '%s'", tok[i - 1]);
        }
    }
    ru.is_or = conn == 2;
    if (conn == 1 && bl->conj == FZ_OP_NONE) {
        rtg_free(ru.ante);
        rtg_free(ru.cons);
        return perr(P, line, "rule uses 'and' but the rule block's conjunction is none");
    }
    if (conn == 2 && bl->disj == FZ_OP_NONE) {
        rtg_free(ru.ante);
        rtg_free(ru.cons);
        return perr(P, line, "rule uses 'or' but the rule block's disjunction is none");
    }
    if (grow((void **)&bl->rules, bl->nrules, sizeof ru)) {
        rtg_free(ru.ante);
        rtg_free(ru.cons);
        return nomem(P);
    }
    bl->rules[bl->nrules++] = ru;
    return 0;
}

enum { SEC_NONE, SEC_ENGINE, SEC_IN, SEC_OUT, SEC_BLOCK };

static int set_desc(char **dst, const char *val)
{
    rtg_free(*dst);
    *dst = fz_strdup(val);
    return *dst ? 0 : -1;
}

static int parse_text(parser *P, char *text)
{
    fz_engine *e = P->e;
    int sec = SEC_NONE;
    P->line = 0;
    char *ln = text;
    while (ln) {
        char *nl = strchr(ln, '\n');
        if (nl)
            *nl = '\0';
        P->line++;
        char *hash = strchr(ln, '#');
        if (hash)
            *hash = '\0';
        char *s = trim(ln);
        ln = nl ? nl + 1 : NULL;
        if (!*s)
            continue;
        char *colon = strchr(s, ':');
        if (!colon)
            return perr(P, P->line, "expected 'key: value', got '%s'", s);
        *colon = '\0';
        char *key = trim(s), *val = trim(colon + 1);
        if (!strcmp(key, "Engine")) {
            if (sec != SEC_NONE)
                return perr(P, P->line, "'Engine:' must come first, once");
            sec = SEC_ENGINE;
            if (set_desc(&e->name, val))
                return nomem(P);
            continue;
        }
        if (!strcmp(key, "InputVariable") || !strcmp(key, "OutputVariable")) {
            int isin = key[0] == 'I';
            if (!*val || strchr(val, ' '))
                return perr(P, P->line, "%s needs a name without spaces", key);
            if (var_name_taken(e, val))
                return perr(P, P->line, "variable '%s' defined twice", val);
            fz_var **arr = isin ? &e->in : &e->out;
            int *cnt = isin ? &e->nin : &e->nout;
            if (grow((void **)arr, *cnt, sizeof(fz_var)))
                return nomem(P);
            fz_var *v = &(*arr)[*cnt];
            (*cnt)++;
            v->name = fz_strdup(val);
            if (!v->name)
                return nomem(P);
            v->enabled = 1;
            v->line = P->line;
            v->min = -INFINITY;
            v->max = INFINITY;
            v->resolution = 100; /* fuzzylite's default */
            v->def = NAN;
            v->previous = NAN;
            sec = isin ? SEC_IN : SEC_OUT;
            continue;
        }
        if (!strcmp(key, "RuleBlock")) {
            if (grow((void **)&e->blocks, e->nblocks, sizeof(fz_block)) ||
                grow((void **)&P->block_has_impl, e->nblocks, sizeof(int)))
                return nomem(P);
            fz_block *bl = &e->blocks[e->nblocks++];
            bl->name = fz_strdup(val);
            if (!bl->name)
                return nomem(P);
            bl->enabled = 1;
            sec = SEC_BLOCK;
            continue;
        }
        if (sec == SEC_NONE)
            return perr(P, P->line, "expected 'Engine:' before '%s'", key);
        if (sec == SEC_ENGINE) {
            if (!strcmp(key, "description")) {
                if (set_desc(&e->description, val))
                    return nomem(P);
                continue;
            }
            return perr(P, P->line, "unknown keyword '%s' in Engine", key);
        }
        if (sec == SEC_IN || sec == SEC_OUT) {
            fz_var *v = sec == SEC_IN ? &e->in[e->nin - 1] : &e->out[e->nout - 1];
            if (!strcmp(key, "description")) {
                if (set_desc(&v->description, val))
                    return nomem(P);
            } else if (!strcmp(key, "enabled")) {
                if (parse_bool(val, &v->enabled))
                    return perr(P, P->line, "enabled: expected true or false, got '%s'", val);
            } else if (!strcmp(key, "range")) {
                char *tok[3];
                if (tokens(val, tok, 2) != 2 || parse_num(tok[0], &v->min) || parse_num(tok[1], &v->max))
                    return perr(P, P->line, "range: expected two numbers");
                if (!isfinite(v->min) || !isfinite(v->max) || !(v->min < v->max))
                    return perr(P, P->line, "range: need finite minimum < maximum");
            } else if (!strcmp(key, "lock-range")) {
                if (parse_bool(val, &v->lock_range))
                    return perr(P, P->line, "lock-range: expected true or false, got '%s'", val);
            } else if (!strcmp(key, "term")) {
                if (parse_term(P, v, val))
                    return -1;
            } else if (sec == SEC_OUT && !strcmp(key, "aggregation")) {
                if (strcmp(val, "Maximum"))
                    return perr(P, P->line, "aggregation: only Maximum is supported, got '%s'", val);
            } else if (sec == SEC_OUT && !strcmp(key, "defuzzifier")) {
                char *tok[3];
                int nt = tokens(val, tok, 2);
                if (nt < 1 || nt > 2 || strcmp(tok[0], "Centroid"))
                    return perr(P, P->line, "defuzzifier: only 'Centroid [N]' is supported");
                if (nt == 2) {
                    double r;
                    if (parse_num(tok[1], &r) || r != floor(r) || r < 1 || r > 1e8)
                        return perr(P, P->line, "defuzzifier: resolution must be an integer >= 1, got '%s'",
                                    tok[1]);
                    v->resolution = (int)r;
                }
            } else if (sec == SEC_OUT && !strcmp(key, "default")) {
                if (parse_num(val, &v->def))
                    return perr(P, P->line, "default: '%s' is not a number", val);
            } else if (sec == SEC_OUT && !strcmp(key, "lock-previous")) {
                if (parse_bool(val, &v->lock_previous))
                    return perr(P, P->line, "lock-previous: expected true or false, got '%s'", val);
            } else {
                return perr(P, P->line, "unknown keyword '%s' in %s", key,
                            sec == SEC_IN ? "InputVariable" : "OutputVariable");
            }
            continue;
        }
        /* SEC_BLOCK */
        fz_block *bl = &e->blocks[e->nblocks - 1];
        if (!strcmp(key, "description")) {
            if (set_desc(&bl->description, val))
                return nomem(P);
        } else if (!strcmp(key, "enabled")) {
            if (parse_bool(val, &bl->enabled))
                return perr(P, P->line, "enabled: expected true or false, got '%s'", val);
        } else if (!strcmp(key, "conjunction")) {
            if (parse_op(val, 0, &bl->conj))
                return perr(P, P->line, "conjunction: unsupported '%s' (none, Minimum, AlgebraicProduct)", val);
        } else if (!strcmp(key, "disjunction")) {
            if (parse_op(val, 1, &bl->disj))
                return perr(P, P->line, "disjunction: unsupported '%s' (none, Maximum, AlgebraicSum)", val);
        } else if (!strcmp(key, "implication")) {
            if (parse_op(val, 0, &bl->impl) || bl->impl == FZ_OP_NONE)
                return perr(P, P->line, "implication: unsupported '%s' (Minimum, AlgebraicProduct)", val);
            P->block_has_impl[e->nblocks - 1] = P->line;
        } else if (!strcmp(key, "activation")) {
            if (strcmp(val, "General") && strcmp(val, "none") && *val)
                return perr(P, P->line, "activation: only General is supported, got '%s'", val);
        } else if (!strcmp(key, "rule")) {
            if (grow((void **)&P->pend, P->npend, sizeof(pending_rule)))
                return nomem(P);
            pending_rule *pr = &P->pend[P->npend++];
            pr->block = e->nblocks - 1;
            pr->line = P->line;
            pr->text = fz_strdup(val);
            if (!pr->text)
                return nomem(P);
        } else {
            return perr(P, P->line, "unknown keyword '%s' in RuleBlock", key);
        }
    }
    if (sec == SEC_NONE)
        return perr(P, P->line > 0 ? P->line : 1, "empty file: no 'Engine:'");
    if (e->nout == 0)
        return perr(P, P->line, "no OutputVariable");
    for (int j = 0; j < e->nout; j++)
        if (e->out[j].nterms == 0)
            return perr(P, P->line, "output '%s' has no terms", e->out[j].name);
    /* a range is required: the centroid integrates over it, and the writer
     * must produce a file that reads back (found by fuzzing) */
    for (int i = 0; i < e->nin + e->nout; i++) {
        const fz_var *v = i < e->nin ? &e->in[i] : &e->out[i - e->nin];
        if (!isfinite(v->min) || !isfinite(v->max))
            return perr(P, v->line, "%s '%s' has no 'range: MIN MAX'", i < e->nin ? "input" : "output", v->name);
    }
    /* one implication for the engine */
    e->impl = FZ_OP_MINIMUM;
    int first = 1;
    for (int b = 0; b < e->nblocks; b++) {
        if (!P->block_has_impl[b])
            return perr(P, P->line, "rule block %d ('%s') has no implication", b + 1, e->blocks[b].name);
        if (first)
            e->impl = e->blocks[b].impl;
        else if (e->blocks[b].impl != e->impl)
            return perr(P, P->block_has_impl[b], "implication: all rule blocks must use the same one");
        first = 0;
    }
    for (int r = 0; r < P->npend; r++)
        if (parse_rule(P, P->pend[r].block, P->pend[r].line, P->pend[r].text))
            return -1;
    return 0;
}

fz_engine *fz_engine_parse(const char *text, const char *name)
{
    fz_engine *e = rtg_calloc(1, sizeof *e);
    if (!e)
        return NULL;
    e->status = FZ_OK;
    e->centroid = FZ_CENTROID_EXACT;
    parser P = {0};
    P.e = e;
    P.name = name ? name : "<fll>";
    char *copy = fz_strdup(text);
    if (!copy) {
        nomem(&P);
    } else if (parse_text(&P, copy) == 0) {
        if (fz_engine_finish(e))
            nomem(&P);
    }
    rtg_free(copy);
    for (int r = 0; r < P.npend; r++)
        rtg_free(P.pend[r].text);
    rtg_free(P.pend);
    rtg_free(P.block_has_impl);
    return e;
}

fz_engine *fz_engine_load(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        fz_engine *e = rtg_calloc(1, sizeof *e);
        if (!e)
            return NULL;
        e->status = FZ_ERR_IO;
        snprintf(e->err, sizeof e->err, "%s: cannot open: %s", path, strerror(errno));
        return e;
    }
    size_t cap = 4096, n = 0;
    char *buf = rtg_malloc(cap);
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (n + 1 < cap)
            break;
        char *nb = rtg_realloc(buf, cap * 2);
        if (!nb) {
            rtg_free(buf);
            buf = NULL;
            break;
        }
        buf = nb;
        cap *= 2;
    }
    int rerr = ferror(f);
    fclose(f);
    if (!buf)
        return NULL;
    buf[n] = '\0';
    fz_engine *e;
    if (rerr) {
        e = rtg_calloc(1, sizeof *e);
        if (e) {
            e->status = FZ_ERR_IO;
            snprintf(e->err, sizeof e->err, "%s: read error", path);
        }
    } else if (memchr(buf, '\0', n)) {
        e = rtg_calloc(1, sizeof *e);
        if (e) {
            e->status = FZ_ERR_PARSE;
            snprintf(e->err, sizeof e->err, "%s:1: not a text file", path);
        }
    } else {
        e = fz_engine_parse(buf, path);
    }
    rtg_free(buf);
    return e;
}

/* ------------------------------------------------------------------ */
/* Writer                                                              */
/* ------------------------------------------------------------------ */
/* shortest of %.15g .. %.17g that reads back exactly */
static void put_num(FILE *f, double x)
{
    if (isnan(x)) {
        fputs("nan", f);
        return;
    }
    if (isinf(x)) {
        fputs(x > 0 ? "inf" : "-inf", f);
        return;
    }
    char buf[40];
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, sizeof buf, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    fputs(buf, f);
}

static const char *op_name(fz_op op)
{
    switch (op) {
    case FZ_OP_MINIMUM: return "Minimum";
    case FZ_OP_PRODUCT: return "AlgebraicProduct";
    case FZ_OP_MAXIMUM: return "Maximum";
    case FZ_OP_SUM: return "AlgebraicSum";
    default: return "none";
    }
}

static void write_var(FILE *f, const fz_var *v, int out)
{
    static const char *kn[] = {"Triangle", "Trapezoid", "Ramp"};
    fprintf(f, "%s: %s\n", out ? "OutputVariable" : "InputVariable", v->name);
    if (v->description && *v->description)
        fprintf(f, "  description: %s\n", v->description);
    fprintf(f, "  enabled: %s\n  range: ", v->enabled ? "true" : "false");
    put_num(f, v->min);
    fputc(' ', f);
    put_num(f, v->max);
    fprintf(f, "\n  lock-range: %s\n", v->lock_range ? "true" : "false");
    if (out) {
        fprintf(f, "  aggregation: Maximum\n  defuzzifier: Centroid %d\n  default: ", v->resolution);
        put_num(f, v->def);
        fprintf(f, "\n  lock-previous: %s\n", v->lock_previous ? "true" : "false");
    }
    for (int k = 0; k < v->nterms; k++) {
        const fz_term *t = &v->terms[k];
        fprintf(f, "  term: %s %s", t->name, kn[t->kind]);
        for (int q = 0; q < t->np; q++) {
            fputc(' ', f);
            put_num(f, t->p[q]);
        }
        if (t->has_height || t->height != 1.0) {
            fputc(' ', f);
            put_num(f, t->height);
        }
        fputc('\n', f);
    }
}

fz_result fz_engine_write(fz_engine *e, FILE *f)
{
    fprintf(f, "Engine: %s\n", e->name ? e->name : "");
    if (e->description && *e->description)
        fprintf(f, "  description: %s\n", e->description);
    for (int i = 0; i < e->nin; i++)
        write_var(f, &e->in[i], 0);
    for (int j = 0; j < e->nout; j++)
        write_var(f, &e->out[j], 1);
    for (int b = 0; b < e->nblocks; b++) {
        const fz_block *bl = &e->blocks[b];
        fprintf(f, "RuleBlock: %s\n", bl->name ? bl->name : "");
        if (bl->description && *bl->description)
            fprintf(f, "  description: %s\n", bl->description);
        fprintf(f, "  enabled: %s\n  conjunction: %s\n  disjunction: %s\n  implication: %s\n"
                   "  activation: General\n",
                bl->enabled ? "true" : "false", op_name(bl->conj), op_name(bl->disj), op_name(bl->impl));
        for (int r = 0; r < bl->nrules; r++) {
            const fz_rule *ru = &bl->rules[r];
            fputs("  rule: if", f);
            for (int a = 0; a < ru->nante; a++)
                fprintf(f, "%s %s is %s%s", a ? (ru->is_or ? " or" : " and") : "", e->in[ru->ante[a].var].name,
                        ru->ante[a].negate ? "not " : "",
                        e->in[ru->ante[a].var].terms[ru->ante[a].term].name);
            fputs(" then", f);
            for (int c = 0; c < ru->ncons; c++)
                fprintf(f, "%s %s is %s", c ? " and" : "", e->out[ru->cons[c].var].name,
                        e->out[ru->cons[c].var].terms[ru->cons[c].term].name);
            if (ru->has_weight || ru->weight != 1.0) {
                fputs(" with ", f);
                put_num(f, ru->weight);
            }
            fputc('\n', f);
        }
    }
    if (ferror(f)) {
        snprintf(e->err, sizeof e->err, "write error");
        return FZ_ERR_IO;
    }
    return FZ_OK;
}

fz_engine *fz_engine_clone(const fz_engine *e)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return NULL;
    fz_engine_write((fz_engine *)e, f);
    fclose(f);
    if (!buf)
        return NULL;
    fz_engine *c = fz_engine_parse(buf, e->name ? e->name : "<clone>");
    rtg_free(buf);
    if (c && c->status != FZ_OK) {
        fz_engine_free(c);
        return NULL;
    }
    if (c)
        c->centroid = e->centroid;
    return c;
}
