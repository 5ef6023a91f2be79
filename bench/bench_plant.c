/*
 * The ODE plant's real-time factor in lockstep, 1 kHz control (target >= 50x with the ideal
 * profile): runs `irb140-plant --bench` of this build tree (plant_ode/irb140-plant next to
 * bench/), which simulates without a bus and prints it. Rows: the default integrator of each
 * profile (Richardson-extrapolated ODE steps, docs/plant.md), and plain ODE Euler steps at
 * 10 kHz for comparison; then the CiA 402 drives in CSP with their 8 kHz loops (realistic profile):
 * sub-stepped on the motor side in 0.5 ms Richardson steps, and one ODE step per drive period.
 */
#define _GNU_SOURCE
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include "benchutil.h"

int main(void)
{
    char self[4096], plant[4200];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n < 0) { perror("bench-plant: readlink /proc/self/exe"); return 1; }
    self[n] = '\0';
    snprintf(plant, sizeof plant, "%s/../plant_ode/irb140-plant", dirname(self));
    if (access(plant, X_OK) != 0) { printf("bench-plant: %s not built, skipped\n", plant); return 0; }
    bench_print_machine();
    static const struct {
        const char *profile, *integrator, *step;
    } runs[] = {{"ideal", NULL, NULL}, {"realistic", NULL, NULL}, {"ideal", "euler", "1e-4"}, {"realistic", "euler", "1e-4"}};
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; ++i) {
        pid_t pid = fork();
        if (pid < 0) { perror("bench-plant: fork"); return 1; }
        if (pid == 0) {
            if (runs[i].integrator)
                execl(plant, plant, "--bench", "20", "--profile", runs[i].profile, "--rate", "1000", "--integrator",
                      runs[i].integrator, "--inner-step", runs[i].step, "--q0", "0,-10,20,0,30,0", (char *)NULL);
            else
                execl(plant, plant, "--bench", "20", "--profile", runs[i].profile, "--rate", "1000", "--q0",
                      "0,-10,20,0,30,0", (char *)NULL);
            perror("bench-plant: execl");
            _exit(127);
        }
        int status;
        if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status)) return 1;
    }
    /* the CiA 402 drives' own loops at 8 kHz (CSP, plant_bench402_run): sub-stepped on the
       motor side inside the default 0.5 ms Richardson steps, and one ODE step per drive period */
    static const char *const steps402[][2] = {{"richardson", "5e-4"}, {"richardson", "1.25e-4"}, {"euler", "1.25e-4"}};
    for (size_t i = 0; i < sizeof steps402 / sizeof steps402[0]; ++i) {
        pid_t pid = fork();
        if (pid < 0) { perror("bench-plant: fork"); return 1; }
        if (pid == 0) {
            execl(plant, plant, "--bench", "20", "--bus-file", IRB140_MODELS_DIR "/irb140-bus.yaml", "--profile", "realistic", "--integrator",
                  steps402[i][0], "--inner-step", steps402[i][1], "--q0", "0,-10,20,0,30,0", (char *)NULL);
            perror("bench-plant: execl");
            _exit(127);
        }
        int status;
        if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status)) return 1;
    }
    printf("target: real-time factor >= 50 with the ideal profile\n");
    return 0;
}
