/* fll.c: fuzzylite 6.0 FLL reader and writer, for Mamdani engines.
 *
 * FLL is line oriented: "Engine: name", then "InputVariable: name",
 * "OutputVariable: name", "RuleBlock: name" sections, each followed by
 * indented "key: value" lines; '#' starts a comment. Supported subset (the
 * rest is rejected with "file:line: what is wrong", never ignored; fuzzylite
 * itself prints a message for a rule it cannot read and goes on without it):
 *   InputVariable   description enabled range lock-range term
 *   OutputVariable  the same and aggregation (Maximum) defuzzifier
 *                   (Centroid [N], 1 <= N <= 10^6) default lock-previous
 *   RuleBlock       description enabled conjunction (none Minimum
 *                   AlgebraicProduct) disjunction (none Maximum AlgebraicSum)
 *                   implication (Minimum AlgebraicProduct) activation
 *                   (General) rule
 *   term: NAME Kind parameters... [height], Kind one of fuzzylite's Triangle
 *         Trapezoid Ramp Rectangle Gaussian GaussianProduct Bell Sigmoid
 *         SShape ZShape PiShape Cosine Spike Discrete (fuzzy.h)
 *   rule: if ANTECEDENT then W is [hedge]... T {and W is [hedge]... T} [with weight]
 *         ANTECEDENT: propositions V is [hedge]... T (or V is [hedge]... any)
 *         joined by and / or with parentheses, read as fuzzylite 6.0 does
 *         (parse_rule); hedges not very somewhat seldom extremely any.
 * Names (variables, terms) are letters, digits, '_' and '.' (fuzzylite
 * silently drops other characters) and not a word of the rule syntax or of
 * fuzzylite's formula parser (which would misread the rule). Rules are
 * resolved after the whole file is read, so their variables may be declared
 * anywhere.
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

/* words of fuzzylite's rule syntax and its formula parser (Function's
 * operators and functions): a variable or term so named would be misread */
static const char *const reserved[] = {
    "if", "is", "then", "with", "and", "or", "not", "very", "somewhat", "seldom", "extremely", "any",
    "gt", "ge", "eq", "neq", "le", "lt", "min", "max", "acos", "asin", "atan", "ceil", "cos", "cosh",
    "exp", "abs", "fabs", "floor", "log", "log10", "round", "sin", "sinh", "sqrt", "tan", "tanh",
    "log1p", "acosh", "asinh", "atanh", "pow", "atan2", "fmod", NULL};

/* fuzzylite keeps only letters, digits, '_' and '.' of a name (Op::validName),
 * silently; we refuse the rest. "" if fine, else what is wrong. */
static const char *name_check(const char *s)
{
    if (!*s)
        return "is empty";
    for (const char *c = s; *c; c++)
        if (!(isalnum((unsigned char)*c) || *c == '_' || *c == '.'))
            return "may hold only letters, digits, '_' and '.' (fuzzylite drops the other characters)";
    for (int i = 0; reserved[i]; i++)
        if (!strcmp(s, reserved[i]))
            return "is a word of fuzzylite's rule syntax";
    return "";
}

static int parse_term(parser *P, fz_var *v, char *val)
{
    /* count tokens first: Discrete takes any number of pairs */
    int cnt = 0;
    for (char *q = val; *q;) {
        while (isspace((unsigned char)*q))
            q++;
        if (!*q)
            break;
        cnt++;
        while (*q && !isspace((unsigned char)*q))
            q++;
    }
    if (cnt < 2)
        return perr(P, P->line, "term: expected 'term: NAME Kind parameters...'");
    char **tok = rtg_malloc((size_t)cnt * sizeof *tok);
    if (!tok)
        return nomem(P);
    int n = tokens(val, tok, cnt);
    int ki = -1, rc = -1;
    for (int i = 0; i < FZ_KIND_N; i++)
        if (!strcmp(tok[1], fz_kind_name[i]))
            ki = i;
    fz_term t = {0};
    const char *why = name_check(tok[0]);
    if (*why) {
        perr(P, P->line, "term name '%s' %s", tok[0], why);
        goto out;
    }
    if (ki < 0) {
        perr(P, P->line,
             "term '%s': unsupported term type '%s' (Triangle, Trapezoid, Ramp, Rectangle, Gaussian, "
             "GaussianProduct, Bell, Sigmoid, SShape, ZShape, PiShape, Cosine, Spike, Discrete)",
             tok[0], tok[1]);
        goto out;
    }
    int np = fz_kind_np[ki], got = n - 2;
    if (ki == FZ_DISCRETE) {
        if (got < 2) {
            perr(P, P->line, "term '%s': Discrete takes x y pairs and an optional height, got %d values",
                 tok[0], got);
            goto out;
        }
    } else if (got != np && got != np + 1) {
        perr(P, P->line, "term '%s': %s takes %d parameters and an optional height, got %d", tok[0], tok[1],
             np, got);
        goto out;
    }
    for (int k = 0; k < v->nterms; k++)
        if (!strcmp(v->terms[k].name, tok[0])) {
            perr(P, P->line, "term '%s' defined twice in variable '%s'", tok[0], v->name);
            goto out;
        }
    t.kind = (fz_kind)ki;
    t.np = np;
    t.height = 1.0;
    t.line = P->line;
    if (ki == FZ_DISCRETE) {
        t.nxy = got / 2;
        t.xy = rtg_malloc((size_t)t.nxy * 2 * sizeof(double));
        if (!t.xy) {
            nomem(P);
            goto out;
        }
    }
    for (int k = 0; k < got; k++) {
        double x;
        if (parse_num(tok[2 + k], &x)) {
            perr(P, P->line, "term '%s': '%s' is not a number", tok[0], tok[2 + k]);
            goto out;
        }
        if (ki == FZ_DISCRETE && k < 2 * t.nxy)
            t.xy[k] = x;
        else if (ki != FZ_DISCRETE && k < np)
            t.p[k] = x;
        else {
            t.height = x;
            t.has_height = 1;
        }
    }
    why = fz_term_check(&t);
    if (*why) {
        perr(P, P->line, "term '%s': %s", tok[0], why);
        goto out;
    }
    if (grow((void **)&v->terms, v->nterms, sizeof(fz_term))) {
        nomem(P);
        goto out;
    }
    t.name = fz_strdup(tok[0]);
    if (!t.name) {
        nomem(P);
        goto out;
    }
    v->terms[v->nterms++] = t;
    t.xy = NULL;
    rc = 0;
out:
    rtg_free(t.xy);
    rtg_free(tok);
    return rc;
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

static int hedge_index(const char *s)
{
    for (int i = 0; i < 6; i++)
        if (!strcmp(s, fz_hedge_name[i]))
            return i;
    return -1;
}

#define RULE_MAXTOK 512

/* A rule, as fuzzylite 6.0 reads it (Rule::load, Antecedent::load,
 * Consequent::load): "if ANTECEDENT then CONSEQUENT [with WEIGHT]"; the
 * antecedent goes to postfix by Function::toPostfix's shunting yard ('(' and
 * ')' split off, `and` precedence 60 over `or` 50, both left-associative),
 * then through Antecedent::load's state machine over the postfix tokens. */
enum { S_VARIABLE = 1, S_IS = 2, S_HEDGE = 4, S_TERM = 8, S_AND_OR = 16 };

typedef struct rule_build {
    fz_rule ru;
    int *roots; /* operand roots while reading the postfix */
} rule_build;

static void rule_clean(rule_build *B)
{
    rtg_free(B->ru.ante);
    rtg_free(B->ru.cons);
    rtg_free(B->roots);
    memset(B, 0, sizeof *B);
}

static int rule_fail(parser *P, rule_build *B, int line, const char *fmt, ...)
{
    char msg[FZ_ERRLEN / 2];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    rule_clean(B);
    return perr(P, line, "rule: %s", msg);
}

static int parse_rule(parser *P, int b, int line, const char *text)
{
    fz_engine *e = P->e;
    fz_block *bl = &e->blocks[b];
    rule_build B = {0};
    B.ru.weight = 1.0;
    /* split off parentheses, then at whitespace */
    char buf[4 * 2048];
    size_t o = 0;
    for (const char *c = text; *c; c++) {
        if (o + 4 >= sizeof buf)
            return rule_fail(P, &B, line, "too long");
        if (*c == '(' || *c == ')') {
            buf[o++] = ' ';
            buf[o++] = *c;
            buf[o++] = ' ';
        } else {
            buf[o++] = *c;
        }
    }
    buf[o] = '\0';
    char *tok[RULE_MAXTOK + 1];
    int n = tokens(buf, tok, RULE_MAXTOK);
    if (n > RULE_MAXTOK)
        return rule_fail(P, &B, line, "too long (more than %d words)", RULE_MAXTOK);
    if (n < 1 || strcmp(tok[0], "if"))
        return perr(P, line, "rule must start with 'if'");
    int then_at = -1, with_at = -1;
    for (int i = 1; i < n && then_at < 0; i++)
        if (!strcmp(tok[i], "then"))
            then_at = i;
    if (then_at < 0)
        return rule_fail(P, &B, line, "missing 'then'");
    for (int i = then_at + 1; i < n && with_at < 0; i++)
        if (!strcmp(tok[i], "with"))
            with_at = i;
    if (then_at == 1)
        return rule_fail(P, &B, line, "empty antecedent (nothing between 'if' and 'then')");
    int cons_end = with_at < 0 ? n : with_at;
    if (cons_end == then_at + 1)
        return rule_fail(P, &B, line, "empty consequent (nothing after 'then')");
    if (with_at >= 0) {
        if (with_at + 2 != n || parse_num(tok[with_at + 1], &B.ru.weight) ||
            !(B.ru.weight >= 0.0 && B.ru.weight <= 1.0))
            return rule_fail(P, &B, line, "'with' needs one weight in [0, 1] at the end");
        B.ru.has_weight = 1;
    }

    /* antecedent to postfix */
    int post[RULE_MAXTOK], npost = 0, opstk[RULE_MAXTOK], nop = 0;
    for (int i = 1; i < then_at; i++) {
        const char *t = tok[i];
        int prec = !strcmp(t, "and") ? 60 : !strcmp(t, "or") ? 50 : 0;
        if (prec) {
            while (nop > 0 && strcmp(tok[opstk[nop - 1]], "(")) {
                int p2 = !strcmp(tok[opstk[nop - 1]], "and") ? 60 : 50;
                if (prec > p2)
                    break;
                post[npost++] = opstk[--nop];
            }
            opstk[nop++] = i;
        } else if (!strcmp(t, "(")) {
            opstk[nop++] = i;
        } else if (!strcmp(t, ")")) {
            while (nop > 0 && strcmp(tok[opstk[nop - 1]], "("))
                post[npost++] = opstk[--nop];
            if (nop == 0)
                return rule_fail(P, &B, line, "a ')' without its '('");
            nop--;
        } else {
            post[npost++] = i;
        }
    }
    while (nop > 0) {
        if (!strcmp(tok[opstk[nop - 1]], "("))
            return rule_fail(P, &B, line, "a '(' without its ')'");
        post[npost++] = opstk[--nop];
    }
    if (npost == 0)
        return rule_fail(P, &B, line, "empty antecedent");

    /* the state machine over the postfix tokens */
    B.ru.ante = rtg_calloc((size_t)npost, sizeof(fz_node));
    B.roots = rtg_malloc((size_t)npost * sizeof(int));
    if (!B.ru.ante || !B.roots) {
        rule_clean(&B);
        return nomem(P);
    }
    int state = S_VARIABLE, nroots = 0;
    fz_node *cur = NULL;
    const char *last = tok[0];
    for (int q = 0; q < npost; q++) {
        const char *t = tok[post[q]];
        last = t;
        if (state & S_VARIABLE) {
            int vi = fz_engine_input_index(e, t);
            if (vi < 0 && fz_engine_output_index(e, t) >= 0)
                return rule_fail(P, &B, line, "output '%s' in the antecedent is not supported", t);
            if (vi >= 0) {
                cur = &B.ru.ante[B.ru.nante];
                cur->kind = FZ_N_PROP;
                cur->prop.var = vi;
                cur->prop.term = -1;
                B.roots[nroots++] = B.ru.nante++;
                state = S_IS;
                continue;
            }
        }
        if ((state & S_IS) && !strcmp(t, "is")) {
            state = S_HEDGE | S_TERM;
            continue;
        }
        if (state & S_HEDGE) {
            int h = hedge_index(t);
            if (h >= 0) {
                if (cur->prop.nhedge == FZ_MAXHEDGE)
                    return rule_fail(P, &B, line, "more than %d hedges in one proposition", FZ_MAXHEDGE);
                cur->prop.hedge[cur->prop.nhedge++] = (unsigned char)h;
                state = h == FZ_H_ANY ? S_VARIABLE | S_AND_OR : S_HEDGE | S_TERM;
                continue;
            }
        }
        if (state & S_TERM) {
            int ti = find_term(&e->in[cur->prop.var], t);
            if (ti >= 0) {
                cur->prop.term = ti;
                state = S_VARIABLE | S_AND_OR;
                continue;
            }
        }
        if ((state & S_AND_OR) && (!strcmp(t, "and") || !strcmp(t, "or"))) {
            int isand = t[0] == 'a';
            if (nroots < 2)
                return rule_fail(P, &B, line, "'%s' needs a proposition on each side", t);
            if (isand && bl->conj == FZ_OP_NONE) {
                rule_clean(&B);
                return perr(P, line, "rule uses 'and' but the rule block's conjunction is none");
            }
            if (!isand && bl->disj == FZ_OP_NONE) {
                rule_clean(&B);
                return perr(P, line, "rule uses 'or' but the rule block's disjunction is none");
            }
            fz_node *nd = &B.ru.ante[B.ru.nante];
            nd->kind = isand ? FZ_N_AND : FZ_N_OR;
            nd->left = B.roots[nroots - 2];
            nroots -= 2;
            B.roots[nroots++] = B.ru.nante++;
            state = S_VARIABLE | S_AND_OR;
            continue;
        }
        /* what fuzzylite would say, with our words */
        if (state & (S_VARIABLE | S_AND_OR)) {
            if (!(state & S_AND_OR) || (q + 1 < npost && !strcmp(tok[post[q + 1]], "is")))
                return rule_fail(P, &B, line, "unknown variable '%s'", t);
            return rule_fail(P, &B, line, "expected a variable, 'and' or 'or', got '%s'", t);
        }
        if (state & S_IS)
            return rule_fail(P, &B, line, "expected 'is' after '%s', got '%s'",
                             e->in[cur->prop.var].name, t);
        if (!strcmp(t, "and") || !strcmp(t, "or") || !strcmp(t, "then"))
            return rule_fail(P, &B, line, "missing term after '%s is'", e->in[cur->prop.var].name);
        return rule_fail(P, &B, line, "unknown term '%s' of variable '%s'", t, e->in[cur->prop.var].name);
    }
    if (state & S_IS)
        return rule_fail(P, &B, line, "expected 'is' after '%s'", last);
    if (state == (S_HEDGE | S_TERM))
        return rule_fail(P, &B, line, "missing term after '%s is'", e->in[cur->prop.var].name);
    if (nroots != 1)
        return rule_fail(P, &B, line, "propositions not joined by 'and' or 'or'");
    /* a chain of one operator from the left, for a faster evaluation */
    B.ru.chain = B.ru.nante >= 3 ? B.ru.ante[2].kind : 0;
    for (int a = 0; a < B.ru.nante && B.ru.chain; a++)
        if ((a == 0 || a % 2 == 1) ? B.ru.ante[a].kind != FZ_N_PROP : B.ru.ante[a].kind != B.ru.chain)
            B.ru.chain = 0;
    rtg_free(B.roots);
    B.roots = NULL;

    /* consequent: W is [hedge]... T {and W is [hedge]... T} (Consequent::load) */
    int i = then_at + 1;
    for (;;) {
        const char *vn = tok[i];
        if (!strcmp(vn, "(") || !strcmp(vn, ")"))
            return rule_fail(P, &B, line, "parentheses are not allowed in the consequent");
        int vi = fz_engine_output_index(e, vn);
        if (vi < 0) {
            if (fz_engine_input_index(e, vn) >= 0)
                return rule_fail(P, &B, line, "'%s' is an input, not an output", vn);
            return rule_fail(P, &B, line, "unknown variable '%s'", vn);
        }
        if (i + 1 >= cons_end || strcmp(tok[i + 1], "is"))
            return rule_fail(P, &B, line, "expected 'is' after '%s'", vn);
        fz_prop pr = {vi, -1, 0, {0}};
        int j = i + 2;
        while (j < cons_end && hedge_index(tok[j]) >= 0) {
            if (pr.nhedge == FZ_MAXHEDGE)
                return rule_fail(P, &B, line, "more than %d hedges in one proposition", FZ_MAXHEDGE);
            pr.hedge[pr.nhedge++] = (unsigned char)hedge_index(tok[j]);
            j++;
        }
        if (j >= cons_end)
            return rule_fail(P, &B, line, "missing term after '%s is'", vn);
        pr.term = find_term(&e->out[vi], tok[j]);
        if (pr.term < 0)
            return rule_fail(P, &B, line, "unknown term '%s' of variable '%s'", tok[j], vn);
        if (grow((void **)&B.ru.cons, B.ru.ncons, sizeof pr)) {
            rule_clean(&B);
            return nomem(P);
        }
        B.ru.cons[B.ru.ncons++] = pr;
        i = j + 1;
        if (i >= cons_end)
            break;
        if (strcmp(tok[i], "and"))
            return rule_fail(P, &B, line, "unexpected '%s'", tok[i]);
        i++;
        if (i >= cons_end)
            return rule_fail(P, &B, line, "incomplete proposition after 'and'");
    }
    if (grow((void **)&bl->rules, bl->nrules, sizeof B.ru)) {
        rule_clean(&B);
        return nomem(P);
    }
    bl->rules[bl->nrules++] = B.ru;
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
            const char *why = name_check(val);
            if (*why)
                return perr(P, P->line, "%s name '%s' %s", key, val, why);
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
                    if (parse_num(tok[1], &r) || r != floor(r) || r < 1)
                        return perr(P, P->line, "defuzzifier: resolution must be an integer >= 1, got '%s'",
                                    tok[1]);
                    if (r > FZ_MAX_RESOLUTION)
                        return perr(P, P->line,
                                    "defuzzifier: Centroid %s is above the largest resolution, 1000000: each "
                                    "inference evaluates the output's terms at N points (at 10^6 the thesis "
                                    "controller takes 70 ms an inference, 7 control periods); rtg's exact "
                                    "centroid (the default) needs no N",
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
    e->source = fz_strdup(P.name);
    char *copy = fz_strdup(text);
    if (!copy || !e->source) {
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
    rtg_input_note(path); /* an FLL read is an input: no output may overwrite it */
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
        fprintf(f, "  term: %s %s", t->name, fz_kind_name[t->kind]);
        for (int q = 0; q < t->np; q++) {
            fputc(' ', f);
            put_num(f, t->p[q]);
        }
        for (int q = 0; t->kind == FZ_DISCRETE && q < 2 * t->nxy; q++) {
            fputc(' ', f);
            put_num(f, t->xy[q]);
        }
        if (t->has_height || t->height != 1.0) {
            fputc(' ', f);
            put_num(f, t->height);
        }
        fputc('\n', f);
    }
}

/* antecedent node k in infix, parenthesised where fuzzylite's precedence
 * (and over or, left to right) would group it otherwise */
static void write_node(FILE *f, const fz_engine *e, const fz_rule *ru, int k, int parent_prec, int right)
{
    const fz_node *nd = &ru->ante[k];
    if (nd->kind == FZ_N_PROP) {
        const fz_prop *pr = &nd->prop;
        fprintf(f, " %s is", e->in[pr->var].name);
        for (int h = 0; h < pr->nhedge; h++)
            fprintf(f, " %s", fz_hedge_name[pr->hedge[h]]);
        if (pr->term >= 0)
            fprintf(f, " %s", e->in[pr->var].terms[pr->term].name);
        return;
    }
    int prec = nd->kind == FZ_N_AND ? 60 : 50;
    int paren = prec < parent_prec || (prec == parent_prec && right);
    if (paren)
        fputs(" (", f);
    write_node(f, e, ru, nd->left, prec, 0);
    fputs(nd->kind == FZ_N_AND ? " and" : " or", f);
    write_node(f, e, ru, k - 1, prec, 1);
    if (paren)
        fputs(" )", f);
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
            write_node(f, e, ru, ru->nante - 1, 0, 0);
            fputs(" then", f);
            for (int c = 0; c < ru->ncons; c++) {
                const fz_prop *pr = &ru->cons[c];
                fprintf(f, "%s %s is", c ? " and" : "", e->out[pr->var].name);
                for (int h = 0; h < pr->nhedge; h++)
                    fprintf(f, " %s", fz_hedge_name[pr->hedge[h]]);
                fprintf(f, " %s", e->out[pr->var].terms[pr->term].name);
            }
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
    if (c) {
        /* the original's name and lines, for messages about the copy */
        c->centroid = e->centroid;
        char *src = fz_strdup(e->source ? e->source : "");
        if (!src) {
            fz_engine_free(c);
            return NULL;
        }
        rtg_free(c->source);
        c->source = src;
        for (int side = 0; side < 2; side++) {
            int nv = side ? e->nout : e->nin;
            fz_var *from = side ? e->out : e->in, *to = side ? c->out : c->in;
            for (int i = 0; i < nv; i++) {
                to[i].line = from[i].line;
                for (int k = 0; k < from[i].nterms; k++)
                    to[i].terms[k].line = from[i].terms[k].line;
            }
        }
    }
    return c;
}
