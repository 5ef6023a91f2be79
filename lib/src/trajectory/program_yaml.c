/*
 * The program file (docs/trajectory-program.md), read with libyaml's document API into a
 * local irb140_program that is copied out only when the whole file is valid.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>
#include "kinematics/kinematics_internal.h"
#include "irb140/trajectory/program.h"
#include "io/yaml_reader.h"

#define FORMAT_ID "irb140-program/1"
#define DEG (IRB140_PI / 180.0)

typedef struct named_target {
    char name[IRB140_TRAJECTORY_NAME];
    irb140_target target;
} named_target;

typedef struct pctx {
    irb140_yaml_reader r;
    double angle;
    int ntargets;
    named_target targets[IRB140_PROGRAM_MAX_TARGETS];
} pctx;

/* Inline target {joints: [...]} or {position: [...], quaternion: [...]}, or a name. */
static int target(pctx *c, yaml_node_t *n, const char *key, irb140_target *t)
{
    char k[140];
    const char *s = irb140_yaml_scalar(n);
    if (s) {
        for (int i = 0; i < c->ntargets; ++i)
            if (!strcmp(c->targets[i].name, s)) {
                *t = c->targets[i].target;
                return IRB140_OK;
            }
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, key, "unknown target '%.40s'", s);
    }
    static const char *const names[] = {"joints", "position", "quaternion"};
    yaml_node_t *v[3];
    int rc = irb140_yaml_fields(&c->r, n, key, names, 3, 0, v);
    if (rc) return rc;
    memset(t, 0, sizeof *t);
    if (v[0]) {
        if (v[1] || v[2])
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, key, "a target has joints or a pose, not both");
        irb140_yaml_key(k, sizeof k, "%s.joints", key);
        t->kind = IRB140_TARGET_JOINTS;
        return irb140_yaml_vector(&c->r, v[0], k, 6, c->angle, t->q);
    }
    if (!v[1] || !v[2])
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, key, "a pose target needs position and quaternion");
    t->kind = IRB140_TARGET_POSE;
    irb140_yaml_key(k, sizeof k, "%s.position", key);
    if ((rc = irb140_yaml_vector(&c->r, v[1], k, 3, 1.0, t->pose))) return rc;
    irb140_yaml_key(k, sizeof k, "%s.quaternion", key);
    if ((rc = irb140_yaml_vector(&c->r, v[2], k, 4, 1.0, t->pose + 3))) return rc;
    const double nq = sqrt(t->pose[3] * t->pose[3] + t->pose[4] * t->pose[4] + t->pose[5] * t->pose[5] +
                           t->pose[6] * t->pose[6]);
    if (fabs(nq - 1.0) > 1e-3)
        return irb140_yaml_fail(&c->r, IRB140_E_RANGE, v[2], k, "quaternion norm %.6g is not 1", nq);
    for (int i = 3; i < 7; ++i) t->pose[i] /= nq;
    return IRB140_OK;
}

/* speed: `max` or a percentage `80 %` of the time-optimal profile (max_speed, the fraction
 * f in (0, 1]), else a number in m/s or RAPID's vNNN (mm/s); one excludes the other. */
static int speed(pctx *c, const yaml_node_t *n, const char *key, irb140_move *mv)
{
    const char *s = irb140_yaml_scalar(n);
    const size_t len = s ? strlen(s) : 0;
    if (s && !strcmp(s, "max")) {
        mv->max_speed = 1.0;
        mv->speed = 0.0;
        return IRB140_OK;
    }
    if (len > 1 && s[len - 1] == '%') {
        char *end;
        const double p = strtod(s, &end);
        while (*end == ' ') ++end;
        if (*end != '%' || !isfinite(p))
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, key, "bad speed '%.40s' (max, NN %% or m/s)", s);
        if (!(p > 0.0 && p <= 100.0))
            return irb140_yaml_fail(&c->r, IRB140_E_RANGE, n, key,
                                    "speed %.6g %% of the time-optimal profile is not in (0, 100]", p);
        mv->max_speed = p / 100.0;
        mv->speed = 0.0;
        return IRB140_OK;
    }
    mv->max_speed = 0.0;
    double *out = &mv->speed;
    if (s && (s[0] == 'v' || s[0] == 'V') && s[1]) {
        char *end;
        const double v = strtod(s + 1, &end);
        if (*end || !(v > 0.0) || !isfinite(v))
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, key, "bad speed '%.40s'", s);
        *out = v * 1e-3;
        return IRB140_OK;
    }
    int rc = irb140_yaml_number(&c->r, n, key, 1.0, out);
    if (rc) return rc;
    if (!(*out > 0.0)) return irb140_yaml_fail(&c->r, IRB140_E_RANGE, n, key, "speed must be > 0");
    return IRB140_OK;
}

enum { M_TYPE, M_NAME, M_TO, M_VIA, M_CENTRE, M_NORMAL, M_ANGLE, M_DURATION, M_TIME, M_SPEED,
       M_ROT, M_JSPEED, M_PROFILE, M_ACCEL, M_JERK, M_ZONE, M_FREQ, M_PERIODS, M_FA, M_FB, M_COUNT };
static const char *const move_keys[M_COUNT] = {"type", "name", "to", "via", "centre", "normal",
                                               "angle", "duration", "time", "speed", "rot_speed",
                                               "joint_speed", "profile", "accel_fraction",
                                               "jerk_fraction", "zone", "frequency", "periods", "a", "b"};

/* Keys shared by a move and `defaults`: timing and profile. */
static int timing(pctx *c, yaml_node_t **v, const char *path, irb140_move *mv)
{
    char k[140];
    int rc;
#define NUM(idx, field, scale)                                                               \
    if (v[idx]) {                                                                            \
        irb140_yaml_key(k, sizeof k, "%s.%s", path, move_keys[idx]);                         \
        if ((rc = irb140_yaml_number(&c->r, v[idx], k, scale, &mv->field))) return rc;       \
    }
    NUM(M_DURATION, duration, 1.0)
    NUM(M_TIME, duration, 1.0)
    NUM(M_ROT, rot_speed, c->angle)
    NUM(M_JSPEED, joint_speed, 1.0)
    NUM(M_ACCEL, accel_fraction, 1.0)
    NUM(M_JERK, jerk_fraction, 1.0)
#undef NUM
    if (v[M_DURATION] && !(mv->duration > 0.0))
        return irb140_yaml_fail(&c->r, IRB140_E_RANGE, v[M_DURATION], path, "duration must be > 0");
    if (v[M_JSPEED] && !(mv->joint_speed > 0.0 && mv->joint_speed <= 1.0))
        return irb140_yaml_fail(&c->r, IRB140_E_RANGE, v[M_JSPEED], path, "joint_speed must be in (0, 1]");
    if ((v[M_ACCEL] && !(mv->accel_fraction > 0.0 && mv->accel_fraction <= 0.5)) ||
        (v[M_JERK] && !(mv->jerk_fraction > 0.0 && mv->jerk_fraction <= 0.5)))
        return irb140_yaml_fail(&c->r, IRB140_E_RANGE, v[M_ACCEL] ? v[M_ACCEL] : v[M_JERK], path,
                                "fractions must be in (0, 0.5]");
    if (v[M_SPEED]) {
        irb140_yaml_key(k, sizeof k, "%s.speed", path);
        if ((rc = speed(c, v[M_SPEED], k, mv))) return rc;
        if (mv->max_speed > 0.0 && (v[M_DURATION] || v[M_TIME]))
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[M_SPEED], k,
                                    "a time-optimal speed (max, NN %%) and a duration exclude each other");
    } else if (v[M_DURATION] || v[M_TIME]) {
        mv->max_speed = 0.0; /* the move's own duration overrides a default `speed: max` */
    }
    if (v[M_PROFILE]) {
        const char *s = irb140_yaml_scalar(v[M_PROFILE]);
        irb140_yaml_key(k, sizeof k, "%s.profile", path);
        if (s && !strcmp(s, "pulse")) mv->profile = IRB140_PROFILE_PULSE;
        else if (s && !strcmp(s, "trapezoid")) mv->profile = IRB140_PROFILE_TRAPEZOID;
        else if (s && !strcmp(s, "jerk")) mv->profile = IRB140_PROFILE_JERK;
        else
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[M_PROFILE], k, "profile must be pulse, trapezoid or jerk");
    }
    if (v[M_ZONE]) {
        const char *s = irb140_yaml_scalar(v[M_ZONE]);
        irb140_yaml_key(k, sizeof k, "%s.zone", path);
        if (!s || strcmp(s, "fine"))
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[M_ZONE], k,
                                    "only zone 'fine' (stop at the target) is supported");
    }
    return IRB140_OK;
}

/* Fourier coefficients: a sequence of 6 sequences (one per joint) of H numbers each. */
static int coefficients(pctx *c, const yaml_node_t *n, const char *key, int *harmonics,
                        double out[IRB140_MAX_DOF][IRB140_FOURIER_MAX_HARMONICS])
{
    char k[140];
    if (n->type != YAML_SEQUENCE_NODE || irb140_yaml_count(n) != 6)
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, key,
                                "expected a sequence of 6 rows (one per joint) of coefficients");
    for (int i = 0; i < 6; ++i) {
        const yaml_node_t *row = irb140_yaml_item(&c->r, n, i);
        irb140_yaml_key(k, sizeof k, "%s[%d]", key, i);
        if (row->type != YAML_SEQUENCE_NODE)
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, row, k,
                                    "expected a sequence of 1 to %d numbers", IRB140_FOURIER_MAX_HARMONICS);
        const int h = irb140_yaml_count(row);
        if (h < 1 || h > IRB140_FOURIER_MAX_HARMONICS)
            return irb140_yaml_fail(&c->r, IRB140_E_RANGE, row, k,
                                    "%d harmonics, expected 1 to %d", h, IRB140_FOURIER_MAX_HARMONICS);
        if (*harmonics && h != *harmonics)
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, row, k,
                                    "%d harmonics, but other rows have %d", h, *harmonics);
        *harmonics = h;
        int rc = irb140_yaml_vector(&c->r, row, k, h, c->angle, out[i]);
        if (rc) return rc;
    }
    return IRB140_OK;
}

static int parse_fourier(pctx *c, yaml_node_t *n, yaml_node_t **v, const char *path, irb140_move *mv)
{
    char k[140];
    int rc;
    for (int i = 0; i < M_COUNT; ++i)
        if (v[i] && i != M_TYPE && i != M_NAME && i != M_FREQ && i != M_PERIODS && i != M_FA && i != M_FB)
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[i], path,
                                    "Fourier takes only name, frequency, periods, a and b (not '%s')",
                        move_keys[i]);
    if (!v[M_FREQ] || !v[M_FA] || !v[M_FB])
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, path, "Fourier needs frequency, a and b");
    irb140_fourier *f = &mv->fourier;
    irb140_yaml_key(k, sizeof k, "%s.frequency", path);
    if ((rc = irb140_yaml_number(&c->r, v[M_FREQ], k, 1.0, &f->frequency))) return rc;
    if (!(f->frequency > 0.0))
        return irb140_yaml_fail(&c->r, IRB140_E_RANGE, v[M_FREQ], k, "frequency must be > 0 (Hz)");
    f->periods = 1;
    if (v[M_PERIODS]) {
        double p;
        irb140_yaml_key(k, sizeof k, "%s.periods", path);
        if ((rc = irb140_yaml_number(&c->r, v[M_PERIODS], k, 1.0, &p))) return rc;
        if (!(p >= 1.0 && p <= 1000.0) || p != floor(p))
            return irb140_yaml_fail(&c->r, IRB140_E_RANGE, v[M_PERIODS], k,
                                    "periods must be a whole number in 1..1000");
        f->periods = (int)p;
    }
    int h = 0;
    irb140_yaml_key(k, sizeof k, "%s.a", path);
    if ((rc = coefficients(c, v[M_FA], k, &h, f->a))) return rc;
    irb140_yaml_key(k, sizeof k, "%s.b", path);
    if ((rc = coefficients(c, v[M_FB], k, &h, f->b))) return rc;
    f->harmonics = h;
    return IRB140_OK;
}

static const char *const move_types[] = {"", "MoveJ", "MoveL", "MoveC", "Circle", "WaitTime",
                                         "Fourier"};

/* The move's type (IRB140_MOVE_*; only Fourier takes the Fourier keys), its start values
 * (a WaitTime or Fourier from scratch, the other types from `defaults`), line and name. */
static int move_header(pctx *c, yaml_node_t *n, yaml_node_t **v, const char *path,
                       const irb140_move *defaults, irb140_move *mv)
{
    char k[140];
    const char *ty = irb140_yaml_scalar(v[M_TYPE]);
    int type = 0;
    for (int i = 1; i <= 6; ++i)
        if (ty && !strcmp(ty, move_types[i])) type = i;
    irb140_yaml_key(k, sizeof k, "%s.type", path);
    if (!type)
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[M_TYPE], k,
                                "type must be MoveJ, MoveL, MoveC, Circle, WaitTime or Fourier");
    if (type != IRB140_MOVE_FOURIER)
        for (int i = M_FREQ; i <= M_FB; ++i)
            if (v[i])
                return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[i], path,
                                        "only Fourier takes frequency, periods, a and b");
    if (type == IRB140_MOVE_WAIT || type == IRB140_MOVE_FOURIER) {
        irb140_move_init(mv, type);
    } else {
        *mv = *defaults;
        mv->type = type;
    }
    mv->line = (int)n->start_mark.line + 1;
    if (v[M_NAME]) {
        const char *s = irb140_yaml_scalar(v[M_NAME]);
        irb140_yaml_key(k, sizeof k, "%s.name", path);
        if (!s || strlen(s) >= sizeof mv->name)
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[M_NAME], k, "name must be a string of at most %d bytes",
                        (int)sizeof mv->name - 1);
        snprintf(mv->name, sizeof mv->name, "%s", s);
    }
    return IRB140_OK;
}

/* Which geometry keys each type needs and takes. */
static int move_geometry_keys(pctx *c, yaml_node_t *n, yaml_node_t **v, const char *path,
                              const irb140_move *mv)
{
    const int type = mv->type;
    const char *ty = move_types[type];
    const int needs_to = type == IRB140_MOVE_J || type == IRB140_MOVE_L || type == IRB140_MOVE_C;
    if (needs_to && !v[M_TO]) return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, path, "%s needs 'to'", ty);
    if (type == IRB140_MOVE_WAIT && (v[M_TO] || v[M_VIA] || v[M_CENTRE] || v[M_SPEED]))
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, path, "WaitTime takes only time (or duration) and name");
    if (type == IRB140_MOVE_WAIT && !(mv->duration > 0.0))
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, path, "WaitTime needs time > 0");
    if (type == IRB140_MOVE_C && !v[M_VIA])
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, path, "MoveC needs 'via'");
    if (type != IRB140_MOVE_C && v[M_VIA])
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[M_VIA], path, "only MoveC takes 'via'");
    if (type == IRB140_MOVE_CIRCLE && (!v[M_CENTRE] || !v[M_ANGLE]))
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, path, "Circle needs 'centre' and 'angle'");
    if (type != IRB140_MOVE_CIRCLE && (v[M_CENTRE] || v[M_NORMAL] || v[M_ANGLE]))
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, path, "only Circle takes centre, normal and angle");
    return IRB140_OK;
}

/* The geometry values: target, via point (a position or a named pose target), circle centre,
 * normal (default +z) and angle. */
static int move_geometry(pctx *c, yaml_node_t **v, const char *path, irb140_move *mv)
{
    char k[140];
    int rc;
    if (v[M_TO]) {
        irb140_yaml_key(k, sizeof k, "%s.to", path);
        if ((rc = target(c, v[M_TO], k, &mv->to))) return rc;
    }
    if (v[M_VIA]) {
        irb140_yaml_key(k, sizeof k, "%s.via", path);
        if (v[M_VIA]->type == YAML_SEQUENCE_NODE) {
            if ((rc = irb140_yaml_vector(&c->r, v[M_VIA], k, 3, 1.0, mv->via))) return rc;
        } else {
            irb140_target t;
            if ((rc = target(c, v[M_VIA], k, &t))) return rc;
            if (t.kind != IRB140_TARGET_POSE)
                return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[M_VIA], k, "via must be a position");
            memcpy(mv->via, t.pose, sizeof mv->via);
        }
    }
    if (v[M_CENTRE]) {
        irb140_yaml_key(k, sizeof k, "%s.centre", path);
        if ((rc = irb140_yaml_vector(&c->r, v[M_CENTRE], k, 3, 1.0, mv->centre))) return rc;
    }
    if (v[M_NORMAL]) {
        irb140_yaml_key(k, sizeof k, "%s.normal", path);
        if ((rc = irb140_yaml_vector(&c->r, v[M_NORMAL], k, 3, 1.0, mv->normal))) return rc;
        if (!(v3_dot(mv->normal, mv->normal) > 0.0))
            return irb140_yaml_fail(&c->r, IRB140_E_RANGE, v[M_NORMAL], k, "normal must not be zero");
    } else if (mv->type == IRB140_MOVE_CIRCLE) {
        mv->normal[0] = mv->normal[1] = 0.0;
        mv->normal[2] = 1.0;
    }
    if (v[M_ANGLE]) {
        irb140_yaml_key(k, sizeof k, "%s.angle", path);
        if ((rc = irb140_yaml_number(&c->r, v[M_ANGLE], k, c->angle, &mv->angle))) return rc;
        if (mv->angle == 0.0) return irb140_yaml_fail(&c->r, IRB140_E_RANGE, v[M_ANGLE], k, "angle must not be 0");
    }
    return IRB140_OK;
}

static int parse_move(pctx *c, yaml_node_t *n, int idx, const irb140_move *defaults, irb140_move *mv)
{
    char path[32];
    irb140_yaml_key(path, sizeof path, "moves[%d]", idx);
    yaml_node_t *v[M_COUNT];
    int rc = irb140_yaml_fields(&c->r, n, path, move_keys, M_COUNT, 1u << M_TYPE, v);
    if (rc) return rc;
    if ((rc = move_header(c, n, v, path, defaults, mv))) return rc;
    const int type = mv->type;
    if (type == IRB140_MOVE_FOURIER) return parse_fourier(c, n, v, path, mv);
    if (type == IRB140_MOVE_WAIT) mv->duration = 0.0;
    if ((rc = timing(c, v, path, mv))) return rc;
    if ((rc = move_geometry_keys(c, n, v, path, mv))) return rc;
    if ((rc = move_geometry(c, v, path, mv))) return rc;
    if (mv->max_speed > 0.0 && type == IRB140_MOVE_WAIT)
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, path, "WaitTime has no speed");
    if (type != IRB140_MOVE_WAIT && !(mv->duration > 0.0) && !(mv->speed > 0.0) && !(mv->rot_speed > 0.0) &&
        !(mv->max_speed > 0.0) && type != IRB140_MOVE_J)
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, n, path,
                                "%s needs a duration or a speed (here or in defaults)", move_types[type]);
    return IRB140_OK;
}

/* format (required), name and angle_unit (deg unless given). */
static int parse_header(pctx *c, yaml_node_t **v, irb140_program *p)
{
    const char *f = irb140_yaml_scalar(v[0]);
    if (!f || strcmp(f, FORMAT_ID))
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[0], "format", "expected '%s'", FORMAT_ID);
    if (v[1]) {
        const char *s = irb140_yaml_scalar(v[1]);
        if (!s || strlen(s) >= sizeof p->name)
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[1], "name", "name must be a string of at most 63 bytes");
        snprintf(p->name, sizeof p->name, "%s", s);
    }
    c->angle = DEG;
    if (v[2]) {
        const char *s = irb140_yaml_scalar(v[2]);
        if (s && !strcmp(s, "deg")) c->angle = DEG;
        else if (s && !strcmp(s, "rad")) c->angle = 1.0;
        else return irb140_yaml_fail(&c->r, IRB140_E_PARSE, v[2], "angle_unit", "angle_unit must be deg or rad");
    }
    return IRB140_OK;
}

/* `targets`: a mapping of unique names to target definitions (mappings), in file order so
 * that a target may use the names before it. */
static int parse_targets(pctx *c, yaml_node_t *node)
{
    if (node->type != YAML_MAPPING_NODE)
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, node, "targets", "expected a mapping of named targets");
    for (yaml_node_pair_t *q = node->data.mapping.pairs.start; q < node->data.mapping.pairs.top; ++q) {
        yaml_node_t *kn = yaml_document_get_node(c->r.doc, q->key);
        const char *name = irb140_yaml_scalar(kn);
        char k[140];
        if (!name || !name[0] || strlen(name) >= IRB140_TRAJECTORY_NAME)
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, kn, "targets",
                                    "target names are strings of 1 to %d bytes", IRB140_TRAJECTORY_NAME - 1);
        irb140_yaml_key(k, sizeof k, "targets.%s", name);
        for (int i = 0; i < c->ntargets; ++i)
            if (!strcmp(c->targets[i].name, name))
                return irb140_yaml_fail(&c->r, IRB140_E_PARSE, kn, k, "duplicate target '%s'", name);
        if (c->ntargets >= IRB140_PROGRAM_MAX_TARGETS)
            return irb140_yaml_fail(&c->r, IRB140_E_RANGE, kn, k,
                                    "more than %d targets", IRB140_PROGRAM_MAX_TARGETS);
        irb140_target t;
        yaml_node_t *tv = yaml_document_get_node(c->r.doc, q->value);
        if (irb140_yaml_scalar(tv))
            return irb140_yaml_fail(&c->r, IRB140_E_PARSE, tv, k, "a target definition must be a mapping");
        int rc = target(c, tv, k, &t);
        if (rc) return rc;
        named_target *nt = &c->targets[c->ntargets++];
        snprintf(nt->name, sizeof nt->name, "%s", name);
        nt->target = t;
    }
    return IRB140_OK;
}

/* `defaults`: the timing keys of a move, read by the move's own reader. */
static int parse_defaults(pctx *c, yaml_node_t *node, irb140_move *defaults)
{
    static const char *const dk[] = {"duration", "speed", "rot_speed", "joint_speed", "profile",
                                      "accel_fraction", "jerk_fraction", "zone"};
    yaml_node_t *dv[8], *mv[M_COUNT];
    int rc = irb140_yaml_fields(&c->r, node, "defaults", dk, 8, 0, dv);
    if (rc) return rc;
    for (int i = 0; i < M_COUNT; ++i) mv[i] = 0;
    mv[M_DURATION] = dv[0];
    mv[M_SPEED] = dv[1];
    mv[M_ROT] = dv[2];
    mv[M_JSPEED] = dv[3];
    mv[M_PROFILE] = dv[4];
    mv[M_ACCEL] = dv[5];
    mv[M_JERK] = dv[6];
    mv[M_ZONE] = dv[7];
    return timing(c, mv, "defaults", defaults);
}

/* `moves`: a sequence of 1 to IRB140_TRAJECTORY_MAX_SEGMENTS moves. */
static int parse_moves(pctx *c, yaml_node_t *node, const irb140_move *defaults, irb140_program *p)
{
    if (node->type != YAML_SEQUENCE_NODE)
        return irb140_yaml_fail(&c->r, IRB140_E_PARSE, node, "moves", "expected a sequence of moves");
    const int n = irb140_yaml_count(node);
    if (n < 1) return irb140_yaml_fail(&c->r, IRB140_E_PARSE, node, "moves", "the program has no moves");
    if (n > IRB140_TRAJECTORY_MAX_SEGMENTS)
        return irb140_yaml_fail(&c->r, IRB140_E_RANGE, node, "moves",
                                "%d moves, at most %d", n, IRB140_TRAJECTORY_MAX_SEGMENTS);
    for (int i = 0; i < n; ++i) {
        int rc = parse_move(c, irb140_yaml_item(&c->r, node, i), i, defaults, &p->move[i]);
        if (rc) return rc;
    }
    p->count = n;
    return IRB140_OK;
}

static int parse(pctx *c, irb140_program *p)
{
    yaml_node_t *root = yaml_document_get_root_node(c->r.doc);
    if (!root) return irb140_yaml_fail(&c->r, IRB140_E_PARSE, 0, "", "empty document");
    static const char *const top[] = {"format",  "name",     "angle_unit", "start",
                                      "targets", "defaults", "moves"};
    yaml_node_t *v[7];
    int rc = irb140_yaml_fields(&c->r, root, "", top, 7, 1u << 0 | 1u << 3 | 1u << 6, v);
    if (rc) return rc;
    if ((rc = parse_header(c, v, p))) return rc;
    if (v[4] && (rc = parse_targets(c, v[4]))) return rc;
    if ((rc = target(c, v[3], "start", &p->start))) return rc;
    irb140_move defaults;
    irb140_move_init(&defaults, 0);
    if (v[5] && (rc = parse_defaults(c, v[5], &defaults))) return rc;
    return parse_moves(c, v[6], &defaults, p);
}

int irb140_program_load_string(const char *text, unsigned long length, const char *name,
                               irb140_program *out, irb140_error *err)
{
    if (err) memset(err, 0, sizeof *err);
    if (!text || !out) return IRB140_E_INVAL;
    static const char noname[] = "<string>";
    if (!name) name = noname;
    yaml_parser_t parser;
    yaml_document_t doc;
    if (!yaml_parser_initialize(&parser)) return IRB140_E_NOMEM;
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, (size_t)length);
    int rc;
    if (!yaml_parser_load(&parser, &doc)) {
        rc = irb140_yaml_syntax_error(&parser, text, 0, "YAML: ", "syntax error", err);
    } else {
        /* the context and the program are large: keep them off small thread stacks */
        pctx *c = calloc(1, sizeof *c);
        irb140_program *p = calloc(1, sizeof *p);
        if (!c || !p) {
            rc = IRB140_E_NOMEM;
        } else {
            /* terse messages, .nan/.inf caught by name, an overflow is a range error */
            c->r.doc = &doc;
            c->r.err = err;
            c->r.flags = IRB140_YAML_NAN_NAMES | IRB140_YAML_EMPTY_NOT_NUMBER | IRB140_YAML_OVERFLOW_RANGE;
            c->r.name_max = -1;
            rc = parse(c, p);
            if (!rc) {
                snprintf(p->file, sizeof p->file, "%s", name);
                *out = *p;
            }
        }
        free(c);
        free(p);
        yaml_document_delete(&doc);
    }
    yaml_parser_delete(&parser);
    if (rc && err) snprintf(err->file, sizeof err->file, "%s", name);
    return rc;
}

int irb140_program_load(const char *path, irb140_program *out, irb140_error *err)
{
    if (err) memset(err, 0, sizeof *err);
    if (!path || !out) return IRB140_E_INVAL;
    char *buf;
    size_t len;
    int e;
    const int got = irb140_yaml_read_file(path, (size_t)1 << 24, &buf, &len, &e);
    if (got == IRB140_YAML_NO_MEMORY) return IRB140_E_NOMEM;
    if (got) {
        const int rc = got == IRB140_YAML_TOO_LARGE ? IRB140_E_RANGE : IRB140_E_IO;
        if (got == IRB140_YAML_OPEN_FAILED)
            irb140_internal_set_error(err, rc, "", "cannot open: %s", strerror(e));
        else
            irb140_internal_set_error(err, rc, "", rc == IRB140_E_IO ? "read error"
                                                                     : "file larger than 16 MiB");
        if (err) snprintf(err->file, sizeof err->file, "%s", path);
        return rc;
    }
    const int rc = irb140_program_load_string(buf, len, path, out, err);
    free(buf);
    return rc;
}
