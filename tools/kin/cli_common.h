/* Shared pieces of irb140-kin's sub-commands: options, number parsing, printing. */
#ifndef IRB140_KIN_CLI_COMMON_H
#define IRB140_KIN_CLI_COMMON_H

#include <stdio.h>
#include "irb140/irb140.h"

typedef struct kin_options {
    const char *model_path;  /* NULL: the built-in reference */
    double tool_length;      /* < 0: the model's */
    int radians;             /* angles in and out in rad instead of deg */
    int all;                 /* ik: keep solutions outside joint limits */
    const char *seed;        /* ik: comma-separated seed angles */
    const char *qd;          /* dyn: comma-separated joint velocities */
    const char *qdd;         /* dyn: comma-separated joint accelerations */
} kin_options;

/* Load the model of the options; prints the error and returns nonzero on failure. */
int kin_load_model(const kin_options *opt, irb140_model *model);

/* Parse exactly n numbers from argv; `what` names them in errors ("joint", "pose"). */
int kin_parse_numbers(int argc, char **argv, int n, const char *what, double *out);
/* Parse "a,b,c" into exactly n numbers. */
int kin_parse_list(const char *text, int n, const char *what, double *out);

/* Angle unit conversions following opt->radians. */
double kin_angle_in(const kin_options *opt, double x);
double kin_angle_out(const kin_options *opt, double x);
const char *kin_angle_unit(const kin_options *opt);

void kin_print_matrix(const char *title, const double *A, int rows, int cols);
void kin_print_config(const irb140_ik_solution *s);

int cmd_fk(const kin_options *opt, int argc, char **argv);
int cmd_ik(const kin_options *opt, int argc, char **argv);
int cmd_jacobian(const kin_options *opt, int argc, char **argv);
int cmd_dyn(const kin_options *opt, int argc, char **argv);
int cmd_demo(const kin_options *opt, int argc, char **argv);

#endif
