/* irb140-rt's command line (rt_options.h). */
#define _GNU_SOURCE
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "irb140/control/controller.h"
#include "irb140/control/feedforward.h"
#include "rt_options.h"

static const char rt_usage_text[] =
    "Usage: irb140-rt [options]\n"
    "\n"
    "The control executive: SYNC -> six feedback frames -> controller -> six commands, every period.\n"
    "\n"
    "The executive is the CiA 301/402 master of a CANopen network: by default the arm's, built in\n"
    "(models/irb140-bus.yaml: three classical CAN buses udp://239.255.40.1:47000, 47001, 47002).\n"
    "\n"
    "      --bus-file FILE     the network of FILE instead (irb140-bus/1, docs/can-protocol.md)\n"
    "  -b, --bus SPEC[,SPEC]   replace the network's buses, in order: vcan0, can0 or udp://GROUP:PORT\n"
    "      --mode MODE         CST, CSP or CSV (default: the network's)\n"
    "      --feedforward TERMS CSP (default all), CSV: the drives close the loops, the torque offset\n"
    "                          60B2h is the model's feed-forward: all, none, or rigid,friction,lag\n"
    "                          (irb140/control/feedforward.h); CSP with --controller: the law's torque\n"
    "      --lockstep-guard MS with --lockstep: longest wait for TIME on every bus (default 200)\n"
    "      --verbose-boot      print every SDO download of the boot\n"
    "      --private-protocol  the former private drive protocol instead (one CAN FD bus SPEC, default\n"
    "                          vcan0 if present, else the user-space bus; torque only; being retired)\n"
    "  -m, --model FILE        controller's model file (default: the built-in IRB 140)\n"
    "      --payload FILE      payload file added to the controller's model (docs/model-file.md)\n"
    "  -d, --drives FILE       drive file for scaling (default: the ideal profile, torque = command)\n"
    "  -p, --profile NAME      drive profile in --drives (ideal, realistic)\n"
    "  -c, --controller LAW    ctc (default), pid or pdg\n"
    "  -w, --omega W           CTC bandwidth in rad/s (default 100)\n"
    "  -r, --rate HZ           control rate, 250..4000 (default 1000)\n"
    "  -P, --program FILE      trajectory program (default: the built-in thesis trajectory)\n"
    "      --waits             the thesis trajectory with its 1 s waits\n"
    "  -u, --lcm URL           LCM URL (default udpm://239.255.76.67:7667?ttl=0)\n"
    "      --priority N        SCHED_FIFO priority of the loop thread (default 80; 0: none)\n"
    "      --cpu N             pin the loop thread to CPU N; the other threads keep off it\n"
    "      --wake-early US     sleep to US us before each deadline and spin the rest (absorbs a slow\n"
    "                          wake-up of an idle CPU; costs US/period of the loop's CPU; default 0)\n"
    "      --cpu-latency US    hold /dev/cpu_dma_latency at US us while running (default 0 in real\n"
    "                          time, as cyclictest does: no deep idle states; -1: leave it)\n"
    "  -T, --duration S        stop after S s (lockstep: of simulated time; default: until signalled)\n"
    "  -l, --log FILE          write an LCM log of everything published\n"
    "  -L, --lockstep          no sleeping: for irb140-plant --lockstep\n"
    "      --activate          enable the drives as soon as they answer\n"
    "      --start             then run the program (after a MoveJ to its start when needed)\n"
    "      --exit-when-done    stop once the program has run (or on a fault)\n"
    "      --telemetry-every N publish the state channels every N-th cycle (default 1)\n"
    "      --missing-limit N   FAULT after N consecutive cycles without a drive's feedback (default 3)\n"
    "      --stats-hz HZ       rate of IRB140_LOOP_STATS windows (default 10)\n"
    "      --bitrate N/D       --private-protocol: CAN FD nominal/data bit rates in Mbit/s for the\n"
    "                          bus-load check (default 1/5; CANopen: the network file's)\n"
    "      --ignore-busload    --private-protocol, user-space bus only: run a rate the bit rates could not carry\n"
    "      --user NAME         started as root: drop to NAME once the loop's real-time setup is done\n"
    "  -q, --quiet             no per-second lines\n"
    "  -h, --help\n"
    "\n"
    "Examples:\n"
    "  irb140-plant --lockstep & irb140-rt --lockstep --activate --start --exit-when-done\n"
    "  irb140-rt --controller pid --log run.lcm --activate          # then command it over LCM\n"
    "  irb140-rt --bus vcan0,vcan1,vcan2 --mode CSP --activate   # the arm's network on kernel CAN\n"
    "  irb140-rt --bus-file my-drives.yaml --rate 500 --duration 10 --verbose-boot\n";

enum { O_WAITS = 256, O_PRIO, O_CPU, O_ACT, O_START, O_EXIT, O_TELE, O_MISSING, O_STATS, O_BITRATE,
       O_IGNORE_BL, O_USER, O_CPU_LAT, O_WAKE_EARLY, O_BUS_FILE, O_MODE, O_GUARD, O_VBOOT, O_PAYLOAD,
       O_PRIVATE, O_FEEDFORWARD };

static const struct option long_options[] = {
    {"bus", required_argument, 0, 'b'},      {"model", required_argument, 0, 'm'},
    {"drives", required_argument, 0, 'd'},   {"profile", required_argument, 0, 'p'},
    {"controller", required_argument, 0, 'c'}, {"omega", required_argument, 0, 'w'},
    {"rate", required_argument, 0, 'r'},     {"program", required_argument, 0, 'P'},
    {"waits", no_argument, 0, O_WAITS},      {"lcm", required_argument, 0, 'u'},
    {"priority", required_argument, 0, O_PRIO}, {"cpu", required_argument, 0, O_CPU},
    {"duration", required_argument, 0, 'T'}, {"log", required_argument, 0, 'l'},
    {"lockstep", no_argument, 0, 'L'},       {"activate", no_argument, 0, O_ACT},
    {"start", no_argument, 0, O_START},      {"exit-when-done", no_argument, 0, O_EXIT},
    {"telemetry-every", required_argument, 0, O_TELE}, {"quiet", no_argument, 0, 'q'},
    {"missing-limit", required_argument, 0, O_MISSING}, {"stats-hz", required_argument, 0, O_STATS},
    {"bitrate", required_argument, 0, O_BITRATE}, {"ignore-busload", no_argument, 0, O_IGNORE_BL},
    {"user", required_argument, 0, O_USER}, {"cpu-latency", required_argument, 0, O_CPU_LAT},
    {"wake-early", required_argument, 0, O_WAKE_EARLY}, {"bus-file", required_argument, 0, O_BUS_FILE},
    {"mode", required_argument, 0, O_MODE}, {"lockstep-guard", required_argument, 0, O_GUARD},
    {"verbose-boot", no_argument, 0, O_VBOOT}, {"payload", required_argument, 0, O_PAYLOAD},
    {"private-protocol", no_argument, 0, O_PRIVATE}, {"feedforward", required_argument, 0, O_FEEDFORWARD},
    {"help", no_argument, 0, 'h'},           {0, 0, 0, 0}};

static int parse_double(const char *opt, const char *text, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end || errno || !isfinite(v) || v < lo || v > hi) {
        fprintf(stderr, "irb140-rt: %s: '%s' is not a number in [%g, %g]\n", opt, text, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_int(const char *opt, const char *text, double lo, double hi, int *out)
{
    double v;
    if (parse_double(opt, text, lo, hi, &v)) return -1;
    *out = (int)v;
    return 0;
}

static void set_defaults(rt_options *o)
{
    memset(o, 0, sizeof *o);
    o->controller = IRB140_CTRL_CTC;
    o->omega = 100.0;
    o->rate = 1000.0;
    o->priority = 80;
    o->cpu = -1;
    o->cpu_latency = -2; /* not given: decided by check_combination() */
    o->telemetry_every = 1;
    o->stats_hz = 10.0;
    o->nominal_bitrate = 1e6;
    o->data_bitrate = 5e6;
    o->lcm = "udpm://239.255.76.67:7667?ttl=0";
    o->lockstep_guard_ms = 200;
}

static int parse_controller(const char *text, int *out)
{
    if (!strcmp(text, "ctc")) *out = IRB140_CTRL_CTC;
    else if (!strcmp(text, "pid")) *out = IRB140_CTRL_PID;
    else if (!strcmp(text, "pdg")) *out = IRB140_CTRL_PDG;
    else {
        fprintf(stderr, "irb140-rt: --controller: '%s' is not ctc, pid or pdg\n", text);
        return -1;
    }
    return 0;
}

static int parse_bitrate(const char *text, rt_options *o)
{
    double nominal, data;
    char extra;
    if (sscanf(text, "%lf/%lf%c", &nominal, &data, &extra) != 2 || !(nominal >= 0.01 && nominal <= 1) ||
        !(data >= nominal && data <= 12)) {
        fprintf(stderr, "irb140-rt: --bitrate: '%s' is not NOMINAL/DATA in Mbit/s (0.01..1 / up to 12)\n", text);
        return -1;
    }
    o->nominal_bitrate = nominal * 1e6;
    o->data_bitrate = data * 1e6;
    return 0;
}

/* Options that take a number. Returns 0, -1 on a bad value, 1 when c is not one of them. */
static int apply_numeric_option(int c, const char *arg, rt_options *o)
{
    switch (c) {
    case 'w': return parse_double("--omega", arg, 1e-3, 2000, &o->omega);
    case 'r': return parse_double("--rate", arg, 250, 4000, &o->rate);
    case 'T': return parse_double("--duration", arg, 0, 1e7, &o->duration);
    case O_PRIO: return parse_int("--priority", arg, 0, 99, &o->priority);
    case O_CPU: return parse_int("--cpu", arg, 0, 1023, &o->cpu);
    case O_TELE: return parse_int("--telemetry-every", arg, 1, 1e6, &o->telemetry_every);
    case O_MISSING: return parse_int("--missing-limit", arg, 1, 1000, &o->missing_limit);
    case O_STATS: return parse_double("--stats-hz", arg, 0.1, 100, &o->stats_hz);
    case O_WAKE_EARLY: return parse_double("--wake-early", arg, 0, 1e6, &o->wake_early_us);
    case O_CPU_LAT: return parse_int("--cpu-latency", arg, -1, 1e6, &o->cpu_latency);
    case O_GUARD: return parse_int("--lockstep-guard", arg, 1, 600000, &o->lockstep_guard_ms);
    case O_BITRATE: return parse_bitrate(arg, o);
    case 'c': o->controller_given = 1; return parse_controller(arg, &o->controller);
    default: return 1;
    }
}

/* Options that set a string or a flag. Returns 0, or 1 when c is not one of them. */
static int apply_plain_option(int c, const char *arg, rt_options *o)
{
    switch (c) {
    case 'b': o->bus = arg; break;
    case 'm': o->model = arg; break;
    case O_PAYLOAD: o->payload = arg; break;
    case 'd': o->drives = arg; break;
    case 'p': o->profile = arg; break;
    case 'P': o->program = arg; break;
    case 'u': o->lcm = arg; break;
    case 'l': o->log = arg; break;
    case O_USER: o->user = arg; break;
    case O_BUS_FILE: o->bus_file = arg; break;
    case O_MODE: o->mode = arg; break;
    case O_VBOOT: o->verbose_boot = 1; break;
    case O_PRIVATE: o->private_protocol = 1; break;
    case O_FEEDFORWARD: o->feedforward = arg; break;
    case O_WAITS: o->waits = 1; break;
    case 'L': o->lockstep = 1; break;
    case O_ACT: o->activate = 1; break;
    case O_START: o->activate = o->start = 1; break;
    case O_EXIT: o->exit_when_done = 1; break;
    case O_IGNORE_BL: o->ignore_busload = 1; break;
    case 'q': o->quiet = 1; break;
    default: return 1;
    }
    return 0;
}

/* What no single option can check. */
static int check_combination(rt_options *o)
{
    if (o->wake_early_us * o->rate >= 0.5e6) {
        fprintf(stderr, "irb140-rt: --wake-early %g us is half the period (%g us) or more: the loop would spin most of the time\n",
                o->wake_early_us, 1e6 / o->rate);
        return -1;
    }
    if (o->private_protocol && (o->mode || o->bus_file)) {
        fprintf(stderr, "irb140-rt: --private-protocol has no %s (it has no network file and commands torque only)\n",
                o->mode ? "--mode" : "--bus-file");
        return -1;
    }
    unsigned terms;
    if (o->feedforward && irb140_feedforward_terms_parse(o->feedforward, &terms)) {
        fprintf(stderr, "irb140-rt: --feedforward: '%s' is not all, none, or a list of rigid, friction, lag\n",
                o->feedforward);
        return -1;
    }
    if (o->feedforward && o->controller_given) {
        fprintf(stderr, "irb140-rt: --feedforward and --controller: the torque offset is one or the other\n");
        return -1;
    }
    if (o->cpu_latency == -2) o->cpu_latency = o->priority > 0 && !o->lockstep ? 0 : -1;
    return 0;
}

int rt_options_parse(int argc, char **argv, rt_options *o)
{
    set_defaults(o);
    int c;
    while ((c = getopt_long(argc, argv, "b:m:d:p:c:w:r:P:u:T:l:Lqh", long_options, NULL)) != -1) {
        if (c == 'h') {
            fputs(rt_usage_text, stdout);
            return 1;
        }
        int rc = apply_plain_option(c, optarg, o);
        if (rc == 1) rc = apply_numeric_option(c, optarg, o);
        if (rc == 1) {
            fputs(rt_usage_text, stderr);
            return -1;
        }
        if (rc) return -1;
    }
    if (optind < argc) {
        fprintf(stderr, "irb140-rt: unexpected argument '%s'\n", argv[optind]);
        return -1;
    }
    return check_combination(o);
}
