/*
 * The drive file (docs/plant.md, "Drive file"): libyaml document API, a small schema per
 * mapping (unknown, duplicate and missing keys caught), errors naming file, line and key.
 *
 *   format: irb140-drives/1
 *   profiles:
 *     NAME:
 *       description: free text            (optional)
 *       joints:                           (1..6 mappings, joint 1 first)
 *         - {gear_ratio: ..., torque_constant: ..., encoder_counts: ..., ...}
 */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>
#include "internal.h"
#include "irb140/drive.h"

#define FORMAT_ID "irb140-drives/1"

typedef struct dctx {
    yaml_document_t *doc;
    irb140_error *err;
} dctx;

/* Key paths are short by construction; vsnprintf avoids -Wformat-truncation on cut keys. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static void fmt_key(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, size, fmt, ap);
    va_end(ap);
}

#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static int fail(dctx *c, int code, const yaml_node_t *at, const char *key, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    irb140_internal_set_error(c->err, code, key, "%s", msg);
    if (c->err) {
        c->err->line = at ? (int)at->start_mark.line + 1 : 0;
        c->err->column = at ? (int)at->start_mark.column + 1 : 0;
    }
    return code;
}

static const char *scalar(const yaml_node_t *n)
{
    return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

/* Value of `key` in mapping `map`, or NULL. */
static yaml_node_t *lookup(dctx *c, yaml_node_t *map, const char *key)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
        const char *k = scalar(yaml_document_get_node(c->doc, p->key));
        if (k && !strcmp(k, key)) return yaml_document_get_node(c->doc, p->value);
    }
    return NULL;
}

/* Every key of `map` must be in `names`, once. */
static int check_keys(dctx *c, yaml_node_t *map, const char *path, const char *const *names, int n)
{
    char key[128];
    if (map->type != YAML_MAPPING_NODE)
        return fail(c, IRB140_E_PARSE, map, path, "expected a mapping");
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
        yaml_node_t *kn = yaml_document_get_node(c->doc, p->key);
        const char *k = scalar(kn);
        if (!k) return fail(c, IRB140_E_PARSE, kn, path, "expected a key name");
        fmt_key(key, sizeof key, "%s%s%.60s", path, path[0] ? "." : "", k);
        int i = 0;
        while (i < n && strcmp(k, names[i])) ++i;
        if (i == n) return fail(c, IRB140_E_PARSE, kn, key, "unknown key '%.40s'", k);
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; ++q)
            if (!strcmp(scalar(yaml_document_get_node(c->doc, q->key)), k))
                return fail(c, IRB140_E_PARSE, kn, key, "duplicate key '%.40s'", k);
    }
    return IRB140_OK;
}

static int get_number(dctx *c, yaml_node_t *n, const char *key, double *out)
{
    const char *s = scalar(n);
    if (!s || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return fail(c, IRB140_E_PARSE, n, key, "expected a number");
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end) return fail(c, IRB140_E_PARSE, n, key, "expected a number, got '%.40s'", s);
    if (!isfinite(v)) return fail(c, IRB140_E_PARSE, n, key, "value %.40s is not a finite number", s);
    *out = v;
    return IRB140_OK;
}

static const char *const JOINT_KEYS[] = {
    "gear_ratio", "torque_constant", "rotor_inertia", "viscous", "coulomb", "coulomb_velocity",
    "current_limit", "current_time_constant", "encoder_counts", "current_lsb", "current_noise"};
enum { NJOINT_KEYS = 11, REQUIRED_JOINT_KEYS = 0x103 /* gear_ratio, torque_constant, encoder_counts */ };

static double *joint_field(irb140_drive_params *j, int k)
{
    double *f[] = {&j->gear_ratio, &j->torque_constant, &j->rotor_inertia, &j->viscous,
                   &j->coulomb, &j->coulomb_velocity, &j->current_limit,
                   &j->current_time_constant, &j->encoder_counts, &j->current_lsb,
                   &j->current_noise};
    return f[k];
}

static int get_joint(dctx *c, yaml_node_t *map, const char *path, irb140_drive_params *j)
{
    char key[160];
    int rc = check_keys(c, map, path, JOINT_KEYS, NJOINT_KEYS);
    if (rc) return rc;
    memset(j, 0, sizeof *j);
    j->coulomb_velocity = 0.005;
    for (int k = 0; k < NJOINT_KEYS; ++k) {
        fmt_key(key, sizeof key, "%s.%s", path, JOINT_KEYS[k]);
        yaml_node_t *v = lookup(c, map, JOINT_KEYS[k]);
        if (!v) {
            if (REQUIRED_JOINT_KEYS >> k & 1)
                return fail(c, IRB140_E_PARSE, map, key, "missing required key '%s'", JOINT_KEYS[k]);
            continue;
        }
        rc = get_number(c, v, key, joint_field(j, k));
        if (rc) return rc;
    }
    return IRB140_OK;
}

static int get_profile(dctx *c, yaml_node_t *prof, const char *path, irb140_drive_profile *p)
{
    static const char *const keys[] = {"description", "joints"};
    char key[128];
    int rc = check_keys(c, prof, path, keys, 2);
    if (rc) return rc;
    yaml_node_t *joints = lookup(c, prof, "joints");
    fmt_key(key, sizeof key, "%s.joints", path);
    if (!joints) return fail(c, IRB140_E_PARSE, prof, key, "missing required key 'joints'");
    if (joints->type != YAML_SEQUENCE_NODE) return fail(c, IRB140_E_PARSE, joints, key, "expected a sequence");
    const int n = (int)(joints->data.sequence.items.top - joints->data.sequence.items.start);
    if (n < 1 || n > IRB140_MAX_DOF)
        return fail(c, IRB140_E_MODEL, joints, key, "%d joints, expected 1..6", n);
    p->dof = n;
    for (int i = 0; i < n; ++i) {
        char jpath[140];
        fmt_key(jpath, sizeof jpath, "%s[%d]", key, i);
        yaml_node_t *jn = yaml_document_get_node(c->doc, joints->data.sequence.items.start[i]);
        rc = get_joint(c, jn, jpath, &p->joint[i]);
        if (rc) return rc;
    }
    irb140_error verr;
    memset(&verr, 0, sizeof verr);
    if (irb140_drive_profile_validate(p, &verr)) {
        /* verr.key is joints[i].name: point at that joint's line */
        int ji = 0;
        sscanf(verr.key, "joints[%d]", &ji);
        yaml_node_t *jn = yaml_document_get_node(c->doc, joints->data.sequence.items.start[ji]);
        const char *field = strchr(verr.key, '.');
        yaml_node_t *at = field ? lookup(c, jn, field + 1) : NULL;
        fmt_key(key, sizeof key, "%s.%s", path, verr.key);
        return fail(c, IRB140_E_MODEL, at ? at : jn, key, "%s", verr.message);
    }
    return IRB140_OK;
}

static int get_file(dctx *c, yaml_node_t *root, const char *name, irb140_drive_profile *p)
{
    static const char *const keys[] = {"format", "profiles"};
    int rc = check_keys(c, root, "", keys, 2);
    if (rc) return rc;
    const char *fmt = scalar(lookup(c, root, "format"));
    if (!fmt || strcmp(fmt, FORMAT_ID))
        return fail(c, IRB140_E_PARSE, lookup(c, root, "format") ? lookup(c, root, "format") : root,
                    "format", "expected format: %s", FORMAT_ID);
    yaml_node_t *profiles = lookup(c, root, "profiles");
    if (!profiles || profiles->type != YAML_MAPPING_NODE)
        return fail(c, IRB140_E_PARSE, profiles ? profiles : root, "profiles", "expected a mapping of profiles");
    yaml_node_t *prof = lookup(c, profiles, name);
    char path[96];
    fmt_key(path, sizeof path, "profiles.%.60s", name);
    if (!prof) return fail(c, IRB140_E_MODEL, profiles, path, "no profile named '%.40s'", name);
    snprintf(p->name, sizeof p->name, "%.31s", name);
    return get_profile(c, prof, path, p);
}

int irb140_drive_profile_load_string(const char *text, unsigned long length, const char *file,
                                     const char *name, irb140_drive_profile *out, irb140_error *err)
{
    irb140_error local;
    if (!err) err = &local;
    memset(err, 0, sizeof *err);
    snprintf(err->file, sizeof err->file, "%s", file ? file : "");
    if (!text || !name || !out) { err->code = IRB140_E_INVAL; return IRB140_E_INVAL; }
    yaml_parser_t parser;
    yaml_document_t doc;
    if (!yaml_parser_initialize(&parser)) return IRB140_E_NOMEM;
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, length);
    if (!yaml_parser_load(&parser, &doc)) {
        irb140_internal_set_error(err, IRB140_E_PARSE, "", "YAML syntax error: %s",
                                  parser.problem ? parser.problem : "unknown");
        err->line = (int)parser.problem_mark.line + 1;
        err->column = (int)parser.problem_mark.column + 1;
        yaml_parser_delete(&parser);
        return IRB140_E_PARSE;
    }
    dctx c = {&doc, err};
    irb140_drive_profile p;
    memset(&p, 0, sizeof p);
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    int rc = root ? get_file(&c, root, name, &p)
                  : fail(&c, IRB140_E_PARSE, NULL, "", "empty document");
    yaml_document_delete(&doc);
    yaml_parser_delete(&parser);
    if (rc == IRB140_OK) *out = p;
    return rc;
}

int irb140_drive_profile_load(const char *path, const char *name, irb140_drive_profile *out,
                              irb140_error *err)
{
    if (err) memset(err, 0, sizeof *err);
    FILE *f = path ? fopen(path, "rb") : NULL;
    if (!f) {
        if (err) {
            snprintf(err->file, sizeof err->file, "%s", path ? path : "");
            irb140_internal_set_error(err, IRB140_E_IO, "", "cannot open: %s", strerror(errno));
        }
        return IRB140_E_IO;
    }
    char *buf = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        if (len + 4096 > cap) {
            cap = cap ? cap * 2 : 16384;
            char *nb = realloc(buf, cap);
            if (!nb) { free(buf); fclose(f); return IRB140_E_NOMEM; }
            buf = nb;
        }
        size_t n = fread(buf + len, 1, cap - len, f);
        len += n;
        if (n == 0) break;
    }
    const int read_error = ferror(f);
    fclose(f);
    if (read_error) {
        free(buf);
        if (err) {
            snprintf(err->file, sizeof err->file, "%s", path);
            irb140_internal_set_error(err, IRB140_E_IO, "", "read error");
        }
        return IRB140_E_IO;
    }
    int rc = irb140_drive_profile_load_string(buf, len, path, name, out, err);
    free(buf);
    return rc;
}
