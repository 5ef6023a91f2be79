/*
 * From an executive's LCM log: every controller switch, the torque step across it against
 * the ordinary cycle-to-cycle steps just before it. A switch to the PID must be bumpless:
 * its step no larger than 3× the largest of the 100 steps before (plus 1 mN·m).
 * Usage: switch_check LOG   (exit 0: bumpless, 1: a bump, 2: no switch found or bad log)
 */
#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "irb140_msg_controller_state_t.h"

#define HISTORY 100

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: switch_check LOG\n");
        return 2;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(argv[1], "r");
    if (!log) {
        perror("switch_check: lcm_eventlog_create");
        return 2;
    }
    double prev[6] = {0}, steps[HISTORY] = {0};
    int have_prev = 0, prev_ctrl = 0, n_steps = 0, switches = 0, bumps = 0;
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log))) {
        if (strcmp(ev->channel, "IRB140_CONTROLLER_STATE") == 0) {
            irb140_msg_controller_state_t m;
            if (irb140_msg_controller_state_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
                double step = 0.0;
                for (int i = 0; i < 6; ++i) step = fmax(step, fabs(m.tau_cmd[i] - prev[i]));
                if (have_prev && m.controller != prev_ctrl) {
                    double before = 0.0;
                    for (int k = 0; k < n_steps && k < HISTORY; ++k) before = fmax(before, steps[k]);
                    const int to_pid = m.controller == 2;
                    const int bump = to_pid && step > 3.0 * before + 1e-3;
                    printf("switch %d -> %d at cycle %lld: torque step %.4f N*m, largest of the %d steps before %.4f N*m%s\n",
                           prev_ctrl, m.controller, (long long)m.cycle, step, n_steps < HISTORY ? n_steps : HISTORY,
                           before, bump ? "  BUMP" : "");
                    bumps += bump;
                    ++switches;
                } else if (have_prev) {
                    steps[n_steps++ % HISTORY] = step;
                }
                memcpy(prev, m.tau_cmd, sizeof prev);
                prev_ctrl = m.controller;
                have_prev = 1;
                irb140_msg_controller_state_t_decode_cleanup(&m);
            }
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    if (!switches) {
        fprintf(stderr, "switch_check: no controller switch in %s\n", argv[1]);
        return 2;
    }
    return bumps ? 1 : 0;
}
