/* Prints the library's online jerk-limited moves for tests/online/test_online_ruckig.py.
 *
 * Usage: irb140-online-dump CASES OUT
 * CASES (text), per case: n dt, then n lines "p0 v0 a0 pf v_max a_max j_max".
 * OUT (binary, float64 little-endian), per case: rc, T, then t_min of each joint, then
 * floor(T/dt) + 2 samples at t = k·dt (the last at T + dt), each n × (p, v, a).
 * A refused case has rc < 0 and nothing after T = 0 and the n t_min = 0.
 */
#include <math.h>
#include <stdio.h>

#include "irb140/trajectory/online_move.h"

static int one_case(FILE *in, FILE *out)
{
    int n;
    double dt, p0[IRB140_MAX_DOF], v0[IRB140_MAX_DOF], a0[IRB140_MAX_DOF], pf[IRB140_MAX_DOF];
    irb140_online_limits lim[IRB140_MAX_DOF];
    if (fscanf(in, "%d %lf", &n, &dt) != 2) return 1;
    if (n < 1 || n > IRB140_MAX_DOF || !(dt > 0.0)) return -1;
    for (int i = 0; i < n; i++)
        if (fscanf(in, "%lf %lf %lf %lf %lf %lf %lf", &p0[i], &v0[i], &a0[i], &pf[i], &lim[i].v_max,
                   &lim[i].a_max, &lim[i].j_max) != 7)
            return -1;
    irb140_online_move m;
    irb140_error err = {0};
    const int rc = irb140_online_move_plan(&m, n, p0, v0, a0, pf, lim, &err);
    double head[2 + IRB140_MAX_DOF] = {rc, rc ? 0.0 : m.T};
    for (int i = 0; i < n; i++) head[2 + i] = rc ? 0.0 : m.prof[i].t_min;
    fwrite(head, sizeof(double), 2 + (size_t)n, out);
    if (rc) {
        fprintf(stderr, "refused: %s: %s\n", err.key, err.message);
        return 0;
    }
    const long ns = (long)floor(m.T / dt) + 2;
    for (long k = 0; k < ns; k++) {
        double p[IRB140_MAX_DOF], v[IRB140_MAX_DOF], a[IRB140_MAX_DOF], row[3 * IRB140_MAX_DOF];
        irb140_online_move_eval(&m, k * dt, p, v, a);
        for (int i = 0; i < n; i++) {
            row[3 * i] = p[i];
            row[3 * i + 1] = v[i];
            row[3 * i + 2] = a[i];
        }
        fwrite(row, sizeof(double), 3 * (size_t)n, out);
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s CASES OUT\n", argv[0]);
        return 2;
    }
    FILE *in = fopen(argv[1], "r"), *out = fopen(argv[2], "wb");
    if (!in || !out) {
        perror("irb140-online-dump");
        return 2;
    }
    int rc;
    while ((rc = one_case(in, out)) == 0) {
    }
    fclose(in);
    if (fclose(out) != 0) return 2;
    if (rc < 0) fprintf(stderr, "irb140-online-dump: malformed case\n");
    return rc < 0 ? 1 : 0;
}
