/* irb140-kin fk: joint angles → TCP pose, transform, configuration. */
#include "cli_common.h"

int cmd_fk(const kin_options *opt, int argc, char **argv)
{
    irb140_model m;
    if (kin_load_model(opt, &m)) return 1;
    double in[IRB140_MAX_DOF], q[IRB140_MAX_DOF], pose[7];
    if (kin_parse_numbers(argc, argv, m.dof, "joint", in)) return 2;
    for (int i = 0; i < m.dof; ++i) q[i] = kin_angle_in(opt, in[i]);
    irb140_data d;
    int rc = irb140_fk_pose(&m, &d, q, pose);
    if (rc) {
        fprintf(stderr, "irb140-kin: fk: %s\n", irb140_strerror(rc));
        return 1;
    }
    printf("model %s, tool_length %.6g m\n", m.name, m.tool_length);
    printf("pose %15.9f %15.9f %15.9f %15.9f %15.9f %15.9f %15.9f   [x y z (m) a b c d]\n", pose[0], pose[1],
           pose[2], pose[3], pose[4], pose[5], pose[6]);
    const irb140_transform *T = &d.tool;
    printf("T =\n");
    for (int r = 0; r < 3; ++r)
        printf("  %13.9f %13.9f %13.9f %13.9f\n", T->R[3 * r], T->R[3 * r + 1], T->R[3 * r + 2], T->p[r]);
    printf("  %13.9f %13.9f %13.9f %13.9f\n", 0.0, 0.0, 0.0, 1.0);
    for (int i = 0; i < m.dof; ++i)
        if (q[i] < m.link[i].q_min || q[i] > m.link[i].q_max)
            printf("warning: joint %d at %.4f %s is outside its range [%.4f, %.4f]\n", i + 1, in[i],
                   kin_angle_unit(opt), kin_angle_out(opt, m.link[i].q_min), kin_angle_out(opt, m.link[i].q_max));
    if (m.dof == 6) {
        irb140_ik_solution cfg;
        if (irb140_ik_configuration(&m, q, &cfg) == 0) {
            printf("configuration ");
            kin_print_config(&cfg);
            printf("\n");
        }
    }
    return 0;
}
