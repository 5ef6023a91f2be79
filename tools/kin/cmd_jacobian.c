/* irb140-kin jacobian: geometric 6×n and pose-vector 7×n Jacobians at a configuration. */
#include "cli_common.h"

int cmd_jacobian(const kin_options *opt, int argc, char **argv)
{
    irb140_model m;
    if (kin_load_model(opt, &m)) return 1;
    double in[IRB140_MAX_DOF], q[IRB140_MAX_DOF];
    if (kin_parse_numbers(argc, argv, m.dof, "joint", in)) return 2;
    for (int i = 0; i < m.dof; ++i) q[i] = kin_angle_in(opt, in[i]);
    irb140_data d;
    double J[6 * IRB140_MAX_DOF], Jp[7 * IRB140_MAX_DOF];
    int rc = irb140_jacobian(&m, &d, q, J);
    if (!rc) rc = irb140_pose_jacobian(&m, &d, q, NULL, Jp, NULL);
    if (rc) {
        fprintf(stderr, "irb140-kin: jacobian: %s\n", irb140_strerror(rc));
        return 1;
    }
    kin_print_matrix("J, rows vx vy vz wx wy wz [m/rad; 1]", J, 6, m.dof);
    kin_print_matrix("Jp, rows x y z a b c d", Jp, 7, m.dof);
    return 0;
}
