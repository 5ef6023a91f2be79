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
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>
#include "drive/drive_internal.h"
#include "irb140/drive/drive.h"
#include "io/yaml_reader.h"

#define FORMAT_ID "irb140-drives/1"

/* Value of `key` in mapping `map`, or NULL. */
static yaml_node_t *lookup(const irb140_yaml_reader *r, const yaml_node_t *map, const char *key)
{
    const yaml_node_pair_t *p = map->data.mapping.pairs.start;
    for (; p < map->data.mapping.pairs.top; ++p) {
        const char *k = irb140_yaml_scalar(yaml_document_get_node(r->doc, p->key));
        if (k && !strcmp(k, key)) return yaml_document_get_node(r->doc, p->value);
    }
    return NULL;
}

static const char *const JOINT_KEYS[] = {
    "gear_ratio", "torque_constant", "rotor_inertia", "viscous", "coulomb", "coulomb_velocity",
    "current_limit", "current_time_constant", "encoder_counts", "current_lsb", "current_noise",
    "rated_torque", "position_gain", "velocity_gain", "velocity_integral_time", "loop_rate"};
enum { NJOINT_KEYS = 16, REQUIRED_JOINT_KEYS = 0x103 /* gear_ratio, torque_constant, encoder_counts */ };

static double *joint_field(irb140_drive_params *j, int k)
{
    double *f[] = {&j->gear_ratio, &j->torque_constant, &j->rotor_inertia, &j->viscous,
                   &j->coulomb, &j->coulomb_velocity, &j->current_limit,
                   &j->current_time_constant, &j->encoder_counts, &j->current_lsb,
                   &j->current_noise, &j->rated_torque, &j->position_gain, &j->velocity_gain,
                   &j->velocity_integral_time, &j->loop_rate};
    return f[k];
}

static int get_joint(irb140_yaml_reader *r, yaml_node_t *map, const char *path,
                     irb140_drive_params *j)
{
    char key[160];
    yaml_node_t *v[NJOINT_KEYS];
    /* required keys are checked in key order, between the numbers */
    int rc = irb140_yaml_fields(r, map, path, JOINT_KEYS, NJOINT_KEYS, 0u, v);
    if (rc) return rc;
    memset(j, 0, sizeof *j);
    j->coulomb_velocity = 0.005;
    for (int k = 0; k < NJOINT_KEYS; ++k) {
        irb140_yaml_key(key, sizeof key, "%s.%s", path, JOINT_KEYS[k]);
        if (!v[k]) {
            if (REQUIRED_JOINT_KEYS >> k & 1)
                return irb140_yaml_fail(r, IRB140_E_PARSE, map, key, "missing required key '%s'",
                                        JOINT_KEYS[k]);
            continue;
        }
        rc = irb140_yaml_number(r, v[k], key, 1.0, joint_field(j, k));
        if (rc) return rc;
    }
    return IRB140_OK;
}

static int get_profile(irb140_yaml_reader *r, yaml_node_t *prof, const char *path,
                       irb140_drive_profile *p)
{
    static const char *const keys[] = {"description", "joints"};
    char key[128];
    yaml_node_t *v[2];
    int rc = irb140_yaml_fields(r, prof, path, keys, 2, 1u << 1, v);
    if (rc) return rc;
    yaml_node_t *joints = v[1];
    irb140_yaml_key(key, sizeof key, "%s.joints", path);
    if (joints->type != YAML_SEQUENCE_NODE)
        return irb140_yaml_fail(r, IRB140_E_PARSE, joints, key, "expected a sequence");
    const int n = irb140_yaml_count(joints);
    if (n < 1 || n > IRB140_MAX_DOF)
        return irb140_yaml_fail(r, IRB140_E_MODEL, joints, key, "%d joints, expected 1..6", n);
    p->dof = n;
    for (int i = 0; i < n; ++i) {
        char jpath[140];
        irb140_yaml_key(jpath, sizeof jpath, "%s[%d]", key, i);
        rc = get_joint(r, irb140_yaml_item(r, joints, i), jpath, &p->joint[i]);
        if (rc) return rc;
    }
    irb140_error verr;
    memset(&verr, 0, sizeof verr);
    if (irb140_drive_profile_validate(p, &verr)) {
        /* verr.key is joints[i].name: point at that joint's line */
        int ji = 0;
        sscanf(verr.key, "joints[%d]", &ji);
        yaml_node_t *jn = irb140_yaml_item(r, joints, ji);
        const char *field = strchr(verr.key, '.');
        yaml_node_t *at = field ? lookup(r, jn, field + 1) : NULL;
        irb140_yaml_key(key, sizeof key, "%s.%s", path, verr.key);
        return irb140_yaml_fail(r, IRB140_E_MODEL, at ? at : jn, key, "%s", verr.message);
    }
    return IRB140_OK;
}

static int get_file(irb140_yaml_reader *r, yaml_node_t *root, const char *name,
                    irb140_drive_profile *p)
{
    static const char *const keys[] = {"format", "profiles"};
    yaml_node_t *v[2];
    int rc = irb140_yaml_fields(r, root, "", keys, 2, 0u, v);
    if (rc) return rc;
    const char *fmt = irb140_yaml_scalar(v[0]);
    if (!fmt || strcmp(fmt, FORMAT_ID))
        return irb140_yaml_fail(r, IRB140_E_PARSE, v[0] ? v[0] : root, "format",
                                "expected format: %s", FORMAT_ID);
    yaml_node_t *profiles = v[1];
    if (!profiles || profiles->type != YAML_MAPPING_NODE)
        return irb140_yaml_fail(r, IRB140_E_PARSE, profiles ? profiles : root, "profiles",
                                "expected a mapping of profiles");
    yaml_node_t *prof = lookup(r, profiles, name);
    char path[96];
    irb140_yaml_key(path, sizeof path, "profiles.%.60s", name);
    if (!prof)
        return irb140_yaml_fail(r, IRB140_E_MODEL, profiles, path, "no profile named '%.40s'", name);
    snprintf(p->name, sizeof p->name, "%.31s", name);
    return get_profile(r, prof, path, p);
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
        const int rc =
            irb140_yaml_syntax_error(&parser, text, 0, "YAML syntax error: ", "unknown", err);
        yaml_parser_delete(&parser);
        return rc;
    }
    /* terse messages; unknown keys are cut to 60 characters in the key path */
    irb140_yaml_reader r = {.doc = &doc, .err = err, .flags = 0u, .name_max = 60};
    irb140_drive_profile p;
    memset(&p, 0, sizeof p);
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    int rc = root ? get_file(&r, root, name, &p)
                  : irb140_yaml_fail(&r, IRB140_E_PARSE, NULL, "", "empty document");
    yaml_document_delete(&doc);
    yaml_parser_delete(&parser);
    if (rc == IRB140_OK) *out = p;
    return rc;
}

int irb140_drive_profile_load(const char *path, const char *name, irb140_drive_profile *out,
                              irb140_error *err)
{
    if (err) memset(err, 0, sizeof *err);
    char *buf;
    size_t len;
    int e = errno;
    const int got = path ? irb140_yaml_read_file(path, 0, &buf, &len, &e) : IRB140_YAML_OPEN_FAILED;
    if (got == IRB140_YAML_NO_MEMORY) return IRB140_E_NOMEM;
    if (got) {
        if (err) {
            snprintf(err->file, sizeof err->file, "%s", path ? path : "");
            if (got == IRB140_YAML_OPEN_FAILED)
                irb140_internal_set_error(err, IRB140_E_IO, "", "cannot open: %s", strerror(e));
            else
                irb140_internal_set_error(err, IRB140_E_IO, "", "read error");
        }
        return IRB140_E_IO;
    }
    int rc = irb140_drive_profile_load_string(buf, len, path, name, out, err);
    free(buf);
    return rc;
}
