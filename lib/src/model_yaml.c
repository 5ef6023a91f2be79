/*
 * The model file (docs/model-file.md): load with libyaml's document API, save with fprintf.
 *
 * Loading parses the whole document into a tree, then walks it with a small schema per
 * mapping (allowed keys, which are required), so key order does not matter and unknown,
 * duplicate and missing keys are all caught in one place. Values go into a local model that
 * is finalized before it is copied out: the caller's model is never half-written.
 */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <yaml.h>
#include "internal.h"

#define FORMAT_ID "irb140-model/1"
/* The same constant as model.c, so that a file in degrees gives the reference bit for bit. */
#define DEG (IRB140_PI / 180.0)

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

/* Where each key was seen, so that validation errors (which only know the key) get a line.
 * A full 6-link file has about 175 keys. */
#define MAX_MARKS 256
typedef struct key_mark {
    char key[64];
    int line, column;
} key_mark;

typedef struct ctx {
    yaml_document_t *doc;
    irb140_error *err;
    double angle; /* factor from the file's angle unit to rad */
    int nmarks;
    key_mark marks[MAX_MARKS];
} ctx;

/* Key paths are short by construction; only a long unknown key can be cut, harmlessly.
 * (vsnprintf, unlike a direct snprintf, does not draw GCC's -Wformat-truncation.) */
static void fmt_key(char *buf, size_t size, const char *fmt, ...) PRINTF_LIKE(3, 4);

static void fmt_key(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, size, fmt, ap);
    va_end(ap);
}

static int fail(ctx *c, int code, const yaml_node_t *at, const char *key, const char *fmt, ...)
    PRINTF_LIKE(5, 6);

static int fail(ctx *c, int code, const yaml_node_t *at, const char *key, const char *fmt, ...)
{
    irb140_error *e = c->err;
    char msg[sizeof e->message];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    irb140_internal_set_error(e, code, key, "%s", msg);
    e->line = at ? (int)at->start_mark.line + 1 : 0;
    e->column = at ? (int)at->start_mark.column + 1 : 0;
    return code;
}

static void record(ctx *c, const char *key, const yaml_node_t *at)
{
    if (c->nmarks >= MAX_MARKS) return; /* cannot happen for a file with <= 6 links */
    key_mark *k = &c->marks[c->nmarks++];
    fmt_key(k->key, sizeof k->key, "%s", key);
    k->line = (int)at->start_mark.line + 1;
    k->column = (int)at->start_mark.column + 1;
}

/* Line of `key`, or of its longest recorded prefix ending at a path boundary: a defaulted
 * key such as links[1].drive.armature points at links[1]. */
static void locate(const ctx *c, irb140_error *e)
{
    size_t best = 0;
    for (int i = 0; i < c->nmarks; ++i) {
        const char *k = c->marks[i].key;
        const size_t n = strlen(k);
        if (n > best && strncmp(k, e->key, n) == 0 &&
            (e->key[n] == '\0' || e->key[n] == '.' || e->key[n] == '[')) {
            best = n;
            e->line = c->marks[i].line;
            e->column = c->marks[i].column;
        }
    }
}

static void join(char *buf, size_t size, const char *path, const char *key)
{
    fmt_key(buf, size, "%s%s%s", path, path[0] ? "." : "", key);
}

static int is_null(const yaml_node_t *n)
{
    if (n->type != YAML_SCALAR_NODE || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) return 0;
    const char *v = (const char *)n->data.scalar.value;
    return !strcmp(v, "") || !strcmp(v, "~") || !strcmp(v, "null") || !strcmp(v, "Null") ||
           !strcmp(v, "NULL");
}

/* "a sequence", "a mapping", "null" or the quoted scalar, for "expected X, got Y". */
static const char *describe(const yaml_node_t *n, char *buf, size_t size)
{
    if (n->type == YAML_SEQUENCE_NODE) return "a sequence";
    if (n->type == YAML_MAPPING_NODE) return "a mapping";
    if (is_null(n)) return "null";
    snprintf(buf, size, "'%.40s%s'", (const char *)n->data.scalar.value,
             n->data.scalar.length > 40 ? "..." : "");
    return buf;
}

/*
 * Check the keys of mapping `map` (at `path`) against `names`: every key must be a known
 * name, at most once; the names whose bit is set in `required` must be present.
 * val[i] receives the value of names[i] or NULL; each key found is recorded.
 */
static int get_fields(ctx *c, yaml_node_t *map, const char *path, const char *const *names,
                      int n, unsigned required, yaml_node_t **val)
{
    char key[128], got[64];
    if (map->type != YAML_MAPPING_NODE)
        return fail(c, IRB140_E_PARSE, map, path, "expected a mapping, got %s",
                    describe(map, got, sizeof got));
    for (int i = 0; i < n; ++i) val[i] = NULL;
    const yaml_node_pair_t *p = map->data.mapping.pairs.start;
    for (; p < map->data.mapping.pairs.top; ++p) {
        yaml_node_t *k = yaml_document_get_node(c->doc, p->key);
        if (k->type != YAML_SCALAR_NODE)
            return fail(c, IRB140_E_PARSE, k, path, "expected a key name, got %s",
                        describe(k, got, sizeof got));
        const char *name = (const char *)k->data.scalar.value;
        int i = 0;
        while (i < n && strcmp(name, names[i]) != 0) ++i;
        join(key, sizeof key, path, name);
        if (i == n)
            return fail(c, IRB140_E_PARSE, k, key, "unknown key '%.40s'", name);
        if (val[i])
            return fail(c, IRB140_E_PARSE, k, key, "duplicate key '%s'", name);
        val[i] = yaml_document_get_node(c->doc, p->value);
        record(c, key, k);
    }
    for (int i = 0; i < n; ++i)
        if ((required >> i & 1u) && !val[i]) {
            join(key, sizeof key, path, names[i]);
            return fail(c, IRB140_E_PARSE, map, key, "missing required key '%s'", names[i]);
        }
    return IRB140_OK;
}

/* A plain scalar that strtod() reads completely, times `scale`. */
static int get_number(ctx *c, const yaml_node_t *n, const char *key, double scale, double *out)
{
    char got[64];
    if (n->type != YAML_SCALAR_NODE || is_null(n))
        return fail(c, IRB140_E_PARSE, n, key, "expected a number, got %s",
                    describe(n, got, sizeof got));
    const char *s = (const char *)n->data.scalar.value;
    if (n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return fail(c, IRB140_E_PARSE, n, key, "expected a number, got the quoted string %s",
                    describe(n, got, sizeof got));
    /* YAML's .inf/.nan are not strtod's; catch them (and strtod's own inf/nan) by name. */
    const char *w = s + (*s == '+' || *s == '-');
    w += (*w == '.');
    if (!strcasecmp(w, "nan") || !strcasecmp(w, "inf") || !strcasecmp(w, "infinity"))
        return fail(c, IRB140_E_PARSE, n, key, "value %.40s is not a finite number", s);
    char *end;
    const double v = strtod(s, &end);
    /* ERANGE alone is not an error: subnormals must load back bit for bit. */
    if (end == s || (size_t)(end - s) != n->data.scalar.length)
        return fail(c, IRB140_E_PARSE, n, key, "expected a number, got %s",
                    describe(n, got, sizeof got));
    if (!isfinite(v))
        return fail(c, IRB140_E_PARSE, n, key, "value %.40s is not a finite number", s);
    *out = v * scale;
    return IRB140_OK;
}

/* Optional number: leaves *out (the default) alone when the key is absent. */
static int get_opt_number(ctx *c, const yaml_node_t *n, const char *path, const char *name,
                          double scale, double *out)
{
    char key[128];
    join(key, sizeof key, path, name);
    return n ? get_number(c, n, key, scale, out) : IRB140_OK;
}

static int get_vec3(ctx *c, const yaml_node_t *n, const char *key, double out[3])
{
    char got[64], elem[140];
    if (n->type != YAML_SEQUENCE_NODE)
        return fail(c, IRB140_E_PARSE, n, key, "expected a sequence of 3 numbers, got %s",
                    describe(n, got, sizeof got));
    const long count = (long)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (count != 3)
        return fail(c, IRB140_E_PARSE, n, key,
                    "expected a sequence of 3 numbers, got a sequence of %ld", count);
    for (int i = 0; i < 3; ++i) {
        fmt_key(elem, sizeof elem, "%s[%d]", key, i);
        const yaml_node_t *e = yaml_document_get_node(c->doc, n->data.sequence.items.start[i]);
        if (get_number(c, e, elem, 1.0, &out[i])) return IRB140_E_PARSE;
    }
    return IRB140_OK;
}

/* mass, com, inertia (all required) into `b`; v[] are their value nodes. */
static int get_body(ctx *c, yaml_node_t *const v[3], const char *path, irb140_inertial *b)
{
    static const char *const inames[6] = {"xx", "yy", "zz", "yz", "xz", "xy"}; /* storage order */
    char key[128];
    yaml_node_t *iv[6];
    join(key, sizeof key, path, "mass");
    if (get_number(c, v[0], key, 1.0, &b->mass)) return IRB140_E_PARSE;
    join(key, sizeof key, path, "com");
    if (get_vec3(c, v[1], key, b->com)) return IRB140_E_PARSE;
    join(key, sizeof key, path, "inertia");
    if (get_fields(c, v[2], key, inames, 6, 0x3fu, iv)) return IRB140_E_PARSE;
    for (int i = 0; i < 6; ++i)
        if (get_opt_number(c, iv[i], key, inames[i], 1.0, &b->inertia[i])) return IRB140_E_PARSE;
    return IRB140_OK;
}

static int get_link(ctx *c, yaml_node_t *node, int index, irb140_link *l)
{
    enum { DH, MASS, COM, INERTIA, LIMITS, DRIVE, NKEYS };
    static const char *const names[NKEYS] = {"dh", "mass", "com", "inertia", "limits", "drive"};
    static const char *const dh_names[4] = {"theta_offset", "d", "a", "alpha"};
    static const char *const lim_names[6] = {"q_min", "q_max", "qd_max",
                                             "qdd_max", "tau_max", "slew_max"};
    static const char *const drv_names[3] = {"armature", "viscous", "coulomb"};
    char path[64], key[128];
    yaml_node_t *v[NKEYS], *sub[6];

    fmt_key(path, sizeof path, "links[%d]", index);
    record(c, path, node);
    if (get_fields(c, node, path, names, NKEYS, 0x1fu, v)) return IRB140_E_PARSE;

    join(key, sizeof key, path, "dh");
    if (get_fields(c, v[DH], key, dh_names, 4, 0xeu, sub)) return IRB140_E_PARSE;
    if (get_opt_number(c, sub[0], key, "theta_offset", c->angle, &l->theta_offset) ||
        get_opt_number(c, sub[1], key, "d", 1.0, &l->d) ||
        get_opt_number(c, sub[2], key, "a", 1.0, &l->a) ||
        get_opt_number(c, sub[3], key, "alpha", c->angle, &l->alpha))
        return IRB140_E_PARSE;

    if (get_body(c, &v[MASS], path, &l->body)) return IRB140_E_PARSE;

    join(key, sizeof key, path, "limits");
    if (get_fields(c, v[LIMITS], key, lim_names, 6, 0x3fu, sub)) return IRB140_E_PARSE;
    double *const lim[6] = {&l->q_min,   &l->q_max,   &l->qd_max,
                            &l->qdd_max, &l->tau_max, &l->slew_max};
    for (int i = 0; i < 6; ++i)
        if (get_opt_number(c, sub[i], key, lim_names[i], i < 4 ? c->angle : 1.0, lim[i]))
            return IRB140_E_PARSE;

    if (v[DRIVE]) {
        join(key, sizeof key, path, "drive");
        if (get_fields(c, v[DRIVE], key, drv_names, 3, 0u, sub)) return IRB140_E_PARSE;
        if (get_opt_number(c, sub[0], key, "armature", 1.0, &l->armature) ||
            get_opt_number(c, sub[1], key, "viscous", 1.0, &l->viscous) ||
            get_opt_number(c, sub[2], key, "coulomb", 1.0, &l->coulomb))
            return IRB140_E_PARSE;
    }
    return IRB140_OK;
}

static int get_model(ctx *c, yaml_node_t *root, irb140_model *m)
{
    enum { FORMAT, NAME, ANGLE_UNIT, GRAVITY, TOOL_LENGTH, PAYLOAD, LINKS, NKEYS };
    static const char *const names[NKEYS] = {"format",      "name",    "angle_unit", "gravity",
                                             "tool_length", "payload", "links"};
    static const char *const body_names[3] = {"mass", "com", "inertia"};
    yaml_node_t *v[NKEYS], *bv[3];
    char got[64];

    if (get_fields(c, root, "", names, NKEYS, 1u << FORMAT | 1u << GRAVITY | 1u << LINKS, v))
        return IRB140_E_PARSE;

    const yaml_node_t *f = v[FORMAT];
    if (f->type != YAML_SCALAR_NODE || strcmp((const char *)f->data.scalar.value, FORMAT_ID) != 0)
        return fail(c, IRB140_E_PARSE, f, "format",
                    "unsupported format %s, expected '" FORMAT_ID "'", describe(f, got, sizeof got));

    if (v[NAME] && !is_null(v[NAME])) {
        const yaml_node_t *n = v[NAME];
        if (n->type != YAML_SCALAR_NODE)
            return fail(c, IRB140_E_PARSE, n, "name", "expected a string, got %s",
                        describe(n, got, sizeof got));
        /* strlen() catches a "\0" escape, which would silently cut the name short */
        if (n->data.scalar.length >= sizeof m->name ||
            strlen((const char *)n->data.scalar.value) != n->data.scalar.length)
            return fail(c, IRB140_E_PARSE, n, "name",
                        "name must be at most %d characters, without NUL", (int)sizeof m->name - 1);
        memcpy(m->name, n->data.scalar.value, n->data.scalar.length);
    }

    /* Read before the links, whatever the key order in the file. */
    c->angle = DEG;
    if (v[ANGLE_UNIT]) {
        const yaml_node_t *u = v[ANGLE_UNIT];
        const char *s = u->type == YAML_SCALAR_NODE ? (const char *)u->data.scalar.value : "";
        if (!strcmp(s, "rad"))
            c->angle = 1.0;
        else if (strcmp(s, "deg") != 0)
            return fail(c, IRB140_E_PARSE, u, "angle_unit", "expected 'deg' or 'rad', got %s",
                        describe(u, got, sizeof got));
    }

    if (get_vec3(c, v[GRAVITY], "gravity", m->gravity)) return IRB140_E_PARSE;
    if (get_opt_number(c, v[TOOL_LENGTH], "", "tool_length", 1.0, &m->tool_length))
        return IRB140_E_PARSE;
    if (v[PAYLOAD]) {
        if (get_fields(c, v[PAYLOAD], "payload", body_names, 3, 0x7u, bv) ||
            get_body(c, bv, "payload", &m->payload))
            return IRB140_E_PARSE;
    }

    yaml_node_t *ls = v[LINKS];
    if (ls->type != YAML_SEQUENCE_NODE)
        return fail(c, IRB140_E_PARSE, ls, "links", "expected a sequence of links, got %s",
                    describe(ls, got, sizeof got));
    const long count = (long)(ls->data.sequence.items.top - ls->data.sequence.items.start);
    if (count < 1 || count > IRB140_MAX_DOF) {
        /* A model error, not a syntax one: worded and placed (at the key) as validate()'s. */
        fail(c, IRB140_E_MODEL, ls, "links", "%ld links given, a model has 1 to %d", count,
             IRB140_MAX_DOF);
        locate(c, c->err);
        return IRB140_E_MODEL;
    }
    m->dof = (int)count;
    for (int i = 0; i < m->dof; ++i)
        if (get_link(c, yaml_document_get_node(c->doc, ls->data.sequence.items.start[i]), i,
                     &m->link[i]))
            return IRB140_E_PARSE;
    return IRB140_OK;
}

static void syntax_error(const yaml_parser_t *p, const char *text, irb140_error *err)
{
    if (p->error == YAML_MEMORY_ERROR) {
        irb140_internal_set_error(err, IRB140_E_NOMEM, "", "out of memory while parsing");
        return;
    }
    if (p->error == YAML_READER_ERROR) {
        /* Bad encoding: libyaml gives only a byte offset; turn it into line and column. */
        irb140_internal_set_error(err, IRB140_E_PARSE, "", "YAML syntax error: %s",
                                  p->problem ? p->problem : "unreadable input");
        err->line = err->column = 1;
        for (size_t i = 0; i < p->problem_offset; ++i, ++err->column)
            if (text[i] == '\n') { ++err->line; err->column = 0; }
        return;
    }
    if (p->context)
        irb140_internal_set_error(err, IRB140_E_PARSE, "",
                                  "YAML syntax error: %s (%s at line %d)",
                                  p->problem ? p->problem : "invalid YAML", p->context,
                                  (int)p->context_mark.line + 1);
    else
        irb140_internal_set_error(err, IRB140_E_PARSE, "", "YAML syntax error: %s",
                                  p->problem ? p->problem : "invalid YAML");
    err->line = (int)p->problem_mark.line + 1;
    err->column = (int)p->problem_mark.column + 1;
}

int irb140_model_load_string(const char *text, unsigned long length, const char *name,
                             irb140_model *out, irb140_error *err)
{
    irb140_error scratch;
    if (!err) err = &scratch;
    memset(err, 0, sizeof *err);
    snprintf(err->file, sizeof err->file, "%s", name ? name : "");
    if (!text || !out) {
        irb140_internal_set_error(err, IRB140_E_INVAL, "", "no %s given",
                                  text ? "output model" : "text");
        return IRB140_E_INVAL;
    }

    ctx *c = calloc(1, sizeof *c); /* the key marks are ~18 kB: keep them off the stack */
    if (!c) {
        irb140_internal_set_error(err, IRB140_E_NOMEM, "", "out of memory");
        return IRB140_E_NOMEM;
    }
    c->err = err;

    yaml_parser_t parser;
    yaml_document_t doc, extra;
    int rc = IRB140_E_PARSE;
    if (!yaml_parser_initialize(&parser)) {
        irb140_internal_set_error(err, IRB140_E_NOMEM, "", "out of memory");
        free(c);
        return IRB140_E_NOMEM;
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, (size_t)length);
    if (!yaml_parser_load(&parser, &doc)) {
        syntax_error(&parser, text, err);
        rc = err->code;
        goto done_parser;
    }
    c->doc = &doc;
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    if (!root) {
        irb140_internal_set_error(err, IRB140_E_PARSE, "", "the file is empty");
        goto done_doc;
    }
    /* A second document would be ignored silently: refuse it (and syntax errors in it). */
    if (!yaml_parser_load(&parser, &extra)) {
        syntax_error(&parser, text, err);
        rc = err->code;
        goto done_doc;
    }
    yaml_node_t *second = yaml_document_get_root_node(&extra);
    if (second) fail(c, IRB140_E_PARSE, second, "", "the file holds more than one YAML document");
    yaml_document_delete(&extra);
    if (second) goto done_doc;

    irb140_model m;
    memset(&m, 0, sizeof m); /* also the defaults: every optional key is 0 */
    rc = get_model(c, root, &m);
    if (rc == IRB140_OK) {
        rc = irb140_model_finalize(&m, err);
        if (rc != IRB140_OK) {
            locate(c, err);
        } else {
            memcpy(out, &m, sizeof m);
            memset(err, 0, sizeof *err);
        }
    }
done_doc:
    yaml_document_delete(&doc);
done_parser:
    yaml_parser_delete(&parser);
    free(c);
    return rc;
}

int irb140_model_load(const char *path, irb140_model *out, irb140_error *err)
{
    irb140_error scratch;
    if (!err) err = &scratch;
    memset(err, 0, sizeof *err);
    if (!path || !out) {
        irb140_internal_set_error(err, IRB140_E_INVAL, "", "no %s given",
                                  path ? "output model" : "path");
        return IRB140_E_INVAL;
    }
    snprintf(err->file, sizeof err->file, "%s", path);

    /* Read it all first: a read error (e.g. a directory) is then an I/O error, not a YAML one. */
    FILE *f = fopen(path, "rb");
    if (!f) {
        irb140_internal_set_error(err, IRB140_E_IO, "", "cannot open: %s", strerror(errno));
        return IRB140_E_IO;
    }
    size_t len = 0, cap = 4096;
    char *buf = malloc(cap);
    while (buf) {
        len += fread(buf + len, 1, cap - len, f);
        if (len < cap) break;
        char *bigger = realloc(buf, cap *= 2);
        if (!bigger) free(buf);
        buf = bigger;
    }
    const int read_errno = errno;
    const int failed = !buf ? IRB140_E_NOMEM : ferror(f) ? IRB140_E_IO : IRB140_OK;
    fclose(f); /* read-only: nothing to lose if this fails */
    if (failed) {
        free(buf);
        if (failed == IRB140_E_NOMEM)
            irb140_internal_set_error(err, IRB140_E_NOMEM, "", "out of memory");
        else
            irb140_internal_set_error(err, IRB140_E_IO, "", "cannot read: %s",
                                      strerror(read_errno));
        return failed;
    }
    const int rc = irb140_model_load_string(buf, (unsigned long)len, path, out, err);
    free(buf);
    return rc;
}

/* Output with the first failure remembered, so that every write is checked in one place. */
typedef struct writer {
    FILE *f;
    int errno_;
} writer;

static void put(writer *w, const char *fmt, ...) PRINTF_LIKE(2, 3);

static void put(writer *w, const char *fmt, ...)
{
    if (w->errno_) return;
    va_list ap;
    va_start(ap, fmt);
    errno = 0;
    if (vfprintf(w->f, fmt, ap) < 0) w->errno_ = errno ? errno : EIO;
    va_end(ap);
}

/* A double-quoted YAML string with the control characters escaped, so that any printable
 * name (':', '#', quotes, UTF-8) comes back byte for byte. */
static void put_string(writer *w, const char *s)
{
    put(w, "\"");
    for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
        if (*p == '"' || *p == '\\')
            put(w, "\\%c", *p);
        else if (*p < 0x20 || *p == 0x7f)
            put(w, "\\x%02x", *p);
        else
            put(w, "%c", *p);
    }
    put(w, "\"");
}

static void put_body(writer *w, const irb140_inertial *b, const char *indent)
{
    const double *I = b->inertia;
    put(w, "%smass: %.17g\n", indent, b->mass);
    put(w, "%scom: [%.17g, %.17g, %.17g]\n", indent, b->com[0], b->com[1], b->com[2]);
    put(w, "%sinertia: {xx: %.17g, yy: %.17g, zz: %.17g, yz: %.17g, xz: %.17g, xy: %.17g}\n",
        indent, I[0], I[1], I[2], I[3], I[4], I[5]);
}

int irb140_model_save(const irb140_model *m, const char *path, irb140_error *err)
{
    irb140_error scratch;
    if (!err) err = &scratch;
    memset(err, 0, sizeof *err);
    if (!m || !path || m->dof < 1 || m->dof > IRB140_MAX_DOF) {
        irb140_internal_set_error(err, IRB140_E_INVAL, "", "no path, no model or a bad dof");
        return IRB140_E_INVAL;
    }
    snprintf(err->file, sizeof err->file, "%s", path);
    writer w = {fopen(path, "w"), 0};
    if (!w.f) {
        irb140_internal_set_error(err, IRB140_E_IO, "", "cannot open for writing: %s",
                                  strerror(errno));
        return IRB140_E_IO;
    }

    /* %.17g: enough digits for strtod to give back the same double. */
    put(&w, "# Robot model, SI units, angles in rad (format: docs/model-file.md).\n");
    put(&w, "format: " FORMAT_ID "\nname: ");
    put_string(&w, m->name);
    put(&w, "\nangle_unit: rad\n");
    put(&w, "gravity: [%.17g, %.17g, %.17g]\n", m->gravity[0], m->gravity[1], m->gravity[2]);
    put(&w, "tool_length: %.17g\n", m->tool_length);
    put(&w, "payload:\n");
    put_body(&w, &m->payload, "  ");
    put(&w, "links:\n");
    for (int i = 0; i < m->dof; ++i) {
        const irb140_link *l = &m->link[i];
        put(&w, "  - dh: {theta_offset: %.17g, d: %.17g, a: %.17g, alpha: %.17g}\n",
            l->theta_offset, l->d, l->a, l->alpha);
        put_body(&w, &l->body, "    ");
        put(&w, "    limits: {q_min: %.17g, q_max: %.17g, qd_max: %.17g, qdd_max: %.17g, "
                "tau_max: %.17g, slew_max: %.17g}\n",
            l->q_min, l->q_max, l->qd_max, l->qdd_max, l->tau_max, l->slew_max);
        put(&w, "    drive: {armature: %.17g, viscous: %.17g, coulomb: %.17g}\n", l->armature,
            l->viscous, l->coulomb);
    }
    /* Buffered data reach the disk only now: a full disk shows up in fflush/fclose. */
    if (!w.errno_ && fflush(w.f) != 0) w.errno_ = errno;
    if (fclose(w.f) != 0 && !w.errno_) w.errno_ = errno;
    if (w.errno_) {
        irb140_internal_set_error(err, IRB140_E_IO, "", "cannot write: %s", strerror(w.errno_));
        return IRB140_E_IO;
    }
    return IRB140_OK;
}
