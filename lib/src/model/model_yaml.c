/*
 * The model file (docs/model-file.md): load with libyaml's document API, save with fprintf.
 *
 * Loading parses the whole document into a tree, then walks it with a small schema per
 * mapping (allowed keys, which are required), so key order does not matter and unknown,
 * duplicate and missing keys are all caught in one place (yaml_reader.c). Values go into a
 * local model that is finalized before it is copied out: the caller's model is never
 * half-written.
 */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>
#include "model/model_internal.h"
#include "io/yaml_reader.h"

#define FORMAT_ID "irb140-model/1"
#define PAYLOAD_FORMAT_ID "irb140-payload/1"
/* The same constant as model.c, so that a file in degrees gives the reference bit for bit. */
#define DEG (IRB140_PI / 180.0)

/* Where each key was seen, so that validation errors (which only know the key) get a line.
 * A full 6-link file has about 175 keys. */
#define MAX_MARKS 256

typedef struct ctx {
    irb140_yaml_reader r; /* says what it found in type errors, records the keys in marks */
    double angle;         /* factor from the file's angle unit to rad */
    irb140_yaml_mark marks[MAX_MARKS];
} ctx;

/* Optional number: leaves *out (the default) alone when the key is absent. */
static int get_opt_number(ctx *c, const yaml_node_t *n, const char *path, const char *name,
                          double scale, double *out)
{
    char key[128];
    irb140_yaml_join(&c->r, key, sizeof key, path, name);
    return n ? irb140_yaml_number(&c->r, n, key, scale, out) : IRB140_OK;
}

/* mass, com, inertia (all required) into `b`; v[] are their value nodes. */
static int get_body(ctx *c, yaml_node_t *const v[3], const char *path, irb140_inertial *b)
{
    static const char *const inames[6] = {"xx", "yy", "zz", "yz", "xz", "xy"}; /* storage order */
    char key[128];
    yaml_node_t *iv[6];
    irb140_yaml_join(&c->r, key, sizeof key, path, "mass");
    if (irb140_yaml_number(&c->r, v[0], key, 1.0, &b->mass)) return IRB140_E_PARSE;
    irb140_yaml_join(&c->r, key, sizeof key, path, "com");
    if (irb140_yaml_vector(&c->r, v[1], key, 3, 1.0, b->com)) return IRB140_E_PARSE;
    irb140_yaml_join(&c->r, key, sizeof key, path, "inertia");
    if (irb140_yaml_fields(&c->r, v[2], key, inames, 6, 0x3fu, iv)) return IRB140_E_PARSE;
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

    irb140_yaml_key(path, sizeof path, "links[%d]", index);
    irb140_yaml_record(&c->r, path, node);
    if (irb140_yaml_fields(&c->r, node, path, names, NKEYS, 0x1fu, v)) return IRB140_E_PARSE;

    irb140_yaml_join(&c->r, key, sizeof key, path, "dh");
    if (irb140_yaml_fields(&c->r, v[DH], key, dh_names, 4, 0xeu, sub)) return IRB140_E_PARSE;
    if (get_opt_number(c, sub[0], key, "theta_offset", c->angle, &l->theta_offset) ||
        get_opt_number(c, sub[1], key, "d", 1.0, &l->d) ||
        get_opt_number(c, sub[2], key, "a", 1.0, &l->a) ||
        get_opt_number(c, sub[3], key, "alpha", c->angle, &l->alpha))
        return IRB140_E_PARSE;

    if (get_body(c, &v[MASS], path, &l->body)) return IRB140_E_PARSE;

    irb140_yaml_join(&c->r, key, sizeof key, path, "limits");
    if (irb140_yaml_fields(&c->r, v[LIMITS], key, lim_names, 6, 0x3fu, sub)) return IRB140_E_PARSE;
    double *const lim[6] = {&l->q_min,   &l->q_max,   &l->qd_max,
                            &l->qdd_max, &l->tau_max, &l->slew_max};
    for (int i = 0; i < 6; ++i)
        if (get_opt_number(c, sub[i], key, lim_names[i], i < 4 ? c->angle : 1.0, lim[i]))
            return IRB140_E_PARSE;

    if (v[DRIVE]) {
        irb140_yaml_join(&c->r, key, sizeof key, path, "drive");
        if (irb140_yaml_fields(&c->r, v[DRIVE], key, drv_names, 3, 0u, sub)) return IRB140_E_PARSE;
        if (get_opt_number(c, sub[0], key, "armature", 1.0, &l->armature) ||
            get_opt_number(c, sub[1], key, "viscous", 1.0, &l->viscous) ||
            get_opt_number(c, sub[2], key, "coulomb", 1.0, &l->coulomb))
            return IRB140_E_PARSE;
    }
    return IRB140_OK;
}

/* format (required), name and angle_unit; the angle unit is read before the links, whatever
 * the key order in the file. */
static int get_header(ctx *c, yaml_node_t *f, yaml_node_t *name, yaml_node_t *unit, irb140_model *m)
{
    irb140_yaml_reader *r = &c->r;
    char got[64];
    if (f->type != YAML_SCALAR_NODE || strcmp((const char *)f->data.scalar.value, FORMAT_ID) != 0)
        return irb140_yaml_fail(r, IRB140_E_PARSE, f, "format",
                                "unsupported format %s, expected '" FORMAT_ID "'",
                                irb140_yaml_describe(f, got, sizeof got));

    if (name && !irb140_yaml_is_null(name)) {
        const yaml_node_t *n = name;
        if (n->type != YAML_SCALAR_NODE)
            return irb140_yaml_fail(r, IRB140_E_PARSE, n, "name", "expected a string, got %s",
                                    irb140_yaml_describe(n, got, sizeof got));
        /* strlen() catches a "\0" escape, which would silently cut the name short */
        if (n->data.scalar.length >= sizeof m->name ||
            strlen((const char *)n->data.scalar.value) != n->data.scalar.length)
            return irb140_yaml_fail(r, IRB140_E_PARSE, n, "name",
                                    "name must be at most %d characters, without NUL",
                                    (int)sizeof m->name - 1);
        memcpy(m->name, n->data.scalar.value, n->data.scalar.length);
    }

    c->angle = DEG;
    if (unit) {
        const yaml_node_t *u = unit;
        const char *s = u->type == YAML_SCALAR_NODE ? (const char *)u->data.scalar.value : "";
        if (!strcmp(s, "rad"))
            c->angle = 1.0;
        else if (strcmp(s, "deg") != 0)
            return irb140_yaml_fail(r, IRB140_E_PARSE, u, "angle_unit",
                                    "expected 'deg' or 'rad', got %s",
                                    irb140_yaml_describe(u, got, sizeof got));
    }
    return IRB140_OK;
}

/* links: a sequence of 1 to IRB140_MAX_DOF links. */
static int get_links(ctx *c, yaml_node_t *ls, irb140_model *m)
{
    irb140_yaml_reader *r = &c->r;
    char got[64];
    if (ls->type != YAML_SEQUENCE_NODE)
        return irb140_yaml_fail(r, IRB140_E_PARSE, ls, "links",
                                "expected a sequence of links, got %s",
                                irb140_yaml_describe(ls, got, sizeof got));
    const int count = irb140_yaml_count(ls);
    if (count < 1 || count > IRB140_MAX_DOF) {
        /* A model error, not a syntax one: worded and placed (at the key) as validate()'s. */
        irb140_yaml_fail(r, IRB140_E_MODEL, ls, "links", "%d links given, a model has 1 to %d",
                         count, IRB140_MAX_DOF);
        irb140_yaml_locate(r, r->err);
        return IRB140_E_MODEL;
    }
    m->dof = count;
    for (int i = 0; i < m->dof; ++i)
        if (get_link(c, irb140_yaml_item(r, ls, i), i, &m->link[i])) return IRB140_E_PARSE;
    return IRB140_OK;
}

static int get_model(ctx *c, yaml_node_t *root, irb140_model *m)
{
    enum { FORMAT, NAME, ANGLE_UNIT, GRAVITY, TOOL_LENGTH, PAYLOAD, LINKS, NKEYS };
    static const char *const names[NKEYS] = {"format",      "name",    "angle_unit", "gravity",
                                             "tool_length", "payload", "links"};
    static const char *const body_names[3] = {"mass", "com", "inertia"};
    irb140_yaml_reader *r = &c->r;
    yaml_node_t *v[NKEYS], *bv[3];

    const unsigned required = 1u << FORMAT | 1u << GRAVITY | 1u << LINKS;
    if (irb140_yaml_fields(r, root, "", names, NKEYS, required, v)) return IRB140_E_PARSE;
    const int rc = get_header(c, v[FORMAT], v[NAME], v[ANGLE_UNIT], m);
    if (rc) return rc;
    if (irb140_yaml_vector(r, v[GRAVITY], "gravity", 3, 1.0, m->gravity) ||
        get_opt_number(c, v[TOOL_LENGTH], "", "tool_length", 1.0, &m->tool_length))
        return IRB140_E_PARSE;
    if (v[PAYLOAD]) {
        if (irb140_yaml_fields(r, v[PAYLOAD], "payload", body_names, 3, 0x7u, bv) ||
            get_body(c, bv, "payload", &m->payload))
            return IRB140_E_PARSE;
    }
    return get_links(c, v[LINKS], m);
}

/* The parser's error, with its context and the line of a bad encoding. */
static int syntax_error(const yaml_parser_t *p, const char *text, irb140_error *err)
{
    return irb140_yaml_syntax_error(p, text, 1, "YAML syntax error: ", "invalid YAML", err);
}

/* Load the one YAML document of the text into doc (the caller deletes it on success); an
 * empty text, a syntax error or a second document is an error, with doc already deleted. */
static int load_one_document(yaml_parser_t *parser, const char *text, ctx *c,
                             yaml_document_t *doc, yaml_node_t **root, irb140_error *err)
{
    if (!yaml_parser_load(parser, doc)) return syntax_error(parser, text, err);
    c->r.doc = doc;
    int rc = IRB140_OK;
    yaml_document_t extra;
    *root = yaml_document_get_root_node(doc);
    if (!*root) {
        irb140_internal_set_error(err, IRB140_E_PARSE, "", "the file is empty");
        rc = IRB140_E_PARSE;
    } else if (!yaml_parser_load(parser, &extra)) {
        /* A second document would be ignored silently: refuse it (and syntax errors in it). */
        rc = syntax_error(parser, text, err);
    } else {
        yaml_node_t *second = yaml_document_get_root_node(&extra);
        if (second) {
            irb140_yaml_fail(&c->r, IRB140_E_PARSE, second, "",
                             "the file holds more than one YAML document");
            rc = IRB140_E_PARSE;
        }
        yaml_document_delete(&extra);
    }
    if (rc) yaml_document_delete(doc);
    return rc;
}

/* What a document becomes (a model, a payload), copied to out only when valid. */
typedef int (*document_reader)(ctx *c, yaml_node_t *root, void *out, irb140_error *err);

/* The model of the document, finalized; copied to out only when valid. */
static int model_of_document(ctx *c, yaml_node_t *root, void *out, irb140_error *err)
{
    irb140_model m;
    memset(&m, 0, sizeof m); /* also the defaults: every optional key is 0 */
    int rc = get_model(c, root, &m);
    if (rc == IRB140_OK) {
        rc = irb140_model_finalize(&m, err);
        if (rc != IRB140_OK) {
            irb140_yaml_locate(&c->r, err);
        } else {
            memcpy(out, &m, sizeof m);
            memset(err, 0, sizeof *err);
        }
    }
    return rc;
}

/* The payload of a payload file (docs/model-file.md), validated; copied to out only when valid. */
static int payload_of_document(ctx *c, yaml_node_t *root, void *out, irb140_error *err)
{
    static const char *const names[4] = {"format", "mass", "com", "inertia"};
    yaml_node_t *v[4];
    char got[64];
    irb140_inertial p;
    memset(&p, 0, sizeof p);
    if (irb140_yaml_fields(&c->r, root, "", names, 4, 0xfu, v)) return IRB140_E_PARSE;
    if (v[0]->type != YAML_SCALAR_NODE ||
        strcmp((const char *)v[0]->data.scalar.value, PAYLOAD_FORMAT_ID) != 0)
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[0], "format",
                                "unsupported format %s, expected '" PAYLOAD_FORMAT_ID "'",
                                irb140_yaml_describe(v[0], got, sizeof got));
    if (get_body(c, v + 1, "", &p)) return IRB140_E_PARSE;
    const int rc = irb140_payload_validate(&p, err);
    if (rc != IRB140_OK) {
        irb140_yaml_locate(&c->r, err);
        return rc;
    }
    memcpy(out, &p, sizeof p);
    memset(err, 0, sizeof *err);
    return IRB140_OK;
}

/* Parse `text` as one YAML document and let `read` turn it into *out. */
static int load_text(const char *text, unsigned long length, const char *name,
                     document_reader read, void *out, irb140_error *err)
{
    irb140_error scratch;
    if (!err) err = &scratch;
    memset(err, 0, sizeof *err);
    snprintf(err->file, sizeof err->file, "%s", name ? name : "");
    if (!text || !out) {
        irb140_internal_set_error(err, IRB140_E_INVAL, "", "no %s given",
                                  text ? "output" : "text");
        return IRB140_E_INVAL;
    }

    ctx *c = calloc(1, sizeof *c); /* the key marks are ~18 kB: keep them off the stack */
    if (!c) {
        irb140_internal_set_error(err, IRB140_E_NOMEM, "", "out of memory");
        return IRB140_E_NOMEM;
    }
    c->r.err = err;
    c->r.flags = IRB140_YAML_DESCRIBE | IRB140_YAML_NAN_NAMES;
    c->r.name_max = -1;
    c->r.marks = c->marks;
    c->r.max_marks = MAX_MARKS;

    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) {
        irb140_internal_set_error(err, IRB140_E_NOMEM, "", "out of memory");
        free(c);
        return IRB140_E_NOMEM;
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, (size_t)length);
    yaml_document_t doc;
    yaml_node_t *root = 0;
    int rc = load_one_document(&parser, text, c, &doc, &root, err);
    if (rc == IRB140_OK) {
        rc = read(c, root, out, err);
        yaml_document_delete(&doc);
    }
    yaml_parser_delete(&parser);
    free(c);
    return rc;
}

int irb140_model_load_string(const char *text, unsigned long length, const char *name,
                             irb140_model *out, irb140_error *err)
{
    return load_text(text, length, name, model_of_document, out, err);
}

int irb140_payload_load_string(const char *text, unsigned long length, const char *name,
                               irb140_inertial *out, irb140_error *err)
{
    return load_text(text, length, name, payload_of_document, out, err);
}

/* Read the whole file, then load_text() it: a read error (e.g. a directory) is then an I/O
 * error, not a YAML one. */
static int load_path(const char *path, document_reader read, void *out, irb140_error *err)
{
    irb140_error scratch;
    if (!err) err = &scratch;
    memset(err, 0, sizeof *err);
    if (!path || !out) {
        irb140_internal_set_error(err, IRB140_E_INVAL, "", "no %s given",
                                  path ? "output" : "path");
        return IRB140_E_INVAL;
    }
    snprintf(err->file, sizeof err->file, "%s", path);

    char *buf;
    size_t len;
    int e;
    switch (irb140_yaml_read_file(path, 0, &buf, &len, &e)) {
    case IRB140_YAML_OPEN_FAILED:
        irb140_internal_set_error(err, IRB140_E_IO, "", "cannot open: %s", strerror(e));
        return IRB140_E_IO;
    case IRB140_YAML_READ_FAILED:
        irb140_internal_set_error(err, IRB140_E_IO, "", "cannot read: %s", strerror(e));
        return IRB140_E_IO;
    case IRB140_YAML_NO_MEMORY:
        irb140_internal_set_error(err, IRB140_E_NOMEM, "", "out of memory");
        return IRB140_E_NOMEM;
    }
    const int rc = load_text(buf, (unsigned long)len, path, read, out, err);
    free(buf);
    return rc;
}

int irb140_model_load(const char *path, irb140_model *out, irb140_error *err)
{
    return load_path(path, model_of_document, out, err);
}

int irb140_payload_load(const char *path, irb140_inertial *out, irb140_error *err)
{
    return load_path(path, payload_of_document, out, err);
}

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

/* Output with the first failure remembered, so that every write is checked in one place. */
typedef struct writer {
    FILE *f;
    int errno_;
} writer;

static void put(writer *w, const char *fmt, ...) PRINTF_LIKE(2, 3);
static int finish(writer *w, irb140_error *err);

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
    return finish(&w, err);
}

/* Close the writer; the first error of any write, flush or close as IRB140_E_IO in err. */
static int finish(writer *w, irb140_error *err)
{
    /* Buffered data reach the disk only now: a full disk shows up in fflush/fclose. */
    if (!w->errno_ && fflush(w->f) != 0) w->errno_ = errno;
    if (fclose(w->f) != 0 && !w->errno_) w->errno_ = errno;
    if (w->errno_) {
        irb140_internal_set_error(err, IRB140_E_IO, "", "cannot write: %s", strerror(w->errno_));
        return IRB140_E_IO;
    }
    return IRB140_OK;
}

int irb140_payload_save(const irb140_inertial *p, const char *comment, const char *path,
                        irb140_error *err)
{
    irb140_error scratch;
    if (!err) err = &scratch;
    memset(err, 0, sizeof *err);
    if (!p || !path) {
        irb140_internal_set_error(err, IRB140_E_INVAL, "", "no path or no payload");
        return IRB140_E_INVAL;
    }
    snprintf(err->file, sizeof err->file, "%s", path);
    writer w = {fopen(path, "w"), 0};
    if (!w.f) {
        irb140_internal_set_error(err, IRB140_E_IO, "", "cannot open for writing: %s",
                                  strerror(errno));
        return IRB140_E_IO;
    }
    for (const char *l = comment; l && *l;) {
        const char *e = strchr(l, '\n');
        const int n = e ? (int)(e - l) : (int)strlen(l);
        put(&w, "# %.*s\n", n, l);
        l += n + (e ? 1 : 0);
    }
    put(&w, "# Payload on the flange, SI units; COM in the flange frame, inertia about the COM "
            "(format: docs/model-file.md).\n");
    put(&w, "format: " PAYLOAD_FORMAT_ID "\n");
    put_body(&w, p, "");
    return finish(&w, err);
}
