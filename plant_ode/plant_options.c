/* irb140-plant's command line (plant_options.h). */
#define _GNU_SOURCE
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "irb140/can/can.h"
#include "drive_node402.h"
#include "plant_options.h"
#include "plant_sim.h"
#include "truth_lcm.h"

#ifndef PLANT_DEFAULT_MODEL
#define PLANT_DEFAULT_MODEL "models/irb140.yaml"
#endif
#ifndef PLANT_DEFAULT_DRIVES
#define PLANT_DEFAULT_DRIVES "models/irb140-drives.yaml"
#endif

static void usage(FILE *f)
{
    fprintf(f,
            "usage: irb140-plant [options]\n"
            "The drives are CiA 301/402 slaves of a CANopen network: by default the arm's, built in\n"
            "(models/irb140-bus.yaml: three buses udp://239.255.40.1:47000, 47001, 47002).\n"
            "      --bus-file FILE   the network of FILE instead (irb140-bus/1, docs/can-protocol.md)\n"
            "  -b, --bus SPEC[,SPEC] replace the network's buses, in order: vcan0, can0 or udp://GROUP:PORT\n"
            "      --export-eds FILE write the CiA 402 drive's EDS (CiA 306) and exit\n"
            "      --sync-timeout MS real time: a drive without SYNC this long sends EMCY 0x8100\n"
            "                        (default: CiA 301's 1.5 x 0x1006)\n"
            "      --heartbeat-floor MS lockstep: the drives time the master's heartbeat on the wall\n"
            "                        clock, never shorter than MS (default %d; an emulated machine,\n"
            "                        slower than real time, needs more)\n"
            "      --private-protocol the former private drive protocol instead (one CAN FD bus SPEC,\n"
            "                        default vcan0 if present, else %s; being retired)\n"
            "  -m, --model FILE      model file (default %s)\n"
            "      --payload FILE    a payload on the flange (docs/model-file.md, \"Payload file\")\n"
            "  -d, --drives FILE     drive file (default %s)\n"
            "  -p, --profile NAME    drive profile: ideal or realistic (default ideal)\n"
            "  -r, --rate HZ         control rate (default 1000)\n"
            "  -s, --inner-step S    ODE step in s, rounded to divide the period (default: richardson\n"
            "                        1e-3 for a profile without friction and rotor inertia, else 5e-4;\n"
            "                        euler 1e-4)\n"
            "  -I, --integrator NAME richardson or euler (default richardson; docs/plant.md)\n"
            "  -l, --lockstep        one period per SYNC (default: free-running real time)\n"
            "  -q, --q0 DEG,...      initial joint angles in degrees (default all 0)\n"
            "  -S, --seed N          noise seed (default 1)\n"
            "  -w, --watchdog N      periods without SYNC before fault (default 10)\n"
            "  -t, --truth FILE      write ground truth (format: docs/plant.md)\n"
            "  -L, --lcm URL         also publish it as irb140_msg.plant_truth_t on " PLANT_TRUTH_CHANNEL "\n"
            "  -E, --truth-every N   publish every N-th period (default 1)\n"
            "  -T, --duration S      stop after S s of simulated time (default: run until signalled)\n"
            "  -B, --bench S         no bus: simulate S s in lockstep and print the real-time factor\n"
            "  -v, --verbose         more messages (repeat)\n"
            "  -h, --help\n",
            PLANT402_LOCKSTEP_MONITOR_MIN_MS, IRB140_CAN_UDP_DEFAULT, PLANT_DEFAULT_MODEL, PLANT_DEFAULT_DRIVES);
}

/* Six comma-separated angles in degrees into q (rad). Returns 0 or -1. */
static int parse_q0(const char *s, double *q)
{
    for (int i = 0; i < IRB140_MAX_DOF; ++i) {
        char *end;
        q[i] = strtod(s, &end) * (3.14159265358979323846 / 180.0);
        if (end == s) return -1;
        if (i == IRB140_MAX_DOF - 1) return *end ? -1 : 0;
        if (*end != ',') return -1;
        s = end + 1;
    }
    return 0;
}

static void set_defaults(plant_options *o)
{
    memset(o, 0, sizeof *o);
    o->model = PLANT_DEFAULT_MODEL;
    o->drives = PLANT_DEFAULT_DRIVES;
    o->profile = "ideal";
    o->integrator = "richardson";
    o->heartbeat_floor_ms = PLANT402_LOCKSTEP_MONITOR_MIN_MS;
    o->rate = 1000.0;
    o->inner_step = 0; /* by integrator and profile, in plant_loop_setup() */
    o->watchdog = 10;
    o->truth_every = 1;
    o->seed = 1;
}

/* One option c with its argument. Returns 0, or 2 on a usage error. */
static int take_option(plant_options *o, int c, char *arg)
{
    switch (c) {
    case 'b': o->bus = arg; break;
    case 'm': o->model = arg; break;
    case 'd': o->drives = arg; break;
    case 'p': o->profile = arg; break;
    case 'r': o->rate = atof(arg); break;
    case 's': o->inner_step = atof(arg); break;
    case 'I': o->integrator = arg; break;
    case 'L': o->lcm_url = arg; break;
    case 'E': o->truth_every = atoi(arg); break;
    case 'l': o->lockstep = 1; break;
    case 'q':
        if (parse_q0(arg, o->q0)) { fprintf(stderr, "irb140-plant: --q0 needs 6 comma-separated angles\n"); return 2; }
        o->have_q0 = 1;
        break;
    case 'S': o->seed = strtoull(arg, NULL, 0); break;
    case 'w': o->watchdog = atoi(arg); break;
    case 't': o->truth = arg; break;
    case 'T': o->duration = atof(arg); break;
    case 'B': o->bench = atof(arg); break;
    case 'v': ++o->verbose; break;
    case 1000: o->bus_file = arg; break;
    case 1001: o->export_eds = arg; break;
    case 1002: o->sync_timeout_ms = atof(arg); break;
    case 1003: {
        char *end;
        const long ms = strtol(arg, &end, 10);
        o->heartbeat_floor_ms = end != arg && !*end && ms >= 1 && ms <= 65535 ? (int)ms : 0;
        if (!o->heartbeat_floor_ms) {
            fprintf(stderr, "irb140-plant: --heartbeat-floor: '%s' is not 1..65535 ms (1016h's 16 bits)\n", arg);
            return 2;
        }
        break;
    }
    case 1004: o->private_protocol = 1; break;
    case 1005: o->payload = arg; break;
    case 'h': usage(stdout); exit(0);
    default: usage(stderr); return 2;
    }
    return 0;
}

static int check_options(const plant_options *o)
{
    if (plant_integrator_of_name(o->integrator) < 0) {
        fprintf(stderr, "irb140-plant: --integrator must be euler or richardson\n");
        return 2;
    }
    if (!(o->rate > 0 && o->rate <= 20000) || !(o->inner_step >= 0) || o->watchdog < 1 || o->truth_every < 1) {
        fprintf(stderr, "irb140-plant: --rate must be in (0, 20000], --inner-step > 0, --watchdog >= 1, "
                        "--truth-every >= 1\n");
        return 2;
    }
    if (o->private_protocol && (o->bus_file || o->export_eds)) {
        fprintf(stderr, "irb140-plant: --private-protocol has no %s (its drives are not CANopen nodes)\n",
                o->bus_file ? "--bus-file" : "--export-eds");
        return 2;
    }
    return 0;
}

int plant_options_parse(int argc, char **argv, plant_options *o)
{
    static const struct option longs[] = {
        {"bus", required_argument, 0, 'b'},     {"model", required_argument, 0, 'm'},
        {"drives", required_argument, 0, 'd'},  {"profile", required_argument, 0, 'p'},
        {"rate", required_argument, 0, 'r'},    {"inner-step", required_argument, 0, 's'},
        {"lockstep", no_argument, 0, 'l'},      {"q0", required_argument, 0, 'q'},
        {"seed", required_argument, 0, 'S'},    {"watchdog", required_argument, 0, 'w'},
        {"truth", required_argument, 0, 't'},   {"duration", required_argument, 0, 'T'},
        {"bench", required_argument, 0, 'B'},   {"verbose", no_argument, 0, 'v'},
        {"integrator", required_argument, 0, 'I'}, {"lcm", required_argument, 0, 'L'},
        {"truth-every", required_argument, 0, 'E'},
        {"bus-file", required_argument, 0, 1000}, {"export-eds", required_argument, 0, 1001},
        {"sync-timeout", required_argument, 0, 1002}, {"heartbeat-floor", required_argument, 0, 1003}, {"private-protocol", no_argument, 0, 1004},
        {"payload", required_argument, 0, 1005},
        {"help", no_argument, 0, 'h'},          {0, 0, 0, 0}};
    set_defaults(o);
    int c;
    while ((c = getopt_long(argc, argv, "b:m:d:p:r:s:I:L:E:lq:S:w:t:T:B:vh", longs, NULL)) != -1)
        if (take_option(o, c, optarg)) return 2;
    if (optind < argc) { usage(stderr); return 2; }
    return check_options(o);
}
