/* irb140-kin: forward/inverse kinematics, Jacobians and dynamics of a model from the shell. */
#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include "cli_common.h"

static const char usage_text[] =
    "Usage: irb140-kin [options] COMMAND ARGS...\n"
    "\n"
    "Kinematics and dynamics of the ABB IRB 140 (or any model file).\n"
    "\n"
    "Commands:\n"
    "  fk Q1..Q6              TCP pose [x y z a b c d] (quaternion scalar first) and transform\n"
    "  ik X Y Z A B C D       every closed-form solution with its configuration label\n"
    "  jacobian Q1..Q6        geometric (6xn) and pose-vector (7xn) Jacobians\n"
    "  dyn Q1..Q6             tau = RNEA(q, qd, qdd), M(q), C(q, qd)qd, G(q), energies\n"
    "  demo                   a tour: reference poses, IK, dynamics cross-checks\n"
    "  urdf [FILE]            the model as a URDF (links, inertials, joint limits), to FILE or stdout\n"
    "\n"
    "Options (before or after the command):\n"
    "  --model FILE           robot description (YAML, docs/model-file.md); default: built-in IRB 140\n"
    "  --tool-length M        tool length L_h along z6 in m (default: the model's)\n"
    "  --rad                  angles in radians (default: degrees)\n"
    "  --all                  ik: also list solutions outside the joint limits\n"
    "  --seed Q1,..,Q6        ik: seed for singular choices and 2*pi representatives\n"
    "  --qd V1,..,V6          dyn: joint velocities (deg/s, or rad/s with --rad)\n"
    "  --qdd A1,..,A6         dyn: joint accelerations (deg/s^2, or rad/s^2 with --rad)\n"
    "  -h, --help             this text\n"
    "\n"
    "Examples:\n"
    "  irb140-kin fk 0 0 0 0 0 0                      # home: 0.515 0 0.712, quaternion (0.707 0 0.707 0)\n"
    "  irb140-kin fk 28.79 -34.07 19.54 7.62 38.93 56.38\n"
    "  irb140-kin ik 0.55 0.1 0.3 0 0 1 0             # tool pointing down above the table\n"
    "  irb140-kin --all ik 0.4 0 0.6 0.707107 0 0.707107 0\n"
    "  irb140-kin dyn 0 30 -20 0 45 0 --qd 10,20,0,0,0,30\n"
    "  irb140-kin --model models/two_link.yaml dyn 30 45\n"
    "  irb140-kin --tool-length 0.1 urdf irb140.urdf\n";

int cmd_urdf(const kin_options *opt, int argc, char **argv); /* cmd_urdf.c */

enum { OPT_MODEL = 256, OPT_TOOL, OPT_RAD, OPT_ALL, OPT_SEED, OPT_QD, OPT_QDD };

static const struct option long_options[] = {
    {"model", required_argument, NULL, OPT_MODEL},
    {"tool-length", required_argument, NULL, OPT_TOOL},
    {"rad", no_argument, NULL, OPT_RAD},
    {"all", no_argument, NULL, OPT_ALL},
    {"seed", required_argument, NULL, OPT_SEED},
    {"qd", required_argument, NULL, OPT_QD},
    {"qdd", required_argument, NULL, OPT_QDD},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};

/* Does this long option take a value? (for moving "--opt value" pairs in front) */
static int takes_value(const char *arg)
{
    if (strchr(arg, '=')) return 0;
    for (const struct option *o = long_options; o->name; ++o)
        if (strcmp(arg + 2, o->name) == 0) return o->has_arg == required_argument;
    return 0;
}

/*
 * Negative numbers ("-34.07") must stay positional, so options are long only and may come
 * after the command: move every "--name [value]" in front, keep the rest in order.
 */
static void options_first(int argc, char **argv, char **out)
{
    int k = 1;
    out[0] = argv[0];
    for (int i = 1; i < argc; ++i) {
        if (strncmp(argv[i], "--", 2) == 0 && argv[i][2]) {
            out[k++] = argv[i];
            if (takes_value(argv[i]) && i + 1 < argc) out[k++] = argv[++i];
        } else if (strcmp(argv[i], "-h") == 0) {
            out[k++] = argv[i];
        }
    }
    out[k++] = "--";
    for (int i = 1; i < argc; ++i) {
        if (strncmp(argv[i], "--", 2) == 0 && argv[i][2]) {
            if (takes_value(argv[i]) && i + 1 < argc) ++i;
        } else if (strcmp(argv[i], "-h") != 0) {
            out[k++] = argv[i];
        }
    }
    out[k] = NULL;
}

int main(int argc, char **argv)
{
    kin_options opt = {NULL, -1.0, 0, 0, NULL, NULL, NULL};
    char **args = calloc((size_t)argc + 2, sizeof *args);
    if (!args) {
        perror("irb140-kin: calloc");
        return 1;
    }
    options_first(argc, argv, args);
    int nargs = 0;
    while (args[nargs]) ++nargs;

    int c;
    while ((c = getopt_long(nargs, args, "+h", long_options, NULL)) != -1) {
        switch (c) {
        case OPT_MODEL: opt.model_path = optarg; break;
        case OPT_TOOL: {
            char *end;
            opt.tool_length = strtod(optarg, &end);
            if (*end || end == optarg || !(opt.tool_length >= 0.0)) {
                fprintf(stderr, "irb140-kin: --tool-length: '%s' is not a length >= 0 in m\n", optarg);
                return 2;
            }
            break;
        }
        case OPT_RAD: opt.radians = 1; break;
        case OPT_ALL: opt.all = 1; break;
        case OPT_SEED: opt.seed = optarg; break;
        case OPT_QD: opt.qd = optarg; break;
        case OPT_QDD: opt.qdd = optarg; break;
        case 'h': fputs(usage_text, stdout); return 0;
        default: fputs(usage_text, stderr); return 2;
        }
    }
    if (optind >= nargs) {
        fputs(usage_text, stderr);
        return 2;
    }
    const char *cmd = args[optind];
    int sub_argc = nargs - optind - 1;
    char **sub_argv = args + optind + 1;
    static const struct {
        const char *name;
        int (*run)(const kin_options *, int, char **);
    } commands[] = {{"fk", cmd_fk}, {"ik", cmd_ik}, {"jacobian", cmd_jacobian}, {"dyn", cmd_dyn}, {"demo", cmd_demo}, {"urdf", cmd_urdf}};
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i)
        if (strcmp(cmd, commands[i].name) == 0) {
            int rc = commands[i].run(&opt, sub_argc, sub_argv);
            free(args);
            return rc;
        }
    fprintf(stderr, "irb140-kin: unknown command '%s' (try --help)\n", cmd);
    free(args);
    return 2;
}
