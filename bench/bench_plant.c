/*
 * The ODE plant's real-time factor in lockstep with the ideal profile, 1 kHz control,
 * 10 kHz inner steps (target >= 50x): runs `irb140-plant --bench` of this build tree
 * (plant_ode/irb140-plant next to bench/), which simulates without a bus and prints it.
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
    const char *profiles[] = {"ideal", "realistic"};
    for (int i = 0; i < 2; ++i) {
        pid_t pid = fork();
        if (pid < 0) { perror("bench-plant: fork"); return 1; }
        if (pid == 0) {
            execl(plant, plant, "--bench", "20", "--profile", profiles[i], "--rate", "1000",
                  "--inner-step", "1e-4", "--q0", "0,-10,20,0,30,0", (char *)NULL);
            perror("bench-plant: execl");
            _exit(127);
        }
        int status;
        if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status)) return 1;
    }
    printf("target: real-time factor >= 50 with the ideal profile\n");
    return 0;
}
