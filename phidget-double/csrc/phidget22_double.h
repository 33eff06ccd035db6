/*
 * cablebot test double of libphidget22 (Stepper channels only): test hooks.
 *
 * The Phidget22 API itself (Phidget_*, PhidgetStepper_*) is defined in phidget22_double.c with the prototypes
 * of the real phidget22.h; this header declares only what a test adds on top of it.
 */
#ifndef CABLEBOT_PHIDGET22_DOUBLE_H
#define CABLEBOT_PHIDGET22_DOUBLE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Kinds of simulated board; the limits and defaults are those of libphidget22 for that board. */
#define CBDOUBLE_KIND_1063 1    /* USB PhidgetStepper Bipolar 1-Motor: no failsafe, no holding current */
#define CBDOUBLE_KIND_STC1005 2 /* VINT stepper (STC100x limits): failsafe, holding current */

/* Plug a board in. A channel already open with a matching address attaches (attach handler fires).
 * Returns 0, 21 (invalid kind) or 27 (already plugged). A board that was unplugged keeps its shaft position. */
uint32_t cbdouble_plug(int32_t serial, int hub_port, int channel, int kind);

/* Unplug a board: its channel detaches (detach handler fires) and stays open, so a later plug re-attaches it.
 * Returns 0 or 2 (no such board plugged). */
uint32_t cbdouble_unplug(int32_t serial, int hub_port, int channel);

/* Simulated seconds per wall second (default 1). 0 freezes the simulation; then only cbdouble_advance moves it. */
void cbdouble_set_time_scale(double scale);
double cbdouble_time_scale(void);

/* Simulated time in seconds since the library was loaded (or since cbdouble_reset). */
double cbdouble_sim_time(void);

/* Run the simulation for `ms` simulated milliseconds now, on the calling thread (events are queued, not run). */
void cbdouble_advance(double ms);

/* Make the next call of `function_name` (e.g. "PhidgetStepper_setTargetPosition"; NULL or "*" = any API
 * function except the error/version queries) return `code` without doing anything. Calls queue up.
 * Returns 0 or 21 (code 0). */
uint32_t cbdouble_fail_next(const char *function_name, uint32_t code);

/* Unplug every board (detach handlers fire), forget them, clear pending failures, time scale 1, sim time 0. */
void cbdouble_reset(void);

/* Where the shaft really is, in 1/16 steps (the board's own count plus any slip, and kept across resets of the
 * board's count). Returns 0 or 2 (unknown board). */
uint32_t cbdouble_true_position(int32_t serial, int hub_port, int channel, double *counts);

/* Move the shaft by `counts` without the controller knowing (a missed step, a back-driven drum). 0 or 2. */
uint32_t cbdouble_slip(int32_t serial, int hub_port, int channel, double counts);

/* Wait until every queued event has been delivered to its handler. 0 (0 ms = wait forever) or 3 (timeout). */
uint32_t cbdouble_wait_idle(uint32_t timeout_ms);

#ifdef __cplusplus
}
#endif

#endif
