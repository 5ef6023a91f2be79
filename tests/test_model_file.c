/*
 * The model file (docs/model-file.md): the shipped models, bit-exact save/load, and every
 * kind of bad file with its code, key, line and reason.
 *
 * Expected numbers come from the reference tables (typed here again), not from the loader.
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include "testutil.h"

/* |a - b| <= tol·|b|, with the exact zeros of the tables compared exactly. */
static void assert_rel(const double *a, const double *b, int n, double tol, const char *what)
{
    for (int i = 0; i < n; ++i)
        if (!(fabs(a[i] - b[i]) <= tol * fabs(b[i]))) {
            print_error("%s[%d]: %.17g vs %.17g\n", what, i, a[i], b[i]);
            fail();
        }
}

static void fill_sentinel(irb140_model *m) { memset(m, 0xA5, sizeof *m); }

static void test_reference_file(void **state)
{
    (void)state;
    irb140_model ref, m;
    irb140_error err;
    irb140_model_reference(&ref);
    int rc = irb140_model_load(IRB140_MODELS_DIR "/irb140.yaml", &m, &err);
    if (rc) print_error("%s:%d: %s: %s\n", err.file, err.line, err.key, err.message);
    assert_int_equal(rc, IRB140_OK);
    assert_string_equal(m.name, "ABB IRB 140");
    assert_int_equal(m.dof, 6);
    assert_true(m.finalized);
    for (int i = 0; i < 6; ++i) {
        const irb140_link *a = &m.link[i], *b = &ref.link[i];
        /* Angles were converted from degrees: allow the last bit; the rest is as written. */
        const double ga[] = {a->theta_offset, a->alpha, a->q_min, a->q_max, a->qd_max, a->qdd_max};
        const double gb[] = {b->theta_offset, b->alpha, b->q_min, b->q_max, b->qd_max, b->qdd_max};
        assert_rel(ga, gb, 6, 1e-15, "angles");
        const double la[] = {a->d, a->a, a->tau_max, a->slew_max,
                             a->armature, a->viscous, a->coulomb};
        const double lb[] = {b->d, b->a, b->tau_max, b->slew_max,
                             b->armature, b->viscous, b->coulomb};
        assert_rel(la, lb, 7, 1e-15, "lengths/limits");
        assert_rel(&a->body.mass, &b->body.mass, 1, 1e-15, "mass");
        assert_rel(a->body.com, b->body.com, 3, 1e-15, "com");
        assert_rel(a->body.inertia, b->body.inertia, 6, 1e-15, "inertia");
    }
    assert_rel(m.gravity, ref.gravity, 3, 0.0, "gravity");
    assert_true(m.tool_length == 0.0 && m.payload.mass == 0.0);
    /* Derived quantities follow from the above through finalize(). */
    const irb140_model_derived *d = &m.derived, *e = &ref.derived;
    for (int i = 0; i < 6; ++i) {
        test_assert_near_vec(d->h[i], e->h[i], 3, 1e-14, "derived.h");
        test_assert_near_vec(d->inertia[i], e->inertia[i], 6, 1e-14, "derived.inertia");
    }
    test_assert_near_vec(d->mass, e->mass, 6, 1e-14, "derived.mass");
    test_assert_near_vec(d->ca, e->ca, 6, 0.0, "derived.ca"); /* exact 0 for ±90° on both */
    test_assert_near_vec(d->sa, e->sa, 6, 1e-15, "derived.sa");
    /* Spot checks against the reference document itself. */
    assert_near(m.link[2].body.mass, 16.97933464, 0.0);
    assert_near(m.link[2].q_min, -230.0 * TEST_DEG, 1e-15);
    assert_near(m.link[1].theta_offset, TEST_PI / 2, 1e-15);
    assert_near(m.link[5].tau_max, 4.91, 0.0);
    assert_near(m.link[3].body.inertia[4], -6.90193e-06, 0.0);
}

static void test_two_link_file(void **state)
{
    (void)state;
    const double l = 0.45, lc[2] = {0.091, 0.048}, mass[2] = {23.902, 3.880},
                 I[2] = {1.266, 0.093};
    irb140_model m;
    irb140_error err;
    int rc = irb140_model_load(IRB140_MODELS_DIR "/two_link.yaml", &m, &err);
    if (rc) print_error("%s:%d: %s: %s\n", err.file, err.line, err.key, err.message);
    assert_int_equal(rc, IRB140_OK);
    assert_int_equal(m.dof, 2);
    assert_near(m.gravity[0], 9.80665, 0.0);
    assert_true(m.gravity[1] == 0.0 && m.gravity[2] == 0.0);
    for (int i = 0; i < 2; ++i) {
        const irb140_link *k = &m.link[i];
        assert_true(k->theta_offset == 0.0 && k->d == 0.0 && k->alpha == 0.0);
        assert_near(k->a, l, 0.0);
        assert_near(k->body.mass, mass[i], 0.0);
        assert_near(k->body.com[0], lc[i] - l, 1e-15);
        assert_true(k->body.com[1] == 0.0 && k->body.com[2] == 0.0);
        assert_near(k->body.inertia[2], I[i], 0.0);
        /* In the joint frame the COM sits lc_i out along the link, and Izz about the joint
         * axis is the book's m·lc² + I: M22 = m2·lc2² + I2 for the second link. */
        assert_near(m.derived.h[i][0], mass[i] * lc[i], 1e-13);
        assert_near(m.derived.inertia[i][2], mass[i] * lc[i] * lc[i] + I[i], 1e-13);
        assert_true(k->q_min <= -TEST_PI && k->q_max >= TEST_PI);
    }
}

/* save, load, and compare every byte (load starts from a zeroed model, as reference() does). */
static void round_trip(const irb140_model *m, const char *file)
{
    irb140_model back;
    irb140_error err;
    assert_int_equal(irb140_model_save(m, file, &err), IRB140_OK);
    int rc = irb140_model_load(file, &back, &err);
    if (rc) print_error("%s:%d: %s: %s\n", err.file, err.line, err.key, err.message);
    assert_int_equal(rc, IRB140_OK);
    for (int i = 0; i < m->dof; ++i)
        if (memcmp(&m->link[i], &back.link[i], sizeof back.link[i]) != 0) {
            print_error("link %d differs after the round trip\n", i);
            fail();
        }
    assert_memory_equal(m, &back, sizeof back);
}

static void test_round_trip(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    round_trip(&m, "rt_reference.yaml");

    /* Every field non-trivial: payload, drive terms, awkward digits, a subnormal, -0, a name
     * that needs escaping. */
    memset(m.name, 0, sizeof m.name);
    snprintf(m.name, sizeof m.name, "test \"arm\" \\ #1: {a, b}\t\xc3\xa9");
    m.tool_length = 0.1 / 3.0;
    m.gravity[0] = 0.1;
    m.gravity[1] = -0.0;
    m.gravity[2] = -IRB140_G0 * (1.0 + 1e-16);
    m.payload.mass = 2.0 / 3.0;
    m.payload.com[0] = 1e-3 / 7.0;
    m.payload.com[1] = 5e-320;
    m.payload.com[2] = 0.05;
    const double pI[6] = {0.01 / 3.0, 0.02 / 7.0, 0.015 / 11.0, 1e-5 / 3.0, -2e-5 / 9.0, 3e-6};
    memcpy(m.payload.inertia, pI, sizeof pI);
    for (int i = 0; i < m.dof; ++i) {
        m.link[i].armature = (i + 1) * 0.1 / 3.0;
        m.link[i].viscous = 1.0 / (i + 3.0);
        m.link[i].coulomb = TEST_PI * (i + 1);
        m.link[i].q_max += 1e-13 / 3.0;
    }
    assert_int_equal(irb140_model_finalize(&m, NULL), IRB140_OK);
    round_trip(&m, "rt_payload.yaml");
}

static void test_save_errors(void **state)
{
    (void)state;
    irb140_model m;
    irb140_error err;
    irb140_model_reference(&m);
    assert_int_equal(irb140_model_save(&m, "no-such-dir/x.yaml", &err), IRB140_E_IO);
    assert_string_equal(err.file, "no-such-dir/x.yaml");
    assert_non_null(strstr(err.message, strerror(ENOENT)));
    FILE *f = fopen("/dev/full", "w"); /* Linux: every write fails with ENOSPC */
    if (f) {
        fclose(f);
        assert_int_equal(irb140_model_save(&m, "/dev/full", &err), IRB140_E_IO);
        assert_non_null(strstr(err.message, strerror(ENOSPC)));
    }
    assert_int_equal(irb140_model_save(NULL, "x.yaml", &err), IRB140_E_INVAL);
}

/* A valid one-link file, one line per macro, so that a case can swap a line out. */
#define L_FORMAT "format: irb140-model/1\n"   /* 1 */
#define L_GRAVITY "gravity: [0, 0, -9.80665]\n" /* 2 */
#define L_LINKS "links:\n"                      /* 3 */
#define L_DH "  - dh: {d: 0.3, a: 0.1, alpha: -90}\n" /* 4 */
#define L_MASS "    mass: 2.0\n"                /* 5 */
#define L_COM "    com: [0, 0, 0.1]\n"          /* 6 */
#define L_INERTIA "    inertia: {xx: 0.1, yy: 0.1, zz: 0.1, yz: 0, xz: 0, xy: 0}\n" /* 7 */
#define L_LIMITS "    limits: {q_min: -180, q_max: 180, qd_max: 200, qdd_max: 2000, " \
                 "tau_max: 150, slew_max: 1e5}\n" /* 8 */
#define LINK_BODY L_MASS L_COM L_INERTIA L_LIMITS
#define LINK L_DH LINK_BODY
#define HEAD L_FORMAT L_GRAVITY L_LINKS
#define GOOD HEAD LINK

static void test_base_text_is_valid(void **state)
{
    (void)state;
    irb140_model m;
    irb140_error err;
    int rc = irb140_model_load_string(GOOD, sizeof GOOD - 1, "good", &m, &err);
    if (rc) print_error("%d: %s: %s\n", err.line, err.key, err.message);
    assert_int_equal(rc, IRB140_OK);
    assert_int_equal(m.dof, 1);
    assert_near(m.link[0].alpha, -TEST_PI / 2, 1e-15);
    assert_near(m.link[0].qdd_max, 2000 * TEST_DEG, 1e-12);
    assert_near(m.link[0].slew_max, 1e5, 0.0);
    /* The length is honoured: what follows it is not read. */
    const char *longer = GOOD "garbage: [";
    assert_int_equal(irb140_model_load_string(longer, sizeof GOOD - 1, "good", &m, &err), 0);
}

typedef struct bad_case {
    const char *what;
    const char *text; /* NULL: load the missing file "no-such-file.yaml" */
    int code;
    const char *key;
    int line;
    const char *message; /* a substring of err.message */
} bad_case;

static const bad_case bad_cases[] = {
    {"syntax error", L_FORMAT L_GRAVITY "name: a: b\n" L_LINKS LINK, IRB140_E_PARSE, "", 3,
     "YAML syntax error"},
    {"unclosed flow sequence", L_FORMAT "gravity: [0, 0, -9.8\n" L_LINKS LINK, IRB140_E_PARSE,
     "", 3, "did not find expected ',' or ']'"},
    {"invalid UTF-8", L_FORMAT L_GRAVITY "name: \xff\n" L_LINKS LINK, IRB140_E_PARSE, "", 3,
     "invalid leading UTF-8 octet"},
    {"missing file", NULL, IRB140_E_IO, "", 0, "cannot open"},
    {"empty file", "# nothing\n", IRB140_E_PARSE, "", 0, "empty"},
    {"top level not a mapping", "- 1\n", IRB140_E_PARSE, "", 1, "expected a mapping"},
    {"two documents", GOOD "---\n" GOOD, IRB140_E_PARSE, "", 10, "more than one YAML document"},
    {"missing format", L_GRAVITY L_LINKS LINK, IRB140_E_PARSE, "format", 1,
     "missing required key 'format'"},
    {"wrong format", "format: irb140-model/2\n" L_GRAVITY L_LINKS LINK, IRB140_E_PARSE, "format",
     1, "unsupported format 'irb140-model/2'"},
    {"missing mass", HEAD L_DH L_COM L_INERTIA L_LIMITS, IRB140_E_PARSE, "links[0].mass", 4,
     "missing required key 'mass'"},
    {"missing inertia.xy", HEAD L_DH L_MASS L_COM
     "    inertia: {xx: 0.1, yy: 0.1, zz: 0.1, yz: 0, xz: 0}\n" L_LIMITS,
     IRB140_E_PARSE, "links[0].inertia.xy", 7, "missing required key 'xy'"},
    {"missing limits.tau_max", HEAD L_DH L_MASS L_COM L_INERTIA
     "    limits: {q_min: -180, q_max: 180, qd_max: 200, qdd_max: 2000, slew_max: 1e5}\n",
     IRB140_E_PARSE, "links[0].limits.tau_max", 8, "missing required key 'tau_max'"},
    {"missing gravity", L_FORMAT "name: x\n" L_LINKS LINK, IRB140_E_PARSE, "gravity", 1,
     "missing required key 'gravity'"},
    {"missing dh.alpha (block mapping)", HEAD "  - dh:\n      d: 0.3\n      a: 0.1\n" LINK_BODY,
     IRB140_E_PARSE, "links[0].dh.alpha", 5, "missing required key 'alpha'"},
    {"string for a number", HEAD L_DH "    mass: abc\n" L_COM L_INERTIA L_LIMITS, IRB140_E_PARSE,
     "links[0].mass", 5, "expected a number, got 'abc'"},
    {"trailing junk after a number", HEAD L_DH "    mass: 2.0kg\n" L_COM L_INERTIA L_LIMITS,
     IRB140_E_PARSE, "links[0].mass", 5, "expected a number, got '2.0kg'"},
    {"null for a number", HEAD L_DH "    mass:\n" L_COM L_INERTIA L_LIMITS, IRB140_E_PARSE,
     "links[0].mass", 5, "expected a number, got null"},
    {"quoted number", HEAD L_DH "    mass: \"2.0\"\n" L_COM L_INERTIA L_LIMITS, IRB140_E_PARSE,
     "links[0].mass", 5, "quoted string"},
    {"sequence for a number", HEAD L_DH "    mass: [2.0]\n" L_COM L_INERTIA L_LIMITS,
     IRB140_E_PARSE, "links[0].mass", 5, "expected a number, got a sequence"},
    {"com of 2 numbers", HEAD L_DH L_MASS "    com: [0, 0]\n" L_INERTIA L_LIMITS, IRB140_E_PARSE,
     "links[0].com", 6, "expected a sequence of 3 numbers"},
    {"mapping for gravity", L_FORMAT "gravity: {x: 0, y: 0, z: -9.8}\n" L_LINKS LINK,
     IRB140_E_PARSE, "gravity", 2, "expected a sequence of 3 numbers"},
    {"nan", HEAD L_DH "    mass: nan\n" L_COM L_INERTIA L_LIMITS, IRB140_E_PARSE,
     "links[0].mass", 5, "value nan is not a finite number"},
    {".inf in a vector", L_FORMAT "gravity: [0, 0, -.Inf]\n" L_LINKS LINK, IRB140_E_PARSE,
     "gravity[2]", 2, "value -.Inf is not a finite number"},
    {"overflow", HEAD L_DH L_MASS L_COM L_INERTIA
     "    limits: {q_min: -180, q_max: 180, qd_max: 1e999, qdd_max: 2000, tau_max: 150, "
     "slew_max: 1e5}\n",
     IRB140_E_PARSE, "links[0].limits.qd_max", 8, "not a finite number"},
    {"bad angle_unit", L_FORMAT "angle_unit: grad\n" L_GRAVITY L_LINKS LINK, IRB140_E_PARSE,
     "angle_unit", 2, "expected 'deg' or 'rad'"},
    {"link not a mapping", HEAD "  - 1\n", IRB140_E_PARSE, "links[0]", 4, "expected a mapping"},
    {"negative mass", HEAD L_DH "    mass: -2.0\n" L_COM L_INERTIA L_LIMITS, IRB140_E_MODEL,
     "links[0].mass", 5, "negative"},
    {"inertia not positive definite", HEAD L_DH L_MASS L_COM
     "    inertia: {xx: 0.1, yy: 0.1, zz: 0.1, yz: 0, xz: 0, xy: 0.2}\n" L_LIMITS,
     IRB140_E_MODEL, "links[0].inertia", 7, "not positive definite"},
    {"triangle inequality", HEAD L_DH L_MASS L_COM
     "    inertia: {xx: 1, yy: 1, zz: 3, yz: 0, xz: 0, xy: 0}\n" L_LIMITS,
     IRB140_E_MODEL, "links[0].inertia", 7, "triangle inequality"},
    {"inverted limits", HEAD L_DH L_MASS L_COM L_INERTIA
     "    limits: {q_min: 90, q_max: -90, qd_max: 200, qdd_max: 2000, tau_max: 150, "
     "slew_max: 1e5}\n",
     IRB140_E_MODEL, "links[0].limits.q_max", 8, "inverted"},
    {"zero qd_max (block mapping)", HEAD L_DH L_MASS L_COM L_INERTIA
     "    limits:\n      q_min: -180\n      q_max: 180\n      qd_max: 0\n      qdd_max: 2000\n"
     "      tau_max: 150\n      slew_max: 1e5\n",
     IRB140_E_MODEL, "links[0].limits.qd_max", 11, "must be positive"},
    {"negative tool_length", L_FORMAT L_GRAVITY "tool_length: -0.1\n" L_LINKS LINK,
     IRB140_E_MODEL, "tool_length", 3, "must not be negative"},
    {"payload inertia not positive definite", L_FORMAT L_GRAVITY
     "payload:\n  mass: 1\n  com: [0, 0, 0]\n"
     "  inertia: {xx: 0, yy: 0, zz: 0, yz: 0, xz: 0, xy: 0}\n"
     L_LINKS LINK,
     IRB140_E_MODEL, "payload.inertia", 6, "not positive definite"},
    {"payload negative mass", L_FORMAT L_GRAVITY
     "payload:\n  mass: -3\n  com: [0, 0, 0.1]\n"
     "  inertia: {xx: 0.01, yy: 0.01, zz: 0.01, yz: 0, xz: 0, xy: 0}\n"
     L_LINKS LINK,
     IRB140_E_MODEL, "payload.mass", 4, "mass -3 kg is negative"},
    {"payload triangle inequality", L_FORMAT L_GRAVITY
     "payload:\n  mass: 3\n  com: [0, 0, 0.1]\n"
     "  inertia: {xx: 0.01, yy: 0.01, zz: 0.03, yz: 0, xz: 0, xy: 0}\n"
     L_LINKS LINK,
     IRB140_E_MODEL, "payload.inertia", 6, "triangle inequality"},
    {"0 links", L_FORMAT L_GRAVITY "links: []\n", IRB140_E_MODEL, "links", 3, "0 links given"},
    {"7 links", HEAD LINK LINK LINK LINK LINK LINK LINK, IRB140_E_MODEL, "links", 3,
     "7 links given"},
    {"unknown key", HEAD L_DH "    mas: 2.0\n" L_COM L_INERTIA L_LIMITS, IRB140_E_PARSE,
     "links[0].mas", 5, "unknown key 'mas'"},
    {"unknown top-level key", L_FORMAT "gravty: [0, 0, -9.8]\n" L_GRAVITY L_LINKS LINK,
     IRB140_E_PARSE, "gravty", 2, "unknown key 'gravty'"},
    {"duplicate key", HEAD L_DH L_MASS L_MASS L_COM L_INERTIA L_LIMITS, IRB140_E_PARSE,
     "links[0].mass", 6, "duplicate key 'mass'"},
    {"negative armature", HEAD LINK "    drive: {armature: -1}\n", IRB140_E_MODEL,
     "links[0].drive.armature", 9, "must not be negative"},
    {"error in the second link", HEAD LINK L_DH L_MASS L_COM L_INERTIA
     "    limits: {q_min: -180, q_max: 180, qd_max: 200, qdd_max: 2000, tau_max: 0, "
     "slew_max: 1e5}\n",
     IRB140_E_MODEL, "links[1].limits.tau_max", 13, "torque limit"},
};

static void test_bad_files(void **state)
{
    (void)state;
    int failures = 0;
    for (size_t k = 0; k < sizeof bad_cases / sizeof bad_cases[0]; ++k) {
        const bad_case *c = &bad_cases[k];
        const char *path = c->text ? test_write_file("bad.yaml", c->text) : "no-such-file.yaml";
        irb140_model m, sentinel;
        irb140_error err;
        fill_sentinel(&m);
        fill_sentinel(&sentinel);
        const int rc = irb140_model_load(path, &m, &err);
        char text[600];
        irb140_error_format(&err, text, sizeof text);
        const int ok = rc == c->code && err.code == c->code && !strcmp(err.key, c->key) &&
                       err.line == c->line && strstr(err.message, c->message) &&
                       !strcmp(err.file, path) && !memcmp(&m, &sentinel, sizeof m);
        if (!ok) {
            print_error("case '%s': got rc %d, key '%s', line %d: %s\n"
                        "   wanted rc %d, key '%s', line %d, message with '%s'%s\n",
                        c->what, rc, err.key, err.line, text, c->code, c->key, c->line,
                        c->message, memcmp(&m, &sentinel, sizeof m) ? "; output changed!" : "");
            ++failures;
        }
    }
    assert_int_equal(failures, 0);
}

/* A payload file (docs/model-file.md, "Payload file"): its values as written, a bit-exact
 * round trip, the comment lines, and each kind of bad file with its key, line and reason. */
static void test_payload_file(void **state)
{
    (void)state;
    static const char text[] = "# a 3 kg tool\nformat: irb140-payload/1\nmass: 3\ncom: [0.04, 0.02, 0.1]\n"
                               "inertia: {xx: 0.012, yy: 0.01, zz: 0.008, yz: 0.0005, xz: 0, xy: 0.001}\n";
    irb140_inertial p, back;
    irb140_error err;
    assert_int_equal(irb140_payload_load(test_write_file("p.yaml", text), &p, &err), IRB140_OK);
    const double want[10] = {3, 0.04, 0.02, 0.1, 0.012, 0.01, 0.008, 0.0005, 0, 0.001};
    const double got[10] = {p.mass, p.com[0], p.com[1], p.com[2], p.inertia[0], p.inertia[1],
                            p.inertia[2], p.inertia[3], p.inertia[4], p.inertia[5]};
    assert_memory_equal(got, want, sizeof want);
    p.com[0] = 1e-3 / 7.0; /* awkward digits */
    const char *path = test_write_file("p2.yaml", "");
    assert_int_equal(irb140_payload_save(&p, "line one\nline two", path, &err), IRB140_OK);
    assert_int_equal(irb140_payload_load(path, &back, &err), IRB140_OK);
    assert_memory_equal(&p, &back, sizeof p);
    FILE *f = fopen(path, "r");
    char line[200] = "";
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    assert_string_equal(line, "# line one\n");
    static const struct {
        const char *text, *key, *message;
        int code, line;
    } bad[] = {
        {"format: irb140-payload/1\nmass: -1\ncom: [0, 0, 0]\ninertia: {xx: 1, yy: 1, zz: 1, yz: 0, xz: 0, xy: 0}\n",
         "mass", "mass -1 kg is negative", IRB140_E_MODEL, 2},
        {"format: irb140-payload/1\nmass: 1\ncom: [0, 0, 0]\ninertia: {xx: 1, yy: 1, zz: 1, yz: 0, xz: 0, xy: 2}\n",
         "inertia", "not positive definite", IRB140_E_MODEL, 4},
        {"format: irb140-payload/1\nmass: 1\ncom: [0, 0, 0]\ninertia: {xx: 1, yy: 1, zz: 3, yz: 0, xz: 0, xy: 0}\n",
         "inertia", "triangle inequality", IRB140_E_MODEL, 4},
        {"format: irb140-model/1\nmass: 1\ncom: [0, 0, 0]\ninertia: {xx: 1, yy: 1, zz: 1, yz: 0, xz: 0, xy: 0}\n",
         "format", "expected 'irb140-payload/1'", IRB140_E_PARSE, 1},
        {"format: irb140-payload/1\nmass: 1\ninertia: {xx: 1, yy: 1, zz: 1, yz: 0, xz: 0, xy: 0}\n", "com",
         "missing required key 'com'", IRB140_E_PARSE, 1},
        {"format: irb140-payload/1\nmass: 1\ncom: [0, 0]\ninertia: {xx: 1, yy: 1, zz: 1, yz: 0, xz: 0, xy: 0}\n",
         "com", "expected a sequence of 3 numbers", IRB140_E_PARSE, 3},
        {"format: irb140-payload/1\nmass: 1\ncom: [0, 0, 0]\ninertia: {xx: 1, yy: 1, zz: 1, yz: 0, xz: 0, xy: 0}\n"
         "density: 3\n", "density", "unknown key 'density'", IRB140_E_PARSE, 5},
    };
    int failures = 0;
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        irb140_inertial q, sentinel;
        memset(&q, 0xA5, sizeof q);
        memset(&sentinel, 0xA5, sizeof sentinel);
        const char *bp = test_write_file("bad-payload.yaml", bad[k].text);
        const int rc = irb140_payload_load(bp, &q, &err);
        if (rc != bad[k].code || strcmp(err.key, bad[k].key) || err.line != bad[k].line ||
            !strstr(err.message, bad[k].message) || strcmp(err.file, bp) || memcmp(&q, &sentinel, sizeof q)) {
            print_error("payload case %zu: rc %d key '%s' line %d: %s\n", k, rc, err.key, err.line, err.message);
            ++failures;
        }
    }
    assert_int_equal(failures, 0);
    assert_int_equal(irb140_payload_load("no/such/payload.yaml", &p, &err), IRB140_E_IO);
}

/* The formatted error leads with file:line:col, so that editors can jump there. */
static void test_error_format(void **state)
{
    (void)state;
    irb140_model m;
    irb140_error err;
    const char *text = HEAD L_DH "    mass: abc\n" L_COM L_INERTIA L_LIMITS;
    assert_int_equal(irb140_model_load_string(text, strlen(text), "arm.yaml", &m, &err),
                     IRB140_E_PARSE);
    char buf[512];
    irb140_error_format(&err, buf, sizeof buf);
    assert_string_equal(buf, "arm.yaml:5:11: links[0].mass: expected a number, got 'abc' "
                             "(file is not well-formed)");
}

static void test_load_string_edges(void **state)
{
    (void)state;
    irb140_model m, sentinel;
    irb140_error err;
    fill_sentinel(&m);
    fill_sentinel(&sentinel);
    assert_int_equal(irb140_model_load_string(NULL, 10, "x", &m, &err), IRB140_E_INVAL);
    assert_true(err.message[0] != '\0');
    assert_int_equal(irb140_model_load_string("", 0, "x", &m, &err), IRB140_E_PARSE);
    assert_non_null(strstr(err.message, "empty"));
    assert_string_equal(err.file, "x");
    assert_memory_equal(&m, &sentinel, sizeof m);
    /* err and name may be NULL. */
    assert_int_equal(irb140_model_load_string("x: [", 4, NULL, &m, NULL), IRB140_E_PARSE);
    assert_int_equal(irb140_model_load_string(GOOD, sizeof GOOD - 1, "x", NULL, &err),
                     IRB140_E_INVAL);
    assert_int_equal(irb140_model_load(NULL, &m, &err), IRB140_E_INVAL);
    assert_memory_equal(&m, &sentinel, sizeof m);
    /* A directory opens but cannot be read: an I/O error, not a YAML one. */
    assert_int_equal(irb140_model_load(".", &m, &err), IRB140_E_IO);
    assert_memory_equal(&m, &sentinel, sizeof m);
}

/* Key order is free and angle_unit applies to the whole file wherever it stands. */
static void test_angle_unit_anywhere(void **state)
{
    (void)state;
    irb140_model deg, rad;
    irb140_error err;
    const char *text = L_LINKS
        "  - limits: {q_min: -3.0, q_max: 1.5, qd_max: 2.0, qdd_max: 20, tau_max: 150, "
        "slew_max: 1e5}\n"
        "    inertia: {xx: 0.1, yy: 0.1, zz: 0.1, yz: 0, xz: 0, xy: 0}\n"
        "    com: [0, 0, 0.1]\n    mass: 2.0\n"
        "    dh: {alpha: 0.5, a: 0.1, d: 0.3, theta_offset: -0.25}\n"
        L_GRAVITY "angle_unit: rad\n" L_FORMAT;
    assert_int_equal(irb140_model_load_string(text, strlen(text), "rad", &rad, &err), IRB140_OK);
    assert_near(rad.link[0].alpha, 0.5, 0.0);
    assert_near(rad.link[0].theta_offset, -0.25, 0.0);
    assert_near(rad.link[0].q_min, -3.0, 0.0);
    assert_near(rad.link[0].qd_max, 2.0, 0.0);
    assert_near(rad.link[0].tau_max, 150, 0.0);
    assert_int_equal(irb140_model_load_string(GOOD, sizeof GOOD - 1, "deg", &deg, &err),
                     IRB140_OK);
    assert_near(deg.link[0].q_min, -TEST_PI, 1e-15);
    assert_near(deg.link[0].tau_max, 150, 0.0); /* torques are never angles */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_file),
        cmocka_unit_test(test_two_link_file),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_save_errors),
        cmocka_unit_test(test_base_text_is_valid),
        cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_payload_file),
        cmocka_unit_test(test_error_format),
        cmocka_unit_test(test_load_string_edges),
        cmocka_unit_test(test_angle_unit_anywhere),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
