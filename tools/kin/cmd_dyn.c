/* irb140-kin dyn: τ = RNEA(q, q̇, q̈), M(q), C(q, q̇)q̇, G(q) at a state. */
#include <string.h>
#include "cli_common.h"

static void print_vec(const char *name, const double *x, int n, const char *unit)
{
    printf("%-4s", name);
    for (int i = 0; i < n; ++i) printf(" %14.9f", x[i]);
    printf("   [%s]\n", unit);
}

int cmd_dyn(const kin_options *opt, int argc, char **argv)
{
    irb140_model m;
    if (kin_load_model(opt, &m)) return 1;
    const int n = m.dof;
    double in[IRB140_MAX_DOF], q[IRB140_MAX_DOF], qd[IRB140_MAX_DOF] = {0}, qdd[IRB140_MAX_DOF] = {0};
    if (kin_parse_numbers(argc, argv, n, "joint", in)) return 2;
    if (opt->qd && kin_parse_list(opt->qd, n, "qd", qd)) return 2;
    if (opt->qdd && kin_parse_list(opt->qdd, n, "qdd", qdd)) return 2;
    for (int i = 0; i < n; ++i) {
        q[i] = kin_angle_in(opt, in[i]);
        qd[i] = kin_angle_in(opt, qd[i]);
        qdd[i] = kin_angle_in(opt, qdd[i]);
    }
    irb140_data d;
    double tau[IRB140_MAX_DOF], M[IRB140_MAX_DOF * IRB140_MAX_DOF], c[IRB140_MAX_DOF], g[IRB140_MAX_DOF];
    double T, V;
    int rc = irb140_rnea(&m, &d, q, qd, qdd, tau);
    if (!rc) rc = irb140_crba(&m, &d, q, M);
    if (!rc) rc = irb140_coriolis(&m, &d, q, qd, c);
    if (!rc) rc = irb140_gravity(&m, &d, q, g);
    if (!rc) rc = irb140_energy(&m, &d, q, qd, &T, &V);
    if (rc) {
        fprintf(stderr, "irb140-kin: dyn: %s\n", irb140_strerror(rc));
        return 1;
    }
    print_vec("tau", tau, n, "N*m, RNEA(q, qd, qdd)");
    print_vec("G", g, n, "N*m");
    print_vec("Cqd", c, n, "N*m");
    kin_print_matrix("M [kg*m^2]", M, n, n);
    printf("kinetic %.9f J  potential %.9f J\n", T, V);
    return 0;
}
