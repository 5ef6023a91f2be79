/**
 * @file sync.h
 * @brief The SYNC object (CiA 301 7.2.5): producer and consumer, configured by
 *        0x1005 (COB-ID SYNC: bits 0..28 the CAN-ID, bit 29 a 29-bit id, bit 30 = this node
 *        produces SYNC), 0x1006 (communication cycle period in µs; 0 = no SYNC produced, no
 *        timeout checked) and 0x1019 (synchronous counter overflow value, CiA 301 7.5.2.22).
 *
 *  | 0x1019  | SYNC frame                                                        |
 *  |---------|-------------------------------------------------------------------|
 *  | 0       | length 0                                                          |
 *  | 2..240  | length 1: a counter, 1 at the first SYNC, +1 at each, after the   |
 *  |         | overflow value back to 1 (1, 2, ..., N, 1, 2, ...)                |
 *  | 1, >240 | reserved: refused                                                 |
 *
 * The producer sends a SYNC every 0x1006 µs from its first call; the consumer checks
 * each SYNC's length against 0x1019 (wrong: EMCY 0x8240, "unexpected SYNC data length") and,
 * from the first SYNC on, reports once when none came for 1.5 × 0x1006 (as CANopenNode). A
 * producer is also a consumer of its own SYNCs: irb140_co_sync_produce() hands the counter
 * the local PDOs need. Both work only in PRE-OPERATIONAL and OPERATIONAL (the NMT state is an
 * argument). Time is given to every call (now_ns); nothing reads a clock.
 */
#ifndef IRB140_CANOPEN_SYNC_H
#define IRB140_CANOPEN_SYNC_H

#include <stdint.h>
#include "irb140/can/can.h"
#include "irb140/canopen/canopen.h"
#include "irb140/canopen/od.h"

#ifdef __cplusplus
extern "C" {
#endif

#define IRB140_CO_SYNC_OVERFLOW_MAX 240u

typedef struct irb140_co_sync {
    uint32_t cob_id;      /**< 0x1005 */
    uint32_t period_us;   /**< 0x1006 */
    uint8_t overflow;     /**< 0x1019 */
    uint8_t counter;      /**< the counter of the last SYNC sent or received (0: none yet) */
    int restart;          /**< producer: the next produce call starts the period */
    int64_t next_ns;      /**< producer: when the next SYNC is due */
    int monitoring;       /**< consumer: a SYNC came, so its absence is an error */
    int timeout_reported;
    int64_t last_ns;      /**< consumer: when the last SYNC came */
    uint32_t timeout_us;  /**< consumer: no SYNC for this long is a timeout; 0: 1.5 × 0x1006 */
} irb140_co_sync;

typedef enum irb140_co_sync_event_kind {
    IRB140_CO_SYNC_EV_SYNC = 1,    /**< a SYNC (sent or received): `counter` (0 without one) */
    IRB140_CO_SYNC_EV_LENGTH,      /**< a SYNC of the wrong length: EMCY `emcy_code` 0x8240 */
    IRB140_CO_SYNC_EV_TIMEOUT      /**< no SYNC for `elapsed_ns` > 1.5 × 0x1006 (or timeout_us) */
} irb140_co_sync_event_kind;

typedef struct irb140_co_sync_event {
    irb140_co_sync_event_kind kind;
    uint8_t counter;
    uint8_t len;          /**< LENGTH: the length received */
    uint16_t emcy_code;   /**< LENGTH: IRB140_CO_EMCY_SYNC_LENGTH; TIMEOUT: IRB140_CO_EMCY_COMMUNICATION */
    int64_t elapsed_ns;   /**< TIMEOUT: since the last SYNC */
    int64_t t_ns;
} irb140_co_sync_event;

/** Check the three objects (COB-ID: an 11-bit id not restricted, or 29-bit with bit 29; 0x1019
    0 or 2..240) and set up; counter 0. The fields may be the storage of OD entries. */
int irb140_co_sync_init(irb140_co_sync *s, uint32_t cob_id_1005, uint32_t period_us_1006, uint8_t overflow_1019,
                        const char **reason);
/** Nonzero when 0x1005 bit 30 makes this node the SYNC producer. */
int irb140_co_sync_is_producer(const irb140_co_sync *s);

/**
 * Checks of a write (for an OD write hook); 0 or the SDO abort code. 0x1005: INVALID_VALUE for
 * a restricted or malformed id, or a new CAN-ID while the node produces SYNC (bit 30 set before
 * and after: CiA 301 7.5.2.5). 0x1019: INVALID_VALUE for 1 or above 240, DATA_STORE_STATE
 * (0x08000022) while 0x1006 is not 0 (CiA 301 7.5.2.22).
 */
uint32_t irb140_co_sync_check_cob_id(const irb140_co_sync *s, uint32_t cob_id);
uint32_t irb140_co_sync_check_overflow(const irb140_co_sync *s, uint8_t overflow);
/** Apply a write that passed its check. A new COB-ID, period or overflow value restarts the
    producer: its period counts from the next produce call and the counter from 1. */
void irb140_co_sync_set_cob_id(irb140_co_sync *s, uint32_t cob_id);
void irb140_co_sync_set_period(irb140_co_sync *s, uint32_t period_us);
void irb140_co_sync_set_overflow(irb140_co_sync *s, uint8_t overflow);
/** Producer: start again (NMT reset, or back from STOPPED): as after a new period. */
void irb140_co_sync_restart(irb140_co_sync *s);
/**
 * Producer: returns 1 with `out` the SYNC to send and *ev (may be NULL) its counter when one is
 * due at now_ns, 0 when none is (not the producer, period 0, NMT state without SYNC, or the
 * call that starts the period: the first SYNC goes one period after it, with counter 1). A
 * late call sends one SYNC and keeps the phase when less than a period late.
 */
int irb140_co_sync_produce(irb140_co_sync *s, uint8_t nmt_state, int64_t now_ns, irb140_can_frame *out,
                           irb140_co_sync_event *ev, const char **reason);
/**
 * Consumer: returns 1 with *ev a SYNC event for a SYNC of the right length, 0 when the frame
 * is not a SYNC (another id) or the NMT state takes none, IRB140_E_INVAL with *ev a LENGTH
 * event for a SYNC of the wrong length.
 */
int irb140_co_sync_receive(irb140_co_sync *s, const irb140_can_frame *frame, uint8_t nmt_state, int64_t now_ns,
                           irb140_co_sync_event *ev, const char **reason);
/** Consumer: returns 1 once with *ev a TIMEOUT event when no SYNC came for more than 1.5 × 0x1006. */
int irb140_co_sync_process(irb140_co_sync *s, uint8_t nmt_state, int64_t now_ns, irb140_co_sync_event *ev);

/** Stateless codec: a SYNC on `cob_id` (0x1005's id bits) with `counter` when overflow != 0. */
int irb140_co_sync_encode(uint32_t cob_id, uint8_t overflow, uint8_t counter, irb140_can_frame *frame,
                          const char **reason);
/** Stateless codec: *counter = the SYNC's counter (0 for an empty SYNC); IRB140_E_INVAL when the
    length does not match 0x1019 (0 bytes for overflow 0, else 1 byte). The counter's value is
    not checked (as CANopenNode: the producer's sequence is its own). */
int irb140_co_sync_decode(const irb140_can_frame *frame, uint8_t overflow, uint8_t *counter, const char **reason);

/** The OD entries of 0x1005 (UNSIGNED32), 0x1006 (UNSIGNED32) and 0x1019 (UNSIGNED8), all VAR
    rw, into entries[cap] (3; to be placed in index order); IRB140_E_RANGE when cap < 3. */
int irb140_co_sync_entries(irb140_co_sync *s, irb140_co_entry *entries, int cap);
/** A hook for SDO writes of 0x1005, 0x1006 and 0x1019: the checks above, then the set functions. */
int irb140_co_sync_attach(irb140_co_sync *s, irb140_co_od *od);

#ifdef __cplusplus
}
#endif
#endif
