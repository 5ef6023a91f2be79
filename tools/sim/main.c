/*
 * irb140-sim: run a trajectory program with a controller on a simulated IRB 140 and report
 * the tracking errors, torques and energy; or search controller gains in parallel.
 */
#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include "sim.h"
#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f,
            "Usage: irb140-sim [options]\n"
            "Closed-loop simulation of the ABB IRB 140 on a trajectory program (default: the\n"
            "thesis test trajectory, built in; trajectories/thesis.yaml is the same program).\n"
            "\n"
            "  -p, --program FILE      trajectory program (docs/trajectory-program.md)\n"
            "  -m, --model FILE        controller's model (default: the reference IRB 140)\n"
            "  -P, --plant-model FILE  plant model (default: the controller's model)\n"
            "  -d, --drives FILE       drive file: the plant gets the profile's joint-side terms\n"
            "                          (armature N^2*J_r, viscous, Coulomb; docs/plant.md)\n"
            "      --profile NAME      profile of --drives (default realistic)\n"
            "      --payload FILE      payload file added to the controller's model (docs/model-file.md)\n"
            "      --plant-payload FILE  payload file on the plant's flange (the controller is not told)\n"
            "  -c, --controller NAME   ctc (default), pid (thesis gains) or pdg (PD + gravity)\n"
            "  -w, --omega W           CTC bandwidth in rad/s (default 100)\n"
            "  -r, --rate HZ           control rate (default 1000)\n"
            "  -s, --substeps N        RK4 steps per control period (default 2)\n"
            "      --no-waits          leave out the WaitTime moves\n"
            "      --perturb RAD       add RAD to every joint of the start configuration\n"
            "      --settle S          simulate S seconds after the end\n"
            "      --no-limits         no actuator saturation or slew limit\n"
            "  -o, --csv FILE          write the time series (columns: docs/controllers.md)\n"
            "      --max-error-um E    exit 1 when the max TCP error exceeds E um or a limit is hit\n"
            "  -q, --quiet             no report\n"
            "      --search KIND       gain search: omega (CTC grid) or pid (random scalings)\n"
            "      --grid LO:HI:N      omega grid (default 25:300:12) / pid factor range and count\n"
            "                          (default 0.25:4:32)\n"
            "  -j, --jobs N            parallel processes for --search (default 2)\n"
            "      --seed N            random seed for --search pid (default 1)\n"
            "  -h, --help              this text\n"
            "\n"
            "Examples:\n"
            "  irb140-sim                                  CTC w = 100 on the thesis trajectory\n"
            "  irb140-sim -c pid -o pid.csv                thesis PID, time series to pid.csv\n"
            "  irb140-sim -w 50 --plant-model heavy.yaml   CTC w = 50 against another plant\n"
            "  irb140-sim -p trajectories/rapid_demo.yaml  a RAPID-style program\n"
            "  irb140-sim --search omega --grid 25:400:16 -j 4\n"
            "  irb140-sim --search pid --grid 0.5:2:64 --seed 7\n"
            "\n"
            "Exit status: 0 success, 1 failure (load, check, simulation, --max-error-um), 2 usage.\n");
}

static int parse_double(const char *s, double *out)
{
    char *end;
    *out = strtod(s, &end);
    return end != s && *end == '\0' && isfinite(*out);
}

typedef struct sim_args {
    const char *program, *model, *plant, *ctrl, *csv, *search, *grid, *drives, *profile, *payload,
        *plant_payload;
    double omega, rate, perturb, settle, max_err; /* rad/s, Hz, rad, s, um (< 0: no check) */
    int substeps, no_waits, no_limits, quiet, jobs;
    unsigned seed;
} sim_args;

enum { O_NOWAITS = 256, O_PERTURB, O_SETTLE, O_NOLIMITS, O_MAXERR, O_SEARCH, O_GRID, O_SEED, O_PROFILE,
       O_PAYLOAD, O_PLANT_PAYLOAD };

/* Store the value v of the numeric option c. */
static void set_number(sim_args *a, int c, double v)
{
    if (c == 'w') a->omega = v;
    else if (c == 'r') a->rate = v;
    else if (c == 's') a->substeps = (int)v;
    else if (c == 'j') a->jobs = (int)v;
    else if (c == O_PERTURB) a->perturb = v;
    else if (c == O_SETTLE) a->settle = v;
    else if (c == O_MAXERR) a->max_err = v;
    else a->seed = (unsigned)v;
}

/* -1: go on; otherwise the exit status (0 after --help, 2 for a usage error). */
static int parse_args(int argc, char **argv, sim_args *a)
{
    static const struct option opts[] = {
        {"program", required_argument, 0, 'p'},   {"model", required_argument, 0, 'm'},
        {"plant-model", required_argument, 0, 'P'}, {"controller", required_argument, 0, 'c'},
        {"omega", required_argument, 0, 'w'},     {"rate", required_argument, 0, 'r'},
        {"substeps", required_argument, 0, 's'},  {"no-waits", no_argument, 0, O_NOWAITS},
        {"perturb", required_argument, 0, O_PERTURB}, {"settle", required_argument, 0, O_SETTLE},
        {"no-limits", no_argument, 0, O_NOLIMITS}, {"csv", required_argument, 0, 'o'},
        {"max-error-um", required_argument, 0, O_MAXERR}, {"quiet", no_argument, 0, 'q'},
        {"search", required_argument, 0, O_SEARCH}, {"grid", required_argument, 0, O_GRID},
        {"jobs", required_argument, 0, 'j'},      {"seed", required_argument, 0, O_SEED},
        {"drives", required_argument, 0, 'd'},    {"profile", required_argument, 0, O_PROFILE},
        {"payload", required_argument, 0, O_PAYLOAD}, {"plant-payload", required_argument, 0, O_PLANT_PAYLOAD},
        {"help", no_argument, 0, 'h'},            {0, 0, 0, 0}};
    int c;
    double v;
    while ((c = getopt_long(argc, argv, "p:m:P:c:w:r:s:o:qj:hd:", opts, 0)) != -1) {
        switch (c) {
        case 'p': a->program = optarg; break;
        case 'm': a->model = optarg; break;
        case 'P': a->plant = optarg; break;
        case 'c': a->ctrl = optarg; break;
        case 'd': a->drives = optarg; break;
        case O_PROFILE: a->profile = optarg; break;
        case O_PAYLOAD: a->payload = optarg; break;
        case O_PLANT_PAYLOAD: a->plant_payload = optarg; break;
        case 'o': a->csv = optarg; break;
        case 'q': a->quiet = 1; break;
        case O_NOWAITS: a->no_waits = 1; break;
        case O_NOLIMITS: a->no_limits = 1; break;
        case O_SEARCH: a->search = optarg; break;
        case O_GRID: a->grid = optarg; break;
        case 'h': usage(stdout); return 0;
        case 'w': case 'r': case 's': case 'j': case O_PERTURB: case O_SETTLE: case O_MAXERR: case O_SEED:
            if (!parse_double(optarg, &v)) {
                fprintf(stderr, "irb140-sim: option %s: '%s' is not a number\n", argv[optind - 1], optarg);
                return 2;
            }
            set_number(a, c, v);
            break;
        default: usage(stderr); return 2;
        }
    }
    if (a->profile && !a->drives) {
        fprintf(stderr, "irb140-sim: --profile needs --drives FILE (it names a profile of that file)\n");
        return 2;
    }
    if (optind < argc) {
        fprintf(stderr, "irb140-sim: unexpected argument '%s' (see --help)\n", argv[optind]);
        return 2;
    }
    if (!(a->omega > 0.0) || !(a->rate > 0.0) || a->substeps < 1 || a->substeps > 1000 || a->jobs < 1 ||
        a->settle < 0.0) {
        fprintf(stderr, "irb140-sim: --omega and --rate must be > 0, --substeps 1..1000, --jobs >= 1, --settle >= 0\n");
        return 2;
    }
    return -1;
}

/* The program file (NULL: the built-in thesis program), checked and built into s->traj. 0 or 1. */
static int build_trajectory(const sim_args *a, sim_setup *s)
{
    static irb140_program prog;
    irb140_error err;
    char buf[700];
    if (a->program) {
        if (irb140_program_load(a->program, &prog, &err)) {
            irb140_error_format(&err, buf, sizeof buf);
            fprintf(stderr, "irb140-sim: program: %s\n", buf);
            return 1;
        }
        s->program_name = a->program;
    } else {
        irb140_program_thesis(&prog, 1);
        s->program_name = "thesis test trajectory (built in)";
    }
    irb140_trajectory_options topt = {0};
    topt.skip_waits = a->no_waits;
    irb140_trajectory_violation viol;
    if (irb140_trajectory_build(&s->ctrl, &prog, &topt, &s->traj, &viol, &err)) {
        irb140_error_format(&err, buf, sizeof buf);
        fprintf(stderr, "irb140-sim: trajectory check failed: %s\n", buf);
        return 1;
    }
    /* `speed: max` moves: timed for the controller's model, or refused before the run */
    return cli_time_optimal("irb140-sim", &s->ctrl, &s->traj) ? 1 : 0;
}

/* Models, trajectory, controller and simulation options. 0, 1 (load or check) or 2 (usage). */
static int setup(const sim_args *a, sim_setup *s)
{
    memset(s, 0, sizeof *s);
    if (cli_load_model("irb140-sim", a->model, &s->ctrl)) return 1;
    if (cli_load_model("irb140-sim", a->plant ? a->plant : a->model, &s->plant)) return 1;
    if (a->payload && cli_add_payload("irb140-sim", a->payload, &s->ctrl)) return 1;
    if (a->plant_payload && cli_add_payload("irb140-sim", a->plant_payload, &s->plant)) return 1;
    if (a->drives) {
        static irb140_drive_profile prof;
        const char *name = a->profile ? a->profile : "realistic";
        if (cli_load_drive_profile("irb140-sim", a->drives, name, &prof)) return 1;
        irb140_drive_apply_to_model(&prof, &s->plant);
        if (irb140_model_finalize(&s->plant, 0)) return 1;
    }
    if (build_trajectory(a, s)) return 1;
    if (!strcmp(a->ctrl, "ctc")) irb140_controller_config_ctc(&s->cfg, &s->ctrl, a->omega);
    else if (!strcmp(a->ctrl, "pid")) irb140_controller_config_pid_thesis(&s->cfg, &s->ctrl);
    else if (!strcmp(a->ctrl, "pdg")) irb140_controller_config_pdg(&s->cfg, &s->ctrl, 0, 0);
    else {
        fprintf(stderr, "irb140-sim: unknown controller '%s' (ctc, pid or pdg)\n", a->ctrl);
        return 2;
    }
    if (a->no_limits) s->cfg.limits.enabled = 0;
    s->opt.rate_hz = a->rate;
    s->opt.substeps = a->substeps;
    s->opt.settle = a->settle;
    for (int i = 0; i < s->ctrl.dof; ++i) s->opt.q0_offset[i] = a->perturb;
    return 0;
}

/* --search: the kind and its --grid (or the kind's default range), then the search. */
static int run_search(const sim_args *a, const sim_setup *s)
{
    const int omega = !strcmp(a->search, "omega");
    if (!omega && strcmp(a->search, "pid")) {
        fprintf(stderr, "irb140-sim: --search takes omega or pid, not '%s'\n", a->search);
        return 2;
    }
    double lo = omega ? 25.0 : 0.25, hi = omega ? 300.0 : 4.0;
    int n = omega ? 12 : 32;
    if (a->grid && (sscanf(a->grid, "%lf:%lf:%d", &lo, &hi, &n) != 3 || !(lo > 0.0) || !(hi >= lo) || n < 1)) {
        fprintf(stderr, "irb140-sim: --grid wants LO:HI:N with 0 < LO <= HI and N >= 1, got '%s'\n", a->grid);
        return 2;
    }
    return sim_gain_search(s, a->search, lo, hi, n, a->jobs, a->seed);
}

int main(int argc, char **argv)
{
    sim_args a = {0};
    a.ctrl = "ctc";
    a.omega = 100.0;
    a.rate = 1000.0;
    a.max_err = -1.0;
    a.substeps = 2;
    a.jobs = 2;
    a.seed = 1;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0) return rc;
    static sim_setup s;
    if ((rc = setup(&a, &s))) return rc;
    if (a.search) return run_search(&a, &s);
    static irb140_sim_result res;
    if (sim_run_report(&s, a.csv, a.quiet, &res)) return 1;
    if (a.max_err >= 0.0 && (res.total.pos_max * 1e6 > a.max_err || res.limit_hits)) {
        fprintf(stderr, "irb140-sim: max TCP error %.3f um (limit %.3f um), %d limit hits\n",
                res.total.pos_max * 1e6, a.max_err, res.limit_hits);
        return 1;
    }
    return 0;
}
