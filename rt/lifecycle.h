/*
 * Lifecycle of the executive, in the style of ros2_control and CiA 402 (docs/executive.md):
 *
 *   UNCONFIGURED --configured--> INACTIVE --activate--> ACTIVE --start--> ACTIVE (running)
 *        ACTIVE --deactivate--> INACTIVE           ACTIVE --program done--> ACTIVE (holding)
 *   any but UNCONFIGURED --quick_stop--> QUICK_STOP     any --fault--> FAULT
 *   QUICK_STOP, FAULT --reset--> INACTIVE      (nothing leaves FAULT on its own)
 *
 * INACTIVE: drives disabled, state read. ACTIVE: drives enabled, the controller runs (holding
 * the last reference, or running the program). QUICK_STOP: drives in quick stop, brakes
 * applied by the drives. FAULT: as QUICK_STOP, entered by a fault, with its reason kept.
 */
#ifndef IRB140_LIFECYCLE_H
#define IRB140_LIFECYCLE_H

typedef enum lifecycle_state {
    LC_UNCONFIGURED = 0,
    LC_INACTIVE = 1,
    LC_ACTIVE = 2,
    LC_QUICK_STOP = 3,
    LC_FAULT = 4
} lifecycle_state;

typedef enum lifecycle_event {
    LC_EV_CONFIGURED = 0,
    LC_EV_ACTIVATE,
    LC_EV_DEACTIVATE,
    LC_EV_START,
    LC_EV_PROGRAM_DONE,
    LC_EV_QUICK_STOP,
    LC_EV_FAULT,
    LC_EV_RESET,
    LC_EV_COUNT
} lifecycle_event;

typedef struct lifecycle {
    lifecycle_state state;
    int running;           /* ACTIVE: a program is executing */
    char reason[160];      /* why FAULT or QUICK_STOP was entered */
} lifecycle;

void lifecycle_init(lifecycle *lc);

/*
 * Apply an event. Returns 0 and updates `lc`, or -1 when the event is illegal in the current
 * state (lc unchanged; *why, if non-NULL, gets a static explanation). `reason` is kept for
 * FAULT and QUICK_STOP (may be NULL).
 */
int lifecycle_apply(lifecycle *lc, lifecycle_event ev, const char *reason, const char **why);

const char *lifecycle_state_name(lifecycle_state s);
const char *lifecycle_event_name(lifecycle_event e);

#endif
