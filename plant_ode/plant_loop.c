/* irb140-plant's run on the bus (plant_loop.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include "cli.h"
#include "plant_loop.h"

/* Richardson: 1 ms where the arm is smooth; friction's tanh (v_c = 5 mrad/s) is stiff near
   rest, explicit in ODE, and needs h <= 0.5 ms there (docs/plant.md). */
static double default_inner_step(const irb140_drive_profile *prof, plant_integrator integ)
{
    int stiff = 0;
    for (int i = 0; i < prof->dof; ++i)
        stiff |= prof->joint[i].viscous > 0 || prof->joint[i].coulomb > 0 || prof->joint[i].rotor_inertia > 0;
    return integ == PLANT_EULER ? 1e-4 : stiff ? 5e-4 : 1e-3;
}

static int setup_sim(plant_loop *p, const double period)
{
    irb140_model m;
    irb140_drive_profile prof;
    if (cli_load_model("irb140-plant", p->opt.model, &m)) return 1;
    if (p->opt.payload && cli_add_payload("irb140-plant", p->opt.payload, &m)) return 1;
    if (cli_load_drive_profile("irb140-plant", p->opt.drives, p->opt.profile, &prof)) return 1;
    if (prof.dof != m.dof) {
        fprintf(stderr, "irb140-plant: profile %s has %d joints, the model %d\n", prof.name, prof.dof, m.dof);
        return 1;
    }
    const plant_integrator integ = (plant_integrator)plant_integrator_of_name(p->opt.integrator);
    if (!(p->opt.inner_step > 0)) p->opt.inner_step = default_inner_step(&prof, integ);
    int sub = (int)lround(period / p->opt.inner_step);
    if (sub < 1) sub = 1;
    if (plant_sim_init(&p->sim, &m, &prof, p->opt.q0, NULL, period / sub, sub, p->opt.seed)) {
        fprintf(stderr, "irb140-plant: out of memory\n");
        return 1;
    }
    plant_sim_set_integrator(&p->sim, integ);
    return 0;
}

int plant_loop_setup(plant_loop *p)
{
    const double period = 1.0 / p->opt.rate;
    if (setup_sim(p, period)) return 1;
    plant_node_init(&p->node, &p->sim, p->opt.lockstep, p->opt.watchdog, period, p->opt.verbose);
    if (p->opt.truth) {
        p->truth = fopen(p->opt.truth, "w");
        if (!p->truth) { perror("irb140-plant: fopen truth file"); return 1; }
        plant_truth_header(p->truth, &p->sim);
    }
    if (p->opt.lcm_url && plant_lcm_open(&p->lcm, p->opt.lcm_url, p->sim.model.dof)) return 1;
    return 0;
}

void plant_loop_advance(plant_loop *p)
{
    plant_sim_period(&p->sim);
    ++p->periods;
    plant_node_check_limits(&p->node);
    plant_drives_update(&p->sim.drives);
    if (p->truth) plant_truth_row(p->truth, &p->sim);
    if (p->lcm.lcm && p->periods % (unsigned long long)p->opt.truth_every == 0) plant_lcm_publish(&p->lcm, &p->sim);
    plant_node_report_faults(&p->node);
}

/* A SYNC: lockstep, one period; real time, the periods due by now on the locked grid. Then
   the answer, with the state at the SYNC's instant. */
static void on_sync(plant_loop *p, const irb140_can_frame *f)
{
    if (p->opt.lockstep) plant_loop_advance(p);
    else {
        plant_clock_note_sync_delay(&p->clock, f->timestamp_ns, p->sim.t);
        const unsigned long long due = plant_clock_sync(&p->clock, cli_monotonic_s(), p->periods);
        while (p->periods < due) plant_loop_advance(p);
    }
    plant_node_answer_sync(&p->node, p->periods);
}

/* Real time: the periods whose time has come without a SYNC, then the watchdog. */
static void run_due_periods(plant_loop *p)
{
    plant_clock_follow_grid(&p->clock, p->periods);
    while (plant_clock_tick_due(&p->clock)) {
        plant_loop_advance(p);
        plant_clock_ticked(&p->clock, p->periods);
    }
}

static void check_watchdog(plant_loop *p)
{
    if (!plant_node_watchdog_expired(&p->node, p->periods)) return;
    plant_node_watchdog_fire(&p->node);
    plant_clock_unlock(&p->clock); /* the periods locked to the next SYNC afresh */
}

static int run(plant_loop *p, volatile sig_atomic_t *stop)
{
    double next_hb = cli_monotonic_s();
    irb140_can_frame frames[16];
    plant_clock_init(&p->clock, p->node.period, cli_monotonic_s());
    while (!*stop) {
        if (p->opt.duration > 0 && p->sim.t >= p->opt.duration - 1e-9) break;
        const double now = cli_monotonic_s();
        if (now >= next_hb) { plant_node_send_heartbeats(&p->node, IRB140_NMT_OPERATIONAL); next_hb = now + 0.1; }
        double wait = p->opt.lockstep ? fmin(next_hb - now, 0.005) : fmin(p->clock.next_tick - now, next_hb - now);
        if (wait < 0) wait = 0;
        int n = irb140_can_receive_batch(p->node.bus, frames, 16, (long)(wait * 1e6));
        if (n == IRB140_E_SYSTEM) {
            if (errno == EINTR) continue;
            perror("irb140-plant: recvmmsg");
            return 1;
        }
        for (int k = 0; k < n; ++k)
            if (plant_node_take_frame(&p->node, &frames[k])) on_sync(p, &frames[k]);
        if (!p->opt.lockstep) run_due_periods(p);
        check_watchdog(p);
    }
    return 0;
}

static void summary(const plant_loop *p)
{
    plant_clock_report(&p->clock);
    if (p->opt.verbose)
        fprintf(stderr, "irb140-plant: stopped after %llu periods, %llu SYNC, %llu bad frames, "
                "%llu truth messages (%llu failed), %llu Richardson fallbacks\n",
                p->periods, p->node.syncs, p->node.bad_frames, p->lcm.sent, p->lcm.failed, p->sim.fallbacks);
}

int plant_loop_run_bus(plant_loop *p, volatile sig_atomic_t *stop)
{
    if (plant_node_open(&p->node, p->opt.bus)) return 1;
    fprintf(stderr, "irb140-plant: bus %s, %s; %s, %.0f Hz, profile %s\n", irb140_can_spec(p->node.bus),
            irb140_can_backend_name(p->node.bus), p->opt.lockstep ? "lockstep" : "real time", p->opt.rate,
            p->opt.profile);
    plant_node_send_heartbeats(&p->node, IRB140_NMT_BOOTUP);
    const int rc = run(p, stop);
    summary(p);
    return rc;
}

int plant_loop_close(plant_loop *p)
{
    int rc = 0;
    if (p->truth && fclose(p->truth)) { perror("irb140-plant: fclose truth file"); rc = 1; }
    p->truth = NULL;
    plant_node_close(&p->node);
    plant_lcm_close(&p->lcm);
    plant_sim_free(&p->sim);
    return rc;
}
