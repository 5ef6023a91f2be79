/* irb140-kin ik: TCP pose → every closed-form solution with its configuration. */
#include <string.h>
#include "cli_common.h"

int cmd_ik(const kin_options *opt, int argc, char **argv)
{
    irb140_model m;
    if (kin_load_model(opt, &m)) return 1;
    double pose[7], seed[IRB140_MAX_DOF];
    if (kin_parse_numbers(argc, argv, 7, "pose", pose)) return 2;
    irb140_ik_options o;
    memset(&o, 0, sizeof o);
    o.keep_out_of_limits = opt->all;
    o.polish = 1;
    if (opt->seed) {
        if (kin_parse_list(opt->seed, m.dof, "seed", seed)) return 2;
        for (int i = 0; i < m.dof; ++i) seed[i] = kin_angle_in(opt, seed[i]);
        o.seed = seed;
    }
    irb140_ik_result res;
    int rc = irb140_ik_pose(&m, pose, &o, &res);
    if (rc == IRB140_E_UNREACHABLE) {
        fprintf(stderr, "irb140-kin: ik: pose (%.4f, %.4f, %.4f) m is out of reach\n", pose[0], pose[1], pose[2]);
        return 1;
    }
    if (rc == IRB140_E_JOINT_LIMIT) {
        fprintf(stderr, "irb140-kin: ik: %d solutions exist, none inside the joint limits (use --all to list them)\n",
                res.count_unfiltered);
        return 1;
    }
    if (rc) {
        fprintf(stderr, "irb140-kin: ik: %s\n", irb140_strerror(rc));
        return 1;
    }
    printf("%d solutions (%d before joint-limit filtering)%s\n", res.count, res.count_unfiltered,
           res.singular ? ", singular configuration" : "");
    for (int s = 0; s < res.count; ++s) {
        const irb140_ik_solution *sol = &res.sol[s];
        printf("%d q", s + 1);
        for (int i = 0; i < m.dof; ++i) printf(" %9.4f", kin_angle_out(opt, sol->q[i]));
        printf(" %s  ", kin_angle_unit(opt));
        kin_print_config(sol);
        printf("  err %.1e m %.1e rad\n", sol->position_error, sol->orientation_error);
    }
    return 0;
}
