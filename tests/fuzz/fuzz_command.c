/* libFuzzer: the executive's command handler: irb140_msg_command_t_decode on the raw bytes,
   then rt_bridge_validate_command (rt/lcm_bridge.c), as on_command does. An accepted command
   must carry only finite gains.
   The generated decoder mallocs a string's length field before checking it against the
   buffer (lcm_coretypes.h, __string_decode_array): a negative length makes it memcpy through
   a NULL pointer (irb140-rt dies of SIGSEGV on one 267-byte datagram), a huge one leaks.
   command_bytes_sane() is the guard proposed for rt/lcm_bridge.c's on_command
   (docs/reliability.md); build with -DFUZZ_UNGUARDED to fuzz the decoder as it is called today. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include "lcm_bridge.h"

static int command_bytes_sane(const unsigned char *d, size_t n)
{
    enum { HEAD = 8 + 8 + 4 + 1, TAIL = 1 + 5 * 6 * 8 }; /* hash utime seq kind | controller, 5 × double[6] */
    if (n < HEAD + 4 + 1 + TAIL || n > 4096) return 0;
    const int32_t len = (int32_t)((uint32_t)d[HEAD] << 24 | (uint32_t)d[HEAD + 1] << 16 | (uint32_t)d[HEAD + 2] << 8 |
                                  (uint32_t)d[HEAD + 3]);
    return len >= 1 && (size_t)len <= n - (HEAD + 4) - TAIL;
}

int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)
{
#ifndef FUZZ_UNGUARDED
    if (!command_bytes_sane(d, n)) return 0;
#endif
    static irb140_model model;
    static irb140_controller_config cfg[4];
    static int ready;
    if (!ready) {
        irb140_model_reference(&model);
        irb140_controller_config_ctc(&cfg[IRB140_CTRL_CTC], &model, 100.0);
        irb140_controller_config_pid_thesis(&cfg[IRB140_CTRL_PID], &model);
        irb140_controller_config_pdg(&cfg[IRB140_CTRL_PDG], &model, NULL, NULL);
        ready = 1;
    }
    irb140_msg_command_t msg;
    memset(&msg, 0, sizeof msg);
    int used = irb140_msg_command_t_decode(d, 0, (int)n, &msg);
    if (used < 0) { /* a decode that failed after the string keeps it: free it, as the bridge does */
        irb140_msg_command_t_decode_cleanup(&msg);
        return 0;
    }
    rt_exec_command cmd;
    char reason[200];
    if (rt_bridge_validate_command(&msg, &model, cfg, &cmd, reason, sizeof reason) == 0) {
        if (cmd.kind < RT_EXEC_CMD_ACTIVATE || cmd.kind > RT_EXEC_CMD_STOP) __builtin_trap();
#ifdef FUZZ_STRICT
        /* What validation should also guarantee (docs/reliability.md, open findings): today
           omega = 1e-300 passes "(0, 2000]" and gives kp = omega² = 0, and a denormal kp or kd
           makes the PID anti-windup gain ki/kp or sqrt(ki/kd) infinite. */
        if (cmd.kind == RT_EXEC_CMD_SET_GAINS)
            for (int i = 0; i < model.dof; ++i)
                if (!isfinite(cmd.cfg.kp[i]) || !isfinite(cmd.cfg.kd[i]) || !isfinite(cmd.cfg.ki[i]) ||
                    !isfinite(cmd.cfg.kaw[i]) || !(cmd.cfg.kp[i] > 0))
                    __builtin_trap();
#endif
    }
    irb140_msg_command_t_decode_cleanup(&msg);
    return 0;
}
