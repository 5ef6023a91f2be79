// irb140-ident: identification of the IRB 140's dynamic parameters from LCM logs
// (docs/identification.md), excitation trajectories, synthetic logs and validation.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>
#include "excite.hpp"
#include "filter.hpp"
#include "ident.hpp"
#include "payload.hpp"
extern "C" {
#include "irb140/trajectory/program.h"
}

using namespace ident;

static const char usage_text[] =
    "Usage: irb140-ident COMMAND [options]\n"
    "\n"
    "Commands:\n"
    "  identify LOG      identify from an LCM log of irb140-rt (channel IRB140_JOINT_STATE)\n"
    "  validate LOG      torque prediction of --model (and --nominal) on another log\n"
    "  excite            write an optimised Fourier excitation program (--out FILE)\n"
    "  synth             simulate a program offline (CTC on a plant with drive terms) into an LCM log\n"
    "  payload LOG       identify a payload on the flange (mass, COM, inertia) with the arm's --model fixed\n"
    "                    from a short excitation log; writes a payload file (--out FILE)\n"
    "  prior             write the nominal model with the drive file's datasheet terms (armature N^2*J_r)\n"
    "                    as a controller model for the excitation run (--out FILE)\n"
    "\n"
    "Common options:\n"
    "  -m, --model FILE        geometry and prior (identify), model to validate (validate),\n"
    "                          controller model (synth; default: the built-in IRB 140)\n"
    "  -d, --drives FILE       drive file; -p, --profile NAME (default ideal)\n"
    "      --channel NAME      joint-state channel (default IRB140_JOINT_STATE)\n"
    "      --fc HZ             zero-phase Butterworth cut-off (default 10)\n"
    "      --decimate N        keep every N-th filtered sample (default 10)\n"
    "      --vmin RAD_S        drop equations of joints slower than this (default 0.05)\n"
    "      --shift SAMPLES     torque of sample k taken at k + SHIFT (default 0.5)\n"
    "      --use-current       torque = N*k_t*current with the drive file's gains\n"
    "      --rate HZ           control rate: t = cycle/rate (default: the executive's IRB140_LOOP_STATS\n"
    "                          rate_hz in the log, else the messages' utime)\n"
    "identify:\n"
    "  -o, --out FILE          identified model file (irb140-model/1, with armature, viscous, coulomb)\n"
    "      --report FILE       text report; --csv FILE  parameters and residuals as CSV\n"
    "      --no-refine         WLS only (no Ceres)\n"
    "      --ceres-iterations N  limit of the Ceres refinement (default 100)\n"
    "      --max-cond C        column-scaled condition number limit (default 1e4)\n"
    "      --truth-model FILE  score against the plant's true parameters (with --truth-drives/--truth-profile)\n"
    "      --truth-drives FILE, --truth-profile NAME\n"
    "      --max-base-error PCT   fail unless every base parameter is within PCT %% of the truth\n"
    "validate:\n"
    "      --nominal FILE      the nominal model to compare with (default: the built-in IRB 140)\n"
    "      --noise-drives FILE --noise-profile NAME   injected current noise: report RMS / noise floor\n"
    "      --max-noise-ratio R fail unless every joint's raw torque RMS error <= R x its noise floor\n"
    "excite:\n"
    "      --harmonics H (5) --frequency HZ (0.1) --periods N (3) --start DEG,..x6 (0) --seed N\n"
    "      --starts N (4) --iterations N (40) --name TEXT\n"
    "synth:\n"
    "  -P, --program FILE      trajectory program; -o, --out LOG; --seed N\n"
    "  -c, --controller LAW    pdg (default), ctc (with --omega W, default 100) or pid\n"
    "      --plant-model FILE  rigid bodies of the plant (default: the built-in IRB 140)\n"
    "      --plant-payload FILE  a payload file on the plant's flange (the controller is not told)\n"
    "      faults for the bad-input tests: --stop-at S (end the log), --gap-at S (drop 5 cycles),\n"
    "      --nan-at S (a NaN torque), --synth-channel NAME (write another channel)\n"
    "payload:\n"
    "  -m, --model FILE        the arm's model with its drive terms (identified or known; required)\n"
    "  -o, --out FILE          payload file (irb140-payload/1)\n"
    "      --truth-payload FILE  score against the true payload; --max-sigma K  fail unless the mass and\n"
    "                          each COM coordinate are within K standard errors of it\n"
    "prior:\n"
    "      --friction          also copy the drive file's viscous and Coulomb friction\n"
    "\n"
    "Every option belongs to the commands listed above it (the common ones: identify, validate, payload;\n"
    "-m, -d, -p: every command; -o: all but validate); any other is refused.\n"
    "\n"
    "Examples:\n"
    "  irb140-ident prior -d models/irb140-drives.yaml -p realistic -o ctrl.yaml\n"
    "  irb140-ident excite --out trajectories/excitation.yaml -d models/irb140-drives.yaml -p realistic\n"
    "  irb140-ident identify run.lcm -o identified.yaml --report ident.txt --csv ident.csv\n"
    "  irb140-ident validate val.lcm --model identified.yaml\n";

struct Args {
    std::string cmd, log, model, drives, profile = "ideal", out, report, csv, truth_model, truth_drives,
        truth_profile = "ideal", nominal, noise_drives, noise_profile = "ideal", program, plant_model, name,
        plant_payload, truth_payload;
    Options o;
    ExciteOptions e;
    double max_base_error = -1, max_noise_ratio = -1, max_mean_error = -1, omega = 100, max_sigma = -1;
    std::vector<std::string> given; // the options on the command line, by their long name
    std::string controller = "pdg";
    double stop_at = -1, gap_at = -1, nan_at = -1;
    std::string synth_channel = "IRB140_JOINT_STATE";
    unsigned seed = 1;
    bool friction = false;
};

static double now()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

static int die(const std::string &msg)
{
    fprintf(stderr, "irb140-ident: %s\n", msg.c_str());
    return 1;
}

static bool num(const char *opt, const char *s, double lo, double hi, double &v)
{
    char *end;
    v = strtod(s, &end);
    if (end == s || *end || !std::isfinite(v) || v < lo || v > hi) {
        fprintf(stderr, "irb140-ident: %s: '%s' is not a number in [%g, %g]\n", opt, s, lo, hi);
        return false;
    }
    return true;
}

// Which commands each option applies to. An option given to a command that does not use it
// would be ignored without a word (a gate that is not applied, a file that is not read):
// check_applicable refuses it instead, and refuses the options that only mean something
// together with another one.
enum { C_IDENTIFY = 1, C_VALIDATE = 2, C_EXCITE = 4, C_SYNTH = 8, C_PRIOR = 16, C_PAYLOAD = 32, C_ALL = 63 };
enum { C_LOG = C_IDENTIFY | C_VALIDATE | C_PAYLOAD }; // the commands that read a log

struct OptionUse {
    const char *name;
    unsigned commands;
    const char *what; // what the option is for (the refusal says it)
};

static const OptionUse option_use[] = {
    {"--help", C_ALL, ""},
    {"--model", C_ALL, ""},
    {"--drives", C_ALL, ""},
    {"--profile", C_ALL, ""},
    {"--out", C_IDENTIFY | C_EXCITE | C_SYNTH | C_PRIOR | C_PAYLOAD, "the file the command writes; validate writes none"},
    {"--program", C_SYNTH, "the program that synth simulates"},
    {"--report", C_IDENTIFY, "identify's text report"},
    {"--csv", C_IDENTIFY, "identify's parameters as CSV"},
    {"--channel", C_LOG, "the joint-state channel of the log that is read"},
    {"--fc", C_LOG, "the filter of the log's data"},
    {"--decimate", C_LOG, "the decimation of the log's data"},
    {"--vmin", C_LOG, "which equations of the log are kept"},
    {"--shift", C_LOG, "the torque sample of the log's equations"},
    {"--use-current", C_LOG, "the torque of the log's equations"},
    {"--rate", C_LOG, "the time base of the log"},
    {"--friction", C_PRIOR, "what prior copies from the drive file"},
    {"--no-refine", C_IDENTIFY, "identify's Ceres refinement"},
    {"--ceres-iterations", C_IDENTIFY, "identify's Ceres refinement"},
    {"--max-cond", C_IDENTIFY | C_PAYLOAD, "the excitation check"},
    {"--truth-payload", C_PAYLOAD, "payload's score against the true payload"},
    {"--max-sigma", C_PAYLOAD, "payload's gate against the true payload"},
    {"--plant-payload", C_SYNTH, "synth's plant"},
    {"--truth-model", C_IDENTIFY, "identify's score against the truth"},
    {"--truth-drives", C_IDENTIFY, "identify's score against the truth"},
    {"--truth-profile", C_IDENTIFY, "identify's score against the truth"},
    {"--max-base-error", C_IDENTIFY, "identify's gate on the base parameters against the truth"},
    {"--nominal", C_VALIDATE, "the model validate compares with"},
    {"--noise-drives", C_VALIDATE, "validate's noise floor"},
    {"--noise-profile", C_VALIDATE, "validate's noise floor"},
    {"--max-noise-ratio", C_VALIDATE, "validate's gate against the noise floor"},
    {"--max-mean-error", C_VALIDATE, "validate's gate on the torque prediction error"},
    {"--harmonics", C_EXCITE, "the excitation trajectory excite writes"},
    {"--frequency", C_EXCITE, "the excitation trajectory excite writes"},
    {"--periods", C_EXCITE, "the excitation trajectory excite writes"},
    {"--start", C_EXCITE, "the excitation trajectory excite writes"},
    {"--starts", C_EXCITE, "excite's optimiser"},
    {"--iterations", C_EXCITE, "excite's optimiser"},
    {"--name", C_EXCITE, "the name of the program excite writes"},
    {"--seed", C_EXCITE | C_SYNTH, "excite's optimiser and synth's noise"},
    {"--controller", C_SYNTH, "synth's controller"},
    {"--omega", C_SYNTH, "synth's CTC gain"},
    {"--plant-model", C_SYNTH, "synth's plant"},
    {"--stop-at", C_SYNTH, "synth's fault injection"},
    {"--gap-at", C_SYNTH, "synth's fault injection"},
    {"--nan-at", C_SYNTH, "synth's fault injection"},
    {"--synth-channel", C_SYNTH, "synth's fault injection"},
};

static std::string long_name(const std::string &k)
{
    if (k == "-h") return "--help";
    if (k == "-m") return "--model";
    if (k == "-d") return "--drives";
    if (k == "-p") return "--profile";
    if (k == "-o") return "--out";
    if (k == "-P") return "--program";
    if (k == "-c") return "--controller";
    return k;
}

static bool given(const Args &a, const char *name)
{
    for (const std::string &g : a.given)
        if (g == name) return true;
    return false;
}

static int refuse(const std::string &msg)
{
    fprintf(stderr, "irb140-ident: %s\n", msg.c_str());
    return 2;
}

static int check_applicable(const Args &a)
{
    static const char *const names[] = {"identify", "validate", "excite", "synth", "prior", "payload"};
    unsigned cmd = 0;
    for (int i = 0; i < 6; ++i)
        if (a.cmd == names[i]) cmd = 1u << i;
    for (const std::string &g : a.given) {
        for (const OptionUse &u : option_use) {
            if (g != u.name || (u.commands & cmd)) continue;
            std::string users;
            for (int i = 0; i < 6; ++i)
                if (u.commands & (1u << i)) users += std::string(users.empty() ? "" : ", ") + names[i];
            return refuse(g + " does not apply to the " + a.cmd + " command: it sets " + u.what + " (" + users +
                          " only); it would be ignored");
        }
    }
    if (a.cmd != "identify" && a.cmd != "validate" && a.cmd != "payload" && !a.log.empty())
        return refuse("the " + a.cmd + " command takes no log file ('" + a.log + "')");
    const struct {
        const char *opt, *needs, *why;
    } needs[] = {
        {"--max-base-error", "--truth-model", "the base parameters are scored against the truth model only"},
        {"--truth-drives", "--truth-model", "the truth's drive terms are added to the truth model only"},
        {"--truth-profile", "--truth-model", "the truth's drive terms are added to the truth model only"},
        {"--max-noise-ratio", "--noise-drives", "the noise floor is computed from the noise drive file only"},
        {"--noise-profile", "--noise-drives", "it names a profile of the noise drive file"},
        {"--max-sigma", "--truth-payload", "the estimate is scored against the true payload only"},
    };
    for (const auto &n : needs)
        if (given(a, n.opt) && !given(a, n.needs))
            return refuse(std::string(n.opt) + " needs " + n.needs + " (" + a.cmd + " command): " + n.why +
                          "; without it the option would be ignored");
    if (given(a, "--omega") && a.controller != "ctc")
        return refuse("--omega needs --controller ctc (synth command): it is the CTC gain; the " + a.controller +
                      " controller would ignore it");
    return 0;
}

// The arguments after the command; value() is the option's value (the next argument), exit
// status 2 when there is none.
struct ArgCursor {
    int argc;
    char **argv;
    int i;
    const char *value()
    {
        if (i + 1 >= argc) {
            fprintf(stderr, "irb140-ident: %s needs a value\n", argv[i]);
            exit(2);
        }
        return argv[++i];
    }
};

enum OptionParse { OPTION_UNKNOWN, OPTION_OK, OPTION_BAD };

// Flags and the options with a text value, by long name.
static OptionParse parse_text_option(const std::string &name, ArgCursor &c, Args &a)
{
    const struct {
        const char *name;
        bool *flag;
    } flags[] = {{"--use-current", &a.o.use_current}, {"--friction", &a.friction}};
    for (const auto &f : flags)
        if (name == f.name) {
            *f.flag = true;
            return OPTION_OK;
        }
    if (name == "--no-refine") {
        a.o.refine = false;
        return OPTION_OK;
    }
    const struct {
        const char *name;
        std::string *to;
    } texts[] = {
        {"--model", &a.model}, {"--drives", &a.drives}, {"--profile", &a.profile}, {"--out", &a.out},
        {"--program", &a.program}, {"--report", &a.report}, {"--csv", &a.csv}, {"--channel", &a.o.channel},
        {"--truth-model", &a.truth_model}, {"--truth-drives", &a.truth_drives}, {"--truth-profile", &a.truth_profile},
        {"--nominal", &a.nominal}, {"--noise-drives", &a.noise_drives}, {"--noise-profile", &a.noise_profile},
        {"--plant-model", &a.plant_model}, {"--plant-payload", &a.plant_payload}, {"--truth-payload", &a.truth_payload}, {"--synth-channel", &a.synth_channel}, {"--name", &a.name},
    };
    for (const auto &t : texts)
        if (name == t.name) {
            *t.to = c.value();
            return OPTION_OK;
        }
    return OPTION_UNKNOWN;
}

// The options with a number value in [lo, hi], stored as a double or truncated to an int.
static OptionParse parse_number_option(const std::string &name, ArgCursor &c, Args &a)
{
    const struct {
        const char *name;
        double lo, hi;
        double *to;
        int *to_int;
    } numbers[] = {
        {"--fc", 0.01, 1e4, &a.o.fc, nullptr},
        {"--decimate", 1, 1000, nullptr, &a.o.decimate},
        {"--vmin", 0, 100, &a.o.vmin, nullptr},
        {"--shift", -5, 5, &a.o.shift, nullptr},
        {"--rate", 1, 1e5, &a.o.rate, nullptr},
        {"--ceres-iterations", 1, 1e5, nullptr, &a.o.max_iterations},
        {"--max-cond", 1, 1e300, &a.o.max_cond, nullptr},
        {"--max-base-error", 0, 1e6, &a.max_base_error, nullptr},
        {"--max-noise-ratio", 0, 1e6, &a.max_noise_ratio, nullptr},
        {"--max-mean-error", 0, 1e6, &a.max_mean_error, nullptr},
        {"--max-sigma", 0, 1e6, &a.max_sigma, nullptr},
        {"--harmonics", 2, 6, nullptr, &a.e.harmonics},
        {"--frequency", 1e-3, 100, &a.e.frequency, nullptr},
        {"--periods", 1, 1000, nullptr, &a.e.periods},
        {"--starts", 1, 1000, nullptr, &a.e.starts},
        {"--iterations", 0, 10000, nullptr, &a.e.iterations},
        {"--omega", 1e-3, 2000, &a.omega, nullptr},
        {"--stop-at", 0, 1e6, &a.stop_at, nullptr},
        {"--gap-at", 0, 1e6, &a.gap_at, nullptr},
        {"--nan-at", 0, 1e6, &a.nan_at, nullptr},
    };
    double v;
    for (const auto &n : numbers) {
        if (name != n.name) continue;
        if (!num(n.name, c.value(), n.lo, n.hi, v)) return OPTION_BAD;
        if (n.to) *n.to = v;
        else *n.to_int = (int)v;
        return OPTION_OK;
    }
    if (name == "--seed") {
        if (!num("--seed", c.value(), 0, 4e9, v)) return OPTION_BAD;
        a.seed = (unsigned)v;
        a.e.seed = a.seed;
        return OPTION_OK;
    }
    return OPTION_UNKNOWN;
}

// --controller LAW and --start DEG,...x6.
static OptionParse parse_special_option(const std::string &name, ArgCursor &c, Args &a)
{
    if (name == "--controller") {
        a.controller = c.value();
        if (a.controller != "ctc" && a.controller != "pdg" && a.controller != "pid") {
            fprintf(stderr, "irb140-ident: --controller: '%s' is not ctc, pid or pdg\n", a.controller.c_str());
            return OPTION_BAD;
        }
        return OPTION_OK;
    }
    if (name != "--start") return OPTION_UNKNOWN;
    const char *s = c.value();
    char *end;
    for (int j = 0; j < 6; ++j) {
        a.e.q_start[j] = strtod(s, &end) * M_PI / 180.0;
        if (end == s || (j < 5 && *end != ',') || (j == 5 && *end)) {
            fprintf(stderr, "irb140-ident: --start: expected 6 comma-separated angles in degrees\n");
            return OPTION_BAD;
        }
        s = end + 1;
    }
    return OPTION_OK;
}

static OptionParse parse_option(const std::string &k, ArgCursor &c, Args &a)
{
    const std::string name = long_name(k);
    if (name == "--help") {
        fputs(usage_text, stdout);
        exit(0);
    }
    OptionParse r = parse_text_option(name, c, a);
    if (r == OPTION_UNKNOWN) r = parse_number_option(name, c, a);
    if (r == OPTION_UNKNOWN) r = parse_special_option(name, c, a);
    return r;
}

static int parse(int argc, char **argv, Args &a)
{
    if (argc < 2) {
        fputs(usage_text, stderr);
        return 2;
    }
    a.cmd = argv[1];
    if (a.cmd == "-h" || a.cmd == "--help") {
        fputs(usage_text, stdout);
        exit(0);
    }
    if (a.cmd != "identify" && a.cmd != "validate" && a.cmd != "excite" && a.cmd != "synth" && a.cmd != "prior" &&
        a.cmd != "payload") {
        fprintf(stderr, "irb140-ident: unknown command '%s'\n%s", a.cmd.c_str(), usage_text);
        return 2;
    }
    for (ArgCursor c{argc, argv, 2}; c.i < argc; ++c.i) {
        const std::string k = argv[c.i];
        if (k.size() > 1 && k[0] == '-') a.given.push_back(long_name(k));
        const OptionParse r = parse_option(k, c, a);
        if (r == OPTION_BAD) return 2;
        if (r == OPTION_OK) continue;
        if (k[0] == '-') {
            fprintf(stderr, "irb140-ident: unknown option '%s'\n", k.c_str());
            return 2;
        }
        if (!a.log.empty()) {
            fprintf(stderr, "irb140-ident: unexpected argument '%s'\n", k.c_str());
            return 2;
        }
        a.log = k;
    }
    return check_applicable(a);
}

static bool load_model(const std::string &path, irb140_model &m, std::string &err)
{
    if (path.empty()) {
        irb140_model_reference(&m);
        return true;
    }
    irb140_error e;
    if (irb140_model_load(path.c_str(), &m, &e)) {
        char msg[800];
        irb140_error_format(&e, msg, sizeof msg);
        err = std::string("model: ") + msg;
        return false;
    }
    return true;
}

static bool load_payload(const std::string &path, irb140_inertial &p, std::string &err)
{
    irb140_error e;
    if (irb140_payload_load(path.c_str(), &p, &e)) {
        char msg[800];
        irb140_error_format(&e, msg, sizeof msg);
        err = std::string("payload: ") + msg;
        return false;
    }
    return true;
}

static bool load_drives(const std::string &path, const std::string &name, irb140_drive_profile &p, std::string &err)
{
    if (path.empty()) {
        if (name != "ideal") {
            err = "profile " + name + " needs a drive file (--drives)";
            return false;
        }
        irb140_drive_profile_ideal(6, &p);
        return true;
    }
    irb140_error e;
    if (irb140_drive_profile_load(path.c_str(), name.c_str(), &p, &e)) {
        char msg[800];
        irb140_error_format(&e, msg, sizeof msg);
        err = std::string("drives: ") + msg;
        return false;
    }
    return true;
}

// ---- identify ---------------------------------------------------------------------------

// Wall-clock time of each stage of identify, for the closing line.
struct StageClock {
    double t_start = now(), t = t_start;
    std::vector<std::pair<std::string, double>> times;
    void stage(const char *name)
    {
        const double n = now();
        times.push_back({name, n - t});
        t = n;
    }
    void print() const
    {
        printf("time per stage [s]:");
        for (auto &p : times) printf(" %s %.3f", p.first.c_str(), p.second);
        printf("; total %.3f\n", now() - t_start);
    }
};

// Everything identify computes, pass by pass.
struct Identification {
    irb140_model nominal, ident;
    irb140_drive_profile gains;
    Series s;
    Data d;
    BaseParams bp;
    Stack st;
    WlsResult w;
    RefineResult rr;
    Eigen::VectorXd pi_nominal, pi_final, beta_final, beta_true;
    Prediction pn, pid;  // torque prediction of the nominal and the identified model on d
    bool have_truth = false;
    double worst_err = 0.0; // largest base-parameter error against the truth, %
    int worst_b = -1;
};

// Log → filtered data → stacked base regressor → WLS (with the excitation check).
static bool identify_equations(const Args &a, Identification &r, StageClock &clock, std::string &err)
{
    if (!read_joint_states(a.log, a.o.channel, r.s, err, a.o.rate)) return false;
    if (!check_series(r.s, a.o.min_seconds, err)) {
        err = a.log + ": " + err;
        return false;
    }
    clock.stage("read");
    if (!preprocess(r.s, a.o, &r.gains, r.d, err)) {
        err = a.log + ": " + err;
        return false;
    }
    clock.stage("filter");
    r.bp = compute_base(r.nominal);
    stack_rows(r.nominal, r.bp, r.d, r.st);
    clock.stage("regressor");
    if (!wls(r.bp, r.st, a.o, r.w, err)) {
        err = a.log + ": " + err + "; no model written";
        return false;
    }
    clock.stage("wls");
    return true;
}

// The full parameters (Ceres, or WLS only), the identified model and both models' torque
// prediction.
static bool identify_parameters(const Args &a, Identification &r, StageClock &clock, std::string &err)
{
    r.pi_nominal = params_of(r.nominal);
    if (a.o.refine) {
        if (!refine(r.bp, r.st, r.w, r.nominal, a.o, r.rr, err)) return false;
        clock.stage("ceres");
        r.pi_final = r.rr.pi;
    } else {
        // WLS only: the nominal parameters moved by the minimum-norm correction onto β
        const Eigen::VectorXd &pi0 = r.pi_nominal;
        const Eigen::MatrixXd &G = r.bp.G;
        r.pi_final = pi0 + G.transpose() * (G * G.transpose()).ldlt().solve(r.w.beta - G * pi0);
    }
    if (!model_from_params(r.nominal, r.pi_final, r.ident, err)) {
        err += "; no model written";
        return false;
    }
    snprintf(r.ident.name, sizeof r.ident.name, "%s", "ABB IRB 140 (identified)");
    predict(r.nominal, r.d, r.pn);
    predict(r.ident, r.d, r.pid);
    return true;
}

// β of the truth (--truth-model with its drive terms), when given.
static bool load_truth(const Args &a, Identification &r, std::string &err)
{
    r.have_truth = !a.truth_model.empty();
    if (r.have_truth) {
        irb140_model tm;
        irb140_drive_profile tp;
        if (!load_model(a.truth_model, tm, err) || !load_drives(a.truth_drives, a.truth_profile, tp, err)) return false;
        irb140_drive_apply_to_model(&tp, &tm);
        irb140_model_finalize(&tm, nullptr);
        r.beta_true = r.bp.G * params_of(tm);
    }
    r.beta_final = r.bp.G * r.pi_final;
    return true;
}

static void report_summary(const Args &a, const Identification &r, std::string &rep)
{
    char buf[1024];
    snprintf(buf, sizeof buf,
             "irb140-ident: %s: %zu samples at %.0f Hz (%.1f s); filter Butterworth order %d forward-backward, "
             "fc %.3g Hz; decimated to %.0f Hz; %d equations kept (joints: %d %d %d %d %d %d); time base %s\n",
             a.log.c_str(), r.s.t.size(), 1.0 / r.s.period, (r.s.t.size() - 1) * r.s.period, a.o.order, a.o.fc,
             r.d.rate, (int)r.st.A.rows(), r.w.rows[0], r.w.rows[1], r.w.rows[2], r.w.rows[3], r.w.rows[4], r.w.rows[5],
             r.s.time_base.c_str());
    rep += buf;
    snprintf(buf, sizeof buf,
             "base parameters: %d of %d (QR with column pivoting); condition number of the stacked base regressor "
             "%.4g (columns scaled to unit norm: %.4g)\n",
             r.bp.rank, NP, r.w.cond, r.w.cond_scaled);
    rep += buf;
    snprintf(buf, sizeof buf, "WLS: per-joint residual sigma [N*m]: %.4g %.4g %.4g %.4g %.4g %.4g\n", r.w.sigma[0],
             r.w.sigma[1], r.w.sigma[2], r.w.sigma[3], r.w.sigma[4], r.w.sigma[5]);
    rep += buf;
    if (a.o.refine) {
        snprintf(buf, sizeof buf, "Ceres: %s; covariance %s\n", r.rr.summary.c_str(), r.rr.covariance ? "ok" : "FAILED");
        rep += buf;
    }
}

// The base-parameter table; with the truth, also the largest error (r.worst_err, r.worst_b).
static void report_base_params(Identification &r, std::string &rep)
{
    const BaseParams &bp = r.bp;
    const WlsResult &w = r.w;
    char buf[1024];
    rep += "\nbase parameters (beta = composition; WLS value, std, %std; physically consistent value";
    rep += r.have_truth ? "; truth, error %)\n" : ")\n";
    for (int b = 0; b < bp.rank; ++b) {
        const double rel = 100.0 * w.std(b) / std::max(std::fabs(w.beta(b)), 1e-300);
        snprintf(buf, sizeof buf, "  b%-2d %-46s % .6e  %.2e %8.3g%%  % .6e", b + 1, bp.composition(b).substr(0, 46).c_str(),
                 w.beta(b), w.std(b), rel, r.beta_final(b));
        rep += buf;
        if (r.have_truth) {
            const Eigen::VectorXd &bt = r.beta_true;
            const double e = 100.0 * std::fabs(w.beta(b) - bt(b)) / std::max(std::fabs(bt(b)), 1e-9);
            // scored relative to the truth, or, for a parameter whose torque contribution is
            // below 0.1 % of the RMS torque, to the amount that would contribute that much
            const double sig = 1e-3 * r.st.b.norm() / std::max(r.st.A.col(b).norm(), 1e-300);
            const double escore = 100.0 * std::fabs(w.beta(b) - bt(b)) / std::max(std::fabs(bt(b)), sig);
            if (escore > r.worst_err) { r.worst_err = escore; r.worst_b = b; }
            snprintf(buf, sizeof buf, "  % .6e %8.4f%%", bt(b), e);
            rep += buf;
        }
        rep += "\n";
        if (bp.composition(b).size() > 46) rep += "       = " + bp.composition(b) + "\n";
    }
}

static void report_full_params(const Args &a, const Identification &r, std::string &rep)
{
    char buf[1024];
    rep += "\nfull parameters (physically consistent; std from ceres::Covariance; 'prior' = not identifiable "
           "from these data, value from the nominal model)\n";
    for (int j = 0; j < NP; ++j) {
        const double sd = a.o.refine && r.rr.covariance ? r.rr.pi_std(j) : NAN;
        const bool identifiable = a.o.refine && r.rr.covariance && sd < 0.1 * r.rr.prior_std(j);
        snprintf(buf, sizeof buf, "  %-12s % .6e  std %.2e  nominal % .6e  %s\n", param_name(j).c_str(), r.pi_final(j),
                 sd, r.pi_nominal(j), identifiable ? "identified" : "prior");
        rep += buf;
    }
}

// Torque prediction, the identified links, what is not identifiable, the score against the truth.
static void report_fit(const Identification &r, std::string &rep)
{
    char buf[1024];
    rep += "\ntorque prediction on the identification data (filtered), RMS error [N*m] and % of RMS torque\n"
           "  joint   nominal            identified\n";
    for (int i = 0; i < 6; ++i) {
        snprintf(buf, sizeof buf, "  %d    %9.4f (%6.2f%%)  %9.4f (%6.2f%%)\n", i + 1, r.pn.rms_err[i],
                 100 * r.pn.rms_err[i] / std::max(r.pn.rms_tau[i], 1e-12), r.pid.rms_err[i],
                 100 * r.pid.rms_err[i] / std::max(r.pid.rms_tau[i], 1e-12));
        rep += buf;
    }
    for (int i = 0; i < 6; ++i) {
        const irb140_link &l = r.ident.link[i];
        snprintf(buf, sizeof buf, "link %d: mass %.4g kg, COM [%.4g %.4g %.4g] m, physically consistent (validated)%s\n",
                 i + 1, l.body.mass, l.body.com[0], l.body.com[1], l.body.com[2], "");
        rep += buf;
    }
    rep += "not identifiable separately: each joint's armature from its link's inertia about the joint axis "
           "(only the sums in the base parameters above); the drive gain N*k_t (scales every parameter: fixed at the "
           "drive file's nominal value)\n";
    if (r.have_truth) {
        snprintf(buf, sizeof buf,
                 "largest base-parameter error vs truth: %.4f %% (b%d; parameters contributing < 0.1 %% of the RMS "
                 "torque are scored against that amount)\n",
                 r.worst_err, r.worst_b + 1);
        rep += buf;
    }
}

static bool write_identify_csv(const Args &a, const Identification &r, std::string &err)
{
    FILE *f = fopen(a.csv.c_str(), "w");
    if (!f) {
        err = "cannot write '" + a.csv + "'";
        return false;
    }
    fprintf(f, "kind,name,value,std,nominal,truth\n");
    for (int b = 0; b < r.bp.rank; ++b)
        fprintf(f, "base,\"%s\",%.17g,%.6g,%.17g,%s\n", r.bp.composition(b).c_str(), r.w.beta(b), r.w.std(b),
                (r.bp.G * r.pi_nominal)(b), r.have_truth ? std::to_string(r.beta_true(b)).c_str() : "");
    for (int j = 0; j < NP; ++j)
        fprintf(f, "full,%s,%.17g,%.6g,%.17g,\n", param_name(j).c_str(), r.pi_final(j),
                a.o.refine && r.rr.covariance ? r.rr.pi_std(j) : NAN, r.pi_nominal(j));
    for (int i = 0; i < 6; ++i)
        fprintf(f, "residual,joint%d,%.6g,%.6g,%.6g,\n", i + 1, r.pid.rms_err[i], r.pid.rms_tau[i], r.pn.rms_err[i]);
    if (fclose(f)) {
        err = "cannot write '" + a.csv + "'";
        return false;
    }
    return true;
}

// The model (--out), the report (--report) and the CSV (--csv), those that were asked for.
static bool write_identify_outputs(const Args &a, const Identification &r, const std::string &rep, std::string &err)
{
    if (!a.out.empty()) {
        irb140_error e;
        if (irb140_model_save(&r.ident, a.out.c_str(), &e)) {
            char msg[800];
            irb140_error_format(&e, msg, sizeof msg);
            err = std::string("cannot write the model: ") + msg;
            return false;
        }
    }
    if (!a.report.empty()) {
        FILE *f = fopen(a.report.c_str(), "w");
        if (!f || fputs(rep.c_str(), f) < 0 || fclose(f)) {
            err = "cannot write the report '" + a.report + "'";
            return false;
        }
    }
    return a.csv.empty() || write_identify_csv(a, r, err);
}

static int cmd_identify(Args &a)
{
    std::string err;
    StageClock clock;
    if (a.log.empty()) return die("identify: no log file given");
    Identification r;
    if (!load_model(a.model, r.nominal, err) || !load_drives(a.drives, a.profile, r.gains, err)) return die(err);
    if (!identify_equations(a, r, clock, err) || !identify_parameters(a, r, clock, err) || !load_truth(a, r, err))
        return die(err);
    std::string rep;
    report_summary(a, r, rep);
    report_base_params(r, rep);
    report_full_params(a, r, rep);
    report_fit(r, rep);
    fputs(rep.c_str(), stdout);
    if (a.max_base_error >= 0.0 && r.have_truth && r.worst_err > a.max_base_error)
        return die("base parameter b" + std::to_string(r.worst_b + 1) + " is " + std::to_string(r.worst_err) +
                   " % from the truth (limit " + std::to_string(a.max_base_error) + " %); no model written");
    if (!write_identify_outputs(a, r, rep, err)) return die(err);
    clock.stage("report");
    clock.print();
    if (!a.out.empty()) printf("model written to %s\n", a.out.c_str());
    return 0;
}

// ---- validate ---------------------------------------------------------------------------

// The data of `o` for every sample (no decimation): filtered kinematics, but the raw torque,
// shifted as configured, in place of the filtered one.
static bool preprocess_raw(const Series &s, const Options &o, const irb140_drive_profile &gains, Data &dr,
                           std::string &err)
{
    Options raw = o;
    raw.decimate = 1;
    if (!preprocess(s, raw, &gains, dr, err)) return false;
    const int n = (int)s.t.size();
    Butterworth bw(raw.order, raw.fc, 1.0 / s.period);
    const int edge = bw.settling() / 2 + 2;
    for (size_t j = 0; j < dr.tau.size(); ++j) {
        const int k = edge + (int)j;
        for (int i = 0; i < 6; ++i) {
            const double x = k + raw.shift;
            const int k0 = std::min(n - 2, (int)std::floor(x));
            const double f = x - k0;
            const auto v = [&](int kk) {
                return raw.use_current ? gains.joint[i].gear_ratio * gains.joint[i].torque_constant * s.current[(size_t)kk][i]
                                       : s.torque[(size_t)kk][i];
            };
            dr.tau[j][i] = (1 - f) * v(k0) + f * v(k0 + 1);
        }
    }
    return true;
}

// Per joint, the RMS torque noise of the injected current noise and quantisation of `noise`, N·m.
static void noise_floor(const irb140_drive_profile &noise, double shift, double floor_[6])
{
    for (int i = 0; i < 6; ++i) {
        const irb140_drive_params &p = noise.joint[i];
        // the raw torque compared is interpolated between two samples (--shift): its noise is
        // the per-sample noise times √((1−f)² + f²) (0.707 at the default shift of 0.5)
        const double f = shift - std::floor(shift);
        floor_[i] = p.gear_ratio * p.torque_constant *
                    std::sqrt(p.current_noise * p.current_noise + p.current_lsb * p.current_lsb / 12.0) *
                    std::sqrt((1 - f) * (1 - f) + f * f);
    }
}

struct ValidationScore {
    double mean_n = 0, mean_i = 0; // mean relative error of the nominal and the identified model, %
    bool ok = true, unscored = false;
};

// The per-joint table (filtered error of both models, raw error of the identified one and,
// with a noise floor, its ratio to it) and the gates' verdict.
static ValidationScore print_validation_table(const Args &a, const Prediction &pn, const Prediction &pi,
                                              const Prediction &ri, const double *floor_)
{
    ValidationScore v;
    printf("joint | RMS torque | filtered error: nominal      identified      | raw error: identified%s\n",
           floor_ ? "  noise floor  ratio" : "");
    double sum_n = 0, sum_i = 0;
    for (int i = 0; i < 6; ++i) {
        const double rt = std::max(pi.rms_tau[i], 1e-12);
        printf("  %d   | %9.4f  | %9.4f (%6.2f%%)  %9.4f (%6.3f%%) | %9.4f", i + 1, pi.rms_tau[i], pn.rms_err[i],
               100 * pn.rms_err[i] / rt, pi.rms_err[i], 100 * pi.rms_err[i] / rt, ri.rms_err[i]);
        sum_n += pn.rms_err[i] / rt;
        sum_i += pi.rms_err[i] / rt;
        if (floor_) {
            const double ratio = ri.rms_err[i] / floor_[i];
            printf("  %9.4f  %5.3f", floor_[i], ratio);
            if (a.max_noise_ratio >= 0 && !(ratio <= a.max_noise_ratio)) v.ok = false;
        }
        if (ri.n[i] == 0) {
            printf("  (no equations: the joint is never faster than --vmin)");
            if (a.max_noise_ratio >= 0) {
                v.ok = false;
                v.unscored = true;
            }
        }
        printf("\n");
    }
    v.mean_n = 100 * sum_n / 6;
    v.mean_i = 100 * sum_i / 6;
    return v;
}

static int cmd_validate(Args &a)
{
    std::string err;
    if (a.log.empty()) return die("validate: no log file given");
    if (a.model.empty()) return die("validate: --model FILE (the identified model) is required");
    irb140_model ident, nominal;
    irb140_drive_profile gains, noise;
    if (!load_model(a.model, ident, err) || !load_model(a.nominal, nominal, err) ||
        !load_drives(a.drives, a.profile, gains, err))
        return die(err);
    Series s;
    if (!read_joint_states(a.log, a.o.channel, s, err, a.o.rate)) return die(err);
    if (!check_series(s, 1.0, err)) return die(a.log + ": " + err);
    Data d;
    if (!preprocess(s, a.o, &gains, d, err)) return die(a.log + ": " + err);
    Prediction pn, pi;
    predict(nominal, d, pn);
    predict(ident, d, pi);
    Data dr;
    if (!preprocess_raw(s, a.o, gains, dr, err)) return die(err);
    Prediction rn, ri;
    predict(nominal, dr, rn);
    predict(ident, dr, ri);
    double floor_[6] = {0};
    const bool have_noise = !a.noise_drives.empty();
    if (have_noise) {
        if (!load_drives(a.noise_drives, a.noise_profile, noise, err)) return die(err);
        noise_floor(noise, a.o.shift, floor_);
    }
    printf("irb140-ident validate: %s (%.1f s), model %s vs nominal %s\n", a.log.c_str(), (s.t.size() - 1) * s.period,
           a.model.c_str(), a.nominal.empty() ? "(built-in IRB 140)" : a.nominal.c_str());
    const ValidationScore v = print_validation_table(a, pn, pi, ri, have_noise ? floor_ : nullptr);
    printf("mean relative error: nominal %.3f %%, identified %.3f %%\n", v.mean_n, v.mean_i);
    if (a.max_mean_error >= 0 && !(v.mean_i <= a.max_mean_error))
        return die("mean relative torque prediction error " + std::to_string(v.mean_i) + " % above the limit " +
                   std::to_string(a.max_mean_error) + " %");
    if (v.unscored) return die("a joint without equations cannot be scored against the noise floor");
    if (!v.ok) return die("torque prediction error above " + std::to_string(a.max_noise_ratio) + " x the noise floor");
    return 0;
}

// ---- synth ------------------------------------------------------------------------------

struct SynthCtx {
    LogWriter *w;
    const irb140_drive_profile *p;
    irb140_drive_model_state st[6];
    double tau_prev[6];
    bool first = true;
    double stop_at = -1, gap_at = -1, nan_at = -1;
    std::string channel;
    std::string err;
    bool ok = true;
};

static void synth_cb(void *vctx, const irb140_sim_record *rec)
{
    SynthCtx *c = (SynthCtx *)vctx;
    if (!c->ok) return;
    if (c->first) {
        for (int i = 0; i < 6; ++i) c->tau_prev[i] = rec->tau[i];
        c->first = false;
    }
    Vec6 q, qd, cur, tau;
    for (int i = 0; i < 6; ++i) {
        const irb140_drive_params &p = c->p->joint[i];
        int32_t counts, cps;
        irb140_drive_encoder_of_position(&p, rec->q[i], &counts);
        irb140_drive_encoder_of_velocity(&p, rec->qd[i], &cps);
        q[i] = irb140_drive_position_of_encoder(&p, counts);
        qd[i] = irb140_drive_velocity_of_encoder(&p, cps);
        // the current of the previous period's command (what the executive logs at this cycle)
        c->st[i].current = irb140_drive_current_of_torque(&p, c->tau_prev[i]);
        cur[i] = irb140_drive_current_measured(&p, &c->st[i]);
        tau[i] = irb140_drive_torque_of_current(&p, cur[i]);
        c->tau_prev[i] = rec->tau[i];
    }
    const long k = std::lround(rec->t * 1000.0);
    if (c->stop_at >= 0 && rec->t > c->stop_at) return;
    if (c->gap_at >= 0 && rec->t >= c->gap_at && rec->t < c->gap_at + 0.005) return;
    if (c->nan_at >= 0 && std::fabs(rec->t - c->nan_at) < 5e-4) tau[2] = NAN;
    if (!c->w->write(c->channel, k, rec->t, q, qd, cur, tau, c->err)) c->ok = false;
}

static int cmd_synth(Args &a)
{
    std::string err;
    if (a.program.empty() || a.out.empty()) return die("synth: --program FILE and --out LOG are required");
    irb140_model ctrl, plant;
    irb140_drive_profile prof;
    if (!load_model(a.model, ctrl, err) || !load_model(a.plant_model, plant, err) ||
        !load_drives(a.drives, a.profile, prof, err))
        return die(err);
    if (!a.plant_payload.empty() && !load_payload(a.plant_payload, plant.payload, err)) return die(err);
    irb140_drive_apply_to_model(&prof, &plant);
    if (irb140_model_finalize(&plant, nullptr)) return die("plant model with drive terms is not valid");
    static irb140_program prog;
    static irb140_trajectory traj;
    irb140_error e;
    char msg[800];
    if (irb140_program_load(a.program.c_str(), &prog, &e) ||
        irb140_trajectory_build(&ctrl, &prog, nullptr, &traj, nullptr, &e)) {
        irb140_error_format(&e, msg, sizeof msg);
        return die(std::string("program: ") + msg);
    }
    irb140_controller_config cfg;
    if (a.controller == "ctc") irb140_controller_config_ctc(&cfg, &ctrl, a.omega);
    else if (a.controller == "pid") irb140_controller_config_pid_thesis(&cfg, &ctrl);
    else irb140_controller_config_pdg(&cfg, &ctrl, nullptr, nullptr);
    irb140_sim_options so;
    std::memset(&so, 0, sizeof so);
    so.rate_hz = 1000;
    so.substeps = 2;
    so.settle = 0.5;
    LogWriter w;
    if (!w.open(a.out, err)) return die(err);
    SynthCtx c;
    c.w = &w;
    c.p = &prof;
    c.stop_at = a.stop_at;
    c.gap_at = a.gap_at;
    c.nan_at = a.nan_at;
    c.channel = a.synth_channel;
    for (int i = 0; i < 6; ++i) irb140_drive_model_state_init(&c.st[i], a.seed * 6 + (unsigned)i + 1);
    static irb140_sim_result res;
    int rc = irb140_simulate(&traj, &ctrl, &plant, &cfg, &so, synth_cb, &c, &res);
    w.close(err);
    if (rc) {
        unlink(a.out.c_str());
        return die(std::string("simulation failed: ") + irb140_strerror(rc));
    }
    if (!c.ok) {
        unlink(a.out.c_str());
        return die(c.err);
    }
    printf("irb140-ident synth: %s: %d samples (%.1f s), profile %s, TCP error max %.3g mm\n", a.out.c_str(), res.steps,
           res.t_end, prof.name, res.total.pos_max * 1e3);
    return 0;
}

// ---- prior -----------------------------------------------------------------------------

// The nominal model plus what an integrator knows from the drive datasheets: the reflected
// rotor inertia N²·J_r (gear ratio, rotor inertia). Friction only with --friction.
static int cmd_prior(Args &a)
{
    std::string err;
    if (a.out.empty()) return die("prior: --out FILE is required");
    if (a.drives.empty()) return die("prior: --drives FILE is required");
    irb140_model m;
    irb140_drive_profile prof;
    if (!load_model(a.model, m, err) || !load_drives(a.drives, a.profile, prof, err)) return die(err);
    irb140_model with = m;
    irb140_drive_apply_to_model(&prof, &with);
    for (int i = 0; i < m.dof; ++i) {
        m.link[i].armature = with.link[i].armature;
        if (a.friction) {
            m.link[i].viscous = with.link[i].viscous;
            m.link[i].coulomb = with.link[i].coulomb;
        }
    }
    irb140_error e;
    char msg[800];
    if (irb140_model_finalize(&m, &e) || irb140_model_save(&m, a.out.c_str(), &e)) {
        irb140_error_format(&e, msg, sizeof msg);
        unlink(a.out.c_str());
        return die(std::string("prior: ") + msg);
    }
    printf("irb140-ident prior: %s: armature", a.out.c_str());
    for (int i = 0; i < m.dof; ++i) printf(" %.4g", m.link[i].armature);
    printf(" kg*m^2 (profile %s)%s\n", prof.name, a.friction ? ", with friction" : "");
    return 0;
}

// ---- payload ---------------------------------------------------------------------------

static void print_payload_fit(const Args &a, const Series &s, const PayloadFit &f)
{
    const irb140_inertial &p = f.payload;
    printf("irb140-ident payload: %s: %zu samples (%.1f s); %d equations kept (joints: %d %d %d %d %d %d); "
           "condition number (columns scaled) %.4g\n",
           a.log.c_str(), s.t.size(), (s.t.size() - 1) * s.period, f.rows[0] + f.rows[1] + f.rows[2] + f.rows[3] + f.rows[4] + f.rows[5],
           f.rows[0], f.rows[1], f.rows[2], f.rows[3], f.rows[4], f.rows[5], f.cond_scaled);
    printf("WLS: per-joint residual sigma [N*m]: %.4g %.4g %.4g %.4g %.4g %.4g; estimate %s; consistent estimate: %s\n",
           f.sigma[0], f.sigma[1], f.sigma[2], f.sigma[3], f.sigma[4], f.sigma[5],
           f.wls_consistent ? "physically consistent" : "NOT physically consistent", f.ceres_summary.c_str());
    printf("mass %.5f kg (std %.5f kg, %.3f %%)\n", p.mass, f.mass_std, 100 * f.mass_std / p.mass);
    printf("COM in the flange frame [mm]: %.3f %.3f %.3f (std %.3f %.3f %.3f)\n", 1e3 * p.com[0], 1e3 * p.com[1],
           1e3 * p.com[2], 1e3 * f.com_std[0], 1e3 * f.com_std[1], 1e3 * f.com_std[2]);
    printf("inertia about the COM [kg*m^2]: xx %.4g yy %.4g zz %.4g yz %.4g xz %.4g xy %.4g\n", p.inertia[0],
           p.inertia[1], p.inertia[2], p.inertia[3], p.inertia[4], p.inertia[5]);
    printf("phi (about the flange origin) and std:");
    for (int k = 0; k < 10; ++k) printf(" %.4g(%.2g)", f.phi(k), f.phi_std(k));
    printf("\n");
}

// The errors against the true payload in units of the standard errors; false when one is
// beyond --max-sigma.
static bool score_payload(const Args &a, const PayloadFit &f, const irb140_inertial &t)
{
    const irb140_inertial &p = f.payload;
    const double em = p.mass - t.mass;
    double worst = std::fabs(em) / f.mass_std;
    printf("truth %s: mass %.5f kg: error %+.5f kg (%+.3f %%, %.2f sigma)\n", a.truth_payload.c_str(), t.mass, em,
           100 * em / t.mass, std::fabs(em) / f.mass_std);
    printf("COM error [mm]:");
    for (int k = 0; k < 3; ++k) {
        const double e = p.com[k] - t.com[k];
        printf(" %+.3f (%.2f sigma)", 1e3 * e, std::fabs(e) / f.com_std[k]);
        worst = std::max(worst, std::fabs(e) / f.com_std[k]);
    }
    double norm = 0;
    for (int k = 0; k < 3; ++k) norm += (p.com[k] - t.com[k]) * (p.com[k] - t.com[k]);
    printf("; |error| %.3f mm\n", 1e3 * std::sqrt(norm));
    if (a.max_sigma >= 0) {
        const double K = a.max_sigma;
        printf("gate: every error within %g sigma: mass +-%.3f %%, COM +-%.3f %.3f %.3f mm: %s\n", K,
               100 * K * f.mass_std / p.mass, 1e3 * K * f.com_std[0], 1e3 * K * f.com_std[1], 1e3 * K * f.com_std[2],
               worst <= K ? "pass" : "FAIL");
    }
    return a.max_sigma < 0 || worst <= a.max_sigma;
}

static int cmd_payload(Args &a)
{
    std::string err;
    if (a.log.empty()) return die("payload: no log file given");
    if (a.model.empty()) return die("payload: --model FILE (the arm's model with its drive terms) is required");
    irb140_model arm;
    irb140_drive_profile gains;
    irb140_inertial truth{};
    if (!load_model(a.model, arm, err) || !load_drives(a.drives, a.profile, gains, err)) return die(err);
    if (!a.truth_payload.empty() && !load_payload(a.truth_payload, truth, err)) return die(err);
    Series s;
    if (!read_joint_states(a.log, a.o.channel, s, err, a.o.rate)) return die(err);
    if (!check_series(s, 2.0, err)) return die(a.log + ": " + err);
    Data d;
    if (!preprocess(s, a.o, &gains, d, err)) return die(a.log + ": " + err);
    PayloadFit f;
    if (!identify_payload(arm, d, a.o, f, err)) return die(a.log + ": " + err + "; no payload written");
    print_payload_fit(a, s, f);
    if (!a.truth_payload.empty() && !score_payload(a, f, truth))
        return die("the estimate is not within " + std::to_string(a.max_sigma) + " standard errors of the truth; no payload written");
    if (a.out.empty()) return 0;
    char comment[600];
    snprintf(comment, sizeof comment,
             "Identified by irb140-ident payload from %s with the arm model %s.\n"
             "Standard errors: mass %.3g kg; COM %.3g %.3g %.3g m.",
             a.log.c_str(), a.model.c_str(), f.mass_std, f.com_std[0], f.com_std[1], f.com_std[2]);
    irb140_error e;
    if (irb140_payload_save(&f.payload, comment, a.out.c_str(), &e)) {
        char msg[800];
        irb140_error_format(&e, msg, sizeof msg);
        unlink(a.out.c_str());
        return die(std::string("payload: ") + msg);
    }
    printf("payload written to %s\n", a.out.c_str());
    return 0;
}

// ---- excite -----------------------------------------------------------------------------

static int cmd_excite(Args &a)
{
    std::string err;
    if (a.out.empty()) return die("excite: --out FILE is required");
    irb140_model m, plant;
    irb140_drive_profile prof;
    if (!load_model(a.model, m, err) || !load_drives(a.drives, a.profile, prof, err)) return die(err);
    plant = m;
    irb140_drive_apply_to_model(&prof, &plant);
    irb140_model_finalize(&plant, nullptr);
    const BaseParams bp = compute_base(m);
    const double t0 = now();
    ExciteResult r;
    if (!excite(m, plant, bp, a.e, r, err)) return die("excite: " + err);
    // the executive's check of the same program
    char comment[1024];
    snprintf(comment, sizeof comment,
             "# Excitation trajectory for identification (generated by irb140-ident excite; do not edit).\n"
             "# Finite Fourier series, %d harmonics of %.4g Hz, %d periods (%.1f s), from rest at the start and back.\n"
             "# Condition number of the stacked base regressor (%d base parameters, %d samples per period):\n"
             "# %.4g, with columns scaled to unit norm %.4g. Worst constraint: %.0f %% of its limit (%s).\n"
             "# Limits: %.0f %% of qd_max, qdd_max, tau_max (drive profile %s), %.0f deg from the joint range, "
             "TCP above z = %.2f m. Seed %u.\n",
             a.e.harmonics, a.e.frequency, a.e.periods, a.e.periods / a.e.frequency, bp.rank, a.e.samples, r.cond,
             r.cond_scaled, 100 * r.worst, r.worst_what.c_str(), 100 * a.e.limit_fraction, prof.name,
             a.e.margin * 180 / M_PI, a.e.z_min, a.e.seed);
    if (!write_program(a.out, a.name.empty() ? "excitation" : a.name, comment, a.e, r.fourier, err)) return die(err);
    static irb140_program prog;
    static irb140_trajectory traj;
    irb140_error e;
    char msg[800];
    if (irb140_program_load(a.out.c_str(), &prog, &e) || irb140_trajectory_build(&m, &prog, nullptr, &traj, nullptr, &e)) {
        irb140_error_format(&e, msg, sizeof msg);
        unlink(a.out.c_str());
        return die(std::string("the written program does not pass the trajectory check: ") + msg);
    }
    printf("irb140-ident excite: %s: %d harmonics, %.4g Hz, %d periods (%.1f s); condition number %.4g (scaled %.4g); "
           "worst constraint %.0f %% (%s); %.1f s\n",
           a.out.c_str(), a.e.harmonics, a.e.frequency, a.e.periods, traj.duration, r.cond, r.cond_scaled, 100 * r.worst,
           r.worst_what.c_str(), now() - t0);
    return 0;
}

int main(int argc, char **argv)
{
    Args a;
    const int rc = parse(argc, argv, a);
    if (rc) return rc;
    try {
        if (a.cmd == "identify") return cmd_identify(a);
        if (a.cmd == "validate") return cmd_validate(a);
        if (a.cmd == "synth") return cmd_synth(a);
        if (a.cmd == "prior") return cmd_prior(a);
        if (a.cmd == "payload") return cmd_payload(a);
        return cmd_excite(a);
    } catch (const std::exception &ex) {
        return die(ex.what());
    }
}
