/*
 * irb140-rt's command line: the options, their defaults and their checks (rt/main.c uses
 * them; docs/executive.md lists them).
 */
#ifndef IRB140_RT_OPTIONS_H
#define IRB140_RT_OPTIONS_H

typedef struct rt_options {
    const char *bus, *model, *payload, *drives, *profile, *program, *lcm, *log, *user;
    int controller, waits, priority, cpu, lockstep, activate, start, exit_when_done, telemetry_every, quiet;
    int missing_limit, ignore_busload, cpu_latency;
    const char *bus_file, *mode;                   /* the CiA 301/402 master's network (canopen_setup.h); NULL: built in */
    int private_protocol;
    int controller_given;                          /* --controller was on the command line */
    const char *feedforward;                       /* --feedforward TERMS (CSP, CSV)       */                          /* --private-protocol: the former drive protocol, not CANopen */
    int lockstep_guard_ms, verbose_boot;
    double nominal_bitrate, data_bitrate;          /* bit/s */
    double omega, rate, duration, stats_hz, wake_early_us;
} rt_options;

/*
 * Parse argv into *o. Returns 0; 1 after printing the usage for --help (exit 0); -1 after
 * printing "irb140-rt: <option>: <why>" for a bad command line (exit 2).
 */
int rt_options_parse(int argc, char **argv, rt_options *o);

#endif
