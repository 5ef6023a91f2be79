/*
 * A fixed loop for instruction counts under callgrind (docs/performance.md, "Limits per
 * function"): `reps` passes of one function over 1024 random states (bench-core's ranges),
 * single form or batched. Timing is bench-core's and bench-batch-simd's job, not this one's.
 *   valgrind --tool=callgrind build/bench/bench-count rnea 10          # then callgrind_annotate
 *   valgrind --tool=callgrind --dump-instr=yes --compress-pos=no --compress-strings=no \
 *       --callgrind-out-file=cg.out build/bench/bench-count rnea_batch 10
 *   scripts/callgrind-flops.py cg.out build/bench/bench-count rnea_avx2 10240
 * Functions: fk rnea crba aba fk_batch rnea_batch crba_batch aba_batch.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "irb140/irb140.h"

#define S 1024
static double q[S * 6], qd[S * 6], qdd[S * 6], out[S * 36];
static irb140_transform T[S];

int main(int argc, char **argv)
{
    const char *w = argc > 1 ? argv[1] : "fk";
    const int reps = argc > 2 ? atoi(argv[2]) : 10;
    static irb140_model m;
    static irb140_data d;
    static irb140_batch_data b;
    irb140_model_reference(&m);
    irb140_data_init(&d);
    irb140_batch_data_init(&b);
    unsigned long long s = 42;
    for (int i = 0; i < S * 6; ++i) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        const double u = (double)(s >> 11) / 9007199254740992.0;
        const int j = i % 6;
        q[i] = m.link[j].q_min + (m.link[j].q_max - m.link[j].q_min) * u;
        qd[i] = 4 * u - 2;
        qdd[i] = 10 * u - 5;
    }
    double acc = 0;
    for (int r = 0; r < reps; ++r) {
        if (!strcmp(w, "fk")) for (int k = 0; k < S; ++k) { irb140_fk(&m, &d, q + 6 * k, NULL); acc += d.tool.p[0]; }
        else if (!strcmp(w, "rnea")) for (int k = 0; k < S; ++k) irb140_rnea(&m, &d, q + 6 * k, qd + 6 * k, qdd + 6 * k, out + 6 * k);
        else if (!strcmp(w, "crba")) for (int k = 0; k < S; ++k) irb140_crba(&m, &d, q + 6 * k, out + 36 * k);
        else if (!strcmp(w, "aba")) for (int k = 0; k < S; ++k) irb140_aba(&m, &d, q + 6 * k, qd + 6 * k, qdd + 6 * k, out + 6 * k);
        else if (!strcmp(w, "fk_batch")) irb140_fk_batch(&m, &b, S, q, T, NULL);
        else if (!strcmp(w, "rnea_batch")) irb140_rnea_batch(&m, &b, S, q, qd, qdd, out, NULL);
        else if (!strcmp(w, "crba_batch")) irb140_crba_batch(&m, &b, S, q, out, NULL);
        else if (!strcmp(w, "aba_batch")) irb140_aba_batch(&m, &b, S, q, qd, qdd, out, NULL);
        else {
            fprintf(stderr, "bench-count: unknown function '%s' (fk rnea crba aba, or one of them with _batch)\n", w);
            return 2;
        }
    }
    printf("%s x %d x %d states: checksum %g\n", w, reps, S, acc + out[7] + T[3].p[0]);
    return 0;
}
