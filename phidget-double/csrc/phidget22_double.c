/*
 * cablebot test double of libphidget22, Stepper channels only.
 *
 * Implements the Phidget_* / PhidgetStepper_* functions used by the Rust crates phidget 0.4.1 / phidget-sys 0.1.5
 * with the semantics of libphidget22 1.10 for the 1063 and STC100x boards, on simulated boards plugged in by the
 * cbdouble_* hooks (phidget22_double.h).
 *
 * Threads: a simulation thread ticks every 1 ms (scaled by the time scale) and moves each engaged axis on a
 * trapezoidal profile; a dispatcher thread runs the user's handlers, one event at a time, in queue order, with no
 * lock held (so handlers may call back into the library). One global mutex guards all state.
 */
#define _GNU_SOURCE
#include "phidget22_double.h"

#include <pthread.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- Phidget22 types and constants (values from phidget22.h / phidget-sys bindings) ---- */

typedef uint32_t PhidgetReturnCode;
typedef uint32_t Phidget_ChannelClass;
typedef uint32_t Phidget_ErrorEventCode;
typedef uint32_t PhidgetStepper_ControlMode;

#define EPHIDGET_OK 0
#define EPHIDGET_NOENT 2
#define EPHIDGET_TIMEOUT 3
#define EPHIDGET_NOMEMORY 6
#define EPHIDGET_UNSUPPORTED 20
#define EPHIDGET_INVALIDARG 21
#define EPHIDGET_DUPLICATE 27
#define EPHIDGET_UNEXPECTED 28
#define EPHIDGET_NOSPC 16
#define EPHIDGET_WRONGDEVICE 50
#define EPHIDGET_UNKNOWNVAL 51
#define EPHIDGET_NOTATTACHED 52
#define EPHIDGET_FAILSAFE 59

#define EEPHIDGET_FAILSAFE 4108
#define PHIDCHCLASS_STEPPER 27
#define CONTROL_MODE_STEP 0
#define CONTROL_MODE_RUN 1
#define PHIDGET_ANY (-1)

typedef struct cbd_channel *PhidgetHandle;
typedef struct cbd_channel *PhidgetStepperHandle;

typedef void (*Phidget_OnAttachCallback)(PhidgetHandle ch, void *ctx);
typedef void (*Phidget_OnDetachCallback)(PhidgetHandle ch, void *ctx);
typedef void (*Phidget_OnErrorCallback)(PhidgetHandle ch, void *ctx, Phidget_ErrorEventCode code,
                                        const char *description);
typedef void (*PhidgetStepper_OnPositionChangeCallback)(PhidgetStepperHandle ch, void *ctx, double position);
typedef void (*PhidgetStepper_OnVelocityChangeCallback)(PhidgetStepperHandle ch, void *ctx, double velocity);
typedef void (*PhidgetStepper_OnStoppedCallback)(PhidgetStepperHandle ch, void *ctx);

/* Every exported function of the real API is declared here, so -Wmissing-prototypes checks the definitions. */
#define API __attribute__((visibility("default")))

/* ---- Boards ---- */

/* Limits and defaults of libphidget22 1.10 (stepper.gen.c, initAfterOpen) for each simulated board. */
struct board_spec {
    int kind;
    const char *sku;
    const char *name;
    int is_vint;
    uint32_t data_interval, min_data_interval, max_data_interval;
    int64_t min_position, max_position;
    double max_velocity_limit;
    double min_acceleration, max_acceleration;
    double min_current, max_current, current;
    int has_holding_current;
    uint32_t min_failsafe, max_failsafe; /* 0 = no failsafe */
};

static const struct board_spec SPEC_1063 = {
    CBDOUBLE_KIND_1063, "1063", "PhidgetStepper Bipolar 1-Motor", 0, 256, 8, 60000,
    -549755813887LL, 549755813887LL, 32768, 4000, 1020000, 0.0542, 2.492, 1.0, 0, 0, 0,
};

static const struct board_spec SPEC_STC1005 = {
    CBDOUBLE_KIND_STC1005, "STC1005", "Stepper Phidget", 1, 250, 100, 60000,
    -1000000000000000LL, 1000000000000000LL, 115000, 2, 10000000, 0, 4.0, 1.0, 1, 500, 30000,
};

static const struct board_spec *spec_for(int kind) {
    switch (kind) {
    case CBDOUBLE_KIND_1063:
        return &SPEC_1063;
    case CBDOUBLE_KIND_STC1005:
        return &SPEC_STC1005;
    default:
        return NULL;
    }
}

struct device {
    int used, plugged;
    int32_t serial;
    int hub_port, channel;
    const struct board_spec *spec;
    struct cbd_channel *owner; /* the open channel attached to this board, if any */
    double count;              /* the controller's own position count (1/16 steps), open loop */
    double phys;               /* where the shaft really is */
    double vel;                /* counts/s */
};

#define MAX_DEVICES 128
static struct device devices[MAX_DEVICES];

/* ---- Channels (the handles given to the user) ---- */

#define CHANNEL_MAGIC 0x53545052u

struct cbd_channel {
    uint32_t magic;
    struct cbd_channel *next_all;
    /* addressing set by the user */
    int32_t serial;
    int hub_port, channel, is_hub_port_device;
    int open;
    int attached;    /* bound to a board: commands work */
    int attach_done; /* attach handler has run: getAttached / openWaitForAttachment see it */
    unsigned attach_gen;
    struct device *dev;
    /* library state, reset on every attach */
    int64_t offset;
    double rescale;
    int engaged;
    PhidgetStepper_ControlMode mode;
    int64_t target;        /* counts */
    double velocity_limit; /* counts/s; signed in RUN mode */
    double acceleration;   /* counts/s^2 */
    double current_limit, holding_current_limit;
    int holding_known;
    uint32_t data_interval;
    int failsafe_enabled, failsafe_tripped;
    double failsafe_period, failsafe_deadline; /* s, simulated time */
    /* cached values reported by the board */
    int64_t position;
    double velocity;
    int is_moving;
    /* simulation */
    int sim_moving;
    double next_data_time;
    /* handlers */
    Phidget_OnAttachCallback on_attach;
    void *on_attach_ctx;
    Phidget_OnDetachCallback on_detach;
    void *on_detach_ctx;
    Phidget_OnErrorCallback on_error;
    void *on_error_ctx;
    PhidgetStepper_OnPositionChangeCallback on_position;
    void *on_position_ctx;
    PhidgetStepper_OnVelocityChangeCallback on_velocity;
    void *on_velocity_ctx;
    PhidgetStepper_OnStoppedCallback on_stopped;
    void *on_stopped_ctx;
};

static struct cbd_channel *all_channels;

/* ---- Events ---- */

enum ev_kind { EV_ATTACH, EV_DETACH, EV_POSITION, EV_VELOCITY, EV_STOPPED, EV_ERROR };

struct event {
    struct event *next;
    struct cbd_channel *ch;
    enum ev_kind kind;
    unsigned gen;
    double value;
    Phidget_ErrorEventCode code;
    char desc[96];
};

static struct event *ev_head, *ev_tail;
static struct cbd_channel *dispatching; /* channel whose handler is running now */
static pthread_t dispatcher_thread;

/* ---- Globals ---- */

static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_cond_t changed; /* attach done, event delivered, queue drained */
static pthread_cond_t ev_ready;
static pthread_once_t once = PTHREAD_ONCE_INIT;

static double sim_time;   /* s */
static double time_scale = 1.0;
static double last_wall;  /* s, CLOCK_MONOTONIC, of the last simulation tick */

struct fail_entry {
    char name[64];
    PhidgetReturnCode code;
};
#define MAX_FAILS 32
static struct fail_entry fails[MAX_FAILS];
static int n_fails;

static __thread PhidgetReturnCode last_error;
static __thread char last_error_detail[256];

/* ---- Small helpers ---- */

static double wall_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static double dabs(double x) { return x < 0 ? -x : x; }

/* Round half away from zero, like roundl in the real library (no libm needed). */
static int64_t round_i64(double x) { return (int64_t)(x < 0 ? x - 0.5 : x + 0.5); }

static double dsqrt(double x) { return __builtin_sqrt(x); }

static double dist_sign(double x) { return x < 0 ? -1.0 : 1.0; }

static PhidgetReturnCode fail(PhidgetReturnCode code, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Record the calling thread's last error (Phidget_getLastError) and return it. */
static PhidgetReturnCode fail(PhidgetReturnCode code, const char *fmt, ...) {
    va_list ap;
    last_error = code;
    va_start(ap, fmt);
    vsnprintf(last_error_detail, sizeof last_error_detail, fmt, ap);
    va_end(ap);
    return code;
}

static void push_event(struct cbd_channel *ch, enum ev_kind kind, double value) {
    struct event *ev = calloc(1, sizeof *ev);
    if (ev == NULL)
        return;
    ev->ch = ch;
    ev->kind = kind;
    ev->gen = ch->attach_gen;
    ev->value = value;
    if (ev_tail)
        ev_tail->next = ev;
    else
        ev_head = ev;
    ev_tail = ev;
    pthread_cond_signal(&ev_ready);
}

static void push_error(struct cbd_channel *ch, Phidget_ErrorEventCode code, const char *desc) {
    push_event(ch, EV_ERROR, 0);
    if (ev_tail && ev_tail->ch == ch && ev_tail->kind == EV_ERROR) {
        ev_tail->code = code;
        snprintf(ev_tail->desc, sizeof ev_tail->desc, "%s", desc);
    }
}

/* Drop the channel's pending events (close/delete stop its dispatch, as in the real library). */
static void purge_events(struct cbd_channel *ch) {
    struct event **pp = &ev_head, *prev = NULL;
    while (*pp) {
        struct event *ev = *pp;
        if (ev->ch == ch) {
            *pp = ev->next;
            free(ev);
        } else {
            prev = ev;
            pp = &ev->next;
        }
    }
    ev_tail = prev;
    pthread_cond_broadcast(&changed);
}

/* Wait until no handler of `ch` runs, unless we are that handler's thread (it may close its own channel). */
static void wait_not_dispatching(struct cbd_channel *ch) {
    if (pthread_equal(pthread_self(), dispatcher_thread))
        return;
    while (dispatching == ch)
        pthread_cond_wait(&changed, &lock);
}

/* ---- Attach / detach ---- */

static int matches(const struct cbd_channel *ch, const struct device *d) {
    if (ch->is_hub_port_device)
        return 0; /* a stepper is a VINT device on a port, never the port itself */
    return (ch->serial == PHIDGET_ANY || ch->serial == d->serial) &&
           (ch->hub_port == PHIDGET_ANY || ch->hub_port == d->hub_port) &&
           (ch->channel == PHIDGET_ANY || ch->channel == d->channel);
}

/* What libphidget22 does on every attach: all settings back to the board's defaults. */
static void attach(struct cbd_channel *ch, struct device *d) {
    const struct board_spec *s = d->spec;
    ch->dev = d;
    d->owner = ch;
    ch->attached = 1;
    ch->attach_done = 0;
    ch->attach_gen++;
    ch->offset = 0;
    ch->rescale = 1.0;
    ch->engaged = 0;
    ch->mode = CONTROL_MODE_STEP;
    ch->target = 0;
    ch->velocity_limit = 10000;
    ch->acceleration = 10000;
    ch->current_limit = s->current;
    ch->holding_current_limit = 0;
    ch->holding_known = 0;
    ch->data_interval = s->data_interval;
    ch->failsafe_enabled = 0;
    ch->failsafe_tripped = 0;
    if (s->is_vint)
        d->count = 0; /* a VINT board's count restarts at 0 on every open */
    d->vel = 0;
    ch->position = round_i64(d->count);
    ch->velocity = 0;
    ch->is_moving = 0;
    ch->sim_moving = 0;
    ch->next_data_time = sim_time + ch->data_interval / 1000.0;
    push_event(ch, EV_ATTACH, 0);
}

static void try_attach_all(void) {
    struct cbd_channel *ch;
    for (ch = all_channels; ch; ch = ch->next_all) {
        int i;
        if (!ch->open || ch->attached)
            continue;
        for (i = 0; i < MAX_DEVICES; i++) {
            struct device *d = &devices[i];
            if (d->used && d->plugged && d->owner == NULL && matches(ch, d)) {
                attach(ch, d);
                break;
            }
        }
    }
}

/* Release the board (close or unplug): the board stops and disengages. */
static void unbind(struct cbd_channel *ch) {
    struct device *d = ch->dev;
    if (d) {
        d->vel = 0;
        d->owner = NULL;
    }
    ch->dev = NULL;
    ch->attached = 0;
    ch->attach_done = 0;
    ch->engaged = 0;
    ch->sim_moving = 0;
    ch->is_moving = 0;
}

static struct device *find_device(int32_t serial, int hub_port, int channel) {
    int i;
    for (i = 0; i < MAX_DEVICES; i++) {
        struct device *d = &devices[i];
        if (d->used && d->serial == serial && d->hub_port == hub_port && d->channel == channel)
            return d;
    }
    return NULL;
}

/* ---- Simulation ---- */

static double reported(const struct cbd_channel *ch, double count) { return (count + (double)ch->offset) * ch->rescale; }

/* Report position/velocity changes to the library cache and the handlers (what the board sends). */
static void report(struct cbd_channel *ch) {
    struct device *d = ch->dev;
    int64_t pos = round_i64(d->count);
    if (pos != ch->position) {
        ch->position = pos;
        push_event(ch, EV_POSITION, reported(ch, (double)pos));
    }
    if (d->vel != ch->velocity) {
        ch->velocity = d->vel;
        push_event(ch, EV_VELOCITY, d->vel * ch->rescale);
    }
}

/* One step of at most 1 ms: velocity follows the trapezoid (accelerate, cruise, brake to stop on the target). */
static void step_axis(struct cbd_channel *ch, double dt) {
    struct device *d = ch->dev;
    double v = d->vel, a = ch->acceleration, vdes, vnew, step, dist = 0, dv;
    int stepping = ch->mode == CONTROL_MODE_STEP;
    int moving;

    if (!ch->engaged) {
        d->vel = 0; /* an unpowered coil holds nothing and drives nothing */
    } else {
        if (stepping) {
            double vmax = dabs(ch->velocity_limit);
            double sgn = dist_sign((double)ch->target - d->count);
            double far = dabs((double)ch->target - d->count);
            double toward = v * sgn; /* speed toward the target */
            /* Fastest end-of-step speed from which braking at `a` still stops on the target, counting the
             * distance covered during this step: vb^2 = 2a(far - (toward + vb) dt / 2). */
            double disc = a * a * dt * dt + 8.0 * a * far - 4.0 * a * toward * dt;
            double vbrake = disc > 0 ? 0.5 * (dsqrt(disc) - a * dt) : 0;
            dist = (double)ch->target - d->count;
            if (vbrake < 0)
                vbrake = 0;
            vdes = sgn * (vmax < vbrake ? vmax : vbrake);
        } else {
            vdes = ch->velocity_limit;
        }
        dv = vdes - v;
        if (dv > a * dt)
            dv = a * dt;
        else if (dv < -a * dt)
            dv = -a * dt;
        vnew = v + dv;
        step = 0.5 * (v + vnew) * dt;
        if (stepping && dist != 0 && dabs(vnew) <= 4.0 * a * dt &&
            (dabs(dist - step) < 0.5 || (dist > 0 && step >= dist) || (dist < 0 && step <= dist))) {
            /* arrived: the board lands exactly on its target count */
            d->phys += dist;
            d->count = (double)ch->target;
            d->vel = 0;
            step = 0;
            vnew = 0;
        }
        d->count += step;
        d->phys += step;
        d->vel = vnew;
    }

    moving = d->vel != 0 || (ch->engaged && stepping && ch->velocity_limit != 0 && d->count != (double)ch->target);
    if (moving) {
        ch->sim_moving = 1;
    } else if (ch->sim_moving) {
        /* The board's final report, then Stopped. */
        ch->sim_moving = 0;
        report(ch);
        ch->is_moving = 0;
        push_event(ch, EV_STOPPED, 0);
        ch->next_data_time = sim_time + ch->data_interval / 1000.0;
    }
}

static void advance_locked(double seconds) {
    while (seconds > 1e-12) {
        double dt = seconds < 0.001 ? seconds : 0.001;
        struct cbd_channel *ch;
        seconds -= dt;
        sim_time += dt;
        for (ch = all_channels; ch; ch = ch->next_all) {
            if (!ch->attached || ch->dev == NULL)
                continue;
            step_axis(ch, dt);
            if (ch->failsafe_enabled && sim_time >= ch->failsafe_deadline) {
                ch->failsafe_enabled = 0;
                ch->failsafe_tripped = 1;
                ch->engaged = 0;
                step_axis(ch, 0); /* stop now: fires Stopped if it was moving */
                push_error(ch, EEPHIDGET_FAILSAFE, "Failsafe procedure initiated.");
            }
            if (sim_time + 1e-9 >= ch->next_data_time) {
                report(ch);
                ch->next_data_time += ch->data_interval / 1000.0;
                if (ch->next_data_time < sim_time)
                    ch->next_data_time = sim_time + ch->data_interval / 1000.0;
            }
        }
    }
}

static void *sim_main(void *arg) {
    (void)arg;
    for (;;) {
        struct timespec ts = {0, 1000000};
        double now, elapsed;
        nanosleep(&ts, NULL);
        pthread_mutex_lock(&lock);
        now = wall_now();
        elapsed = now - last_wall;
        last_wall = now;
        if (elapsed > 0.1)
            elapsed = 0.1; /* a stalled process does not jump the robot */
        advance_locked(elapsed * time_scale);
        pthread_mutex_unlock(&lock);
    }
    return NULL;
}

/* Still a live handle? (a handler may have deleted its own channel) */
static int listed(const struct cbd_channel *ch) {
    const struct cbd_channel *c;
    for (c = all_channels; c; c = c->next_all)
        if (c == ch)
            return 1;
    return 0;
}

static void *dispatch_main(void *arg) {
    (void)arg;
    pthread_mutex_lock(&lock);
    for (;;) {
        struct event *ev;
        struct cbd_channel *ch;
        while (ev_head == NULL)
            pthread_cond_wait(&ev_ready, &lock);
        ev = ev_head;
        ev_head = ev->next;
        if (ev_head == NULL)
            ev_tail = NULL;
        ch = ev->ch;
        dispatching = ch;
        switch (ev->kind) {
        case EV_ATTACH: {
            Phidget_OnAttachCallback f = ch->on_attach;
            void *ctx = ch->on_attach_ctx;
            pthread_mutex_unlock(&lock);
            if (f)
                f(ch, ctx);
            pthread_mutex_lock(&lock);
            if (listed(ch) && ch->attached && ch->attach_gen == ev->gen)
                ch->attach_done = 1;
            break;
        }
        case EV_DETACH: {
            Phidget_OnDetachCallback f = ch->on_detach;
            void *ctx = ch->on_detach_ctx;
            pthread_mutex_unlock(&lock);
            if (f)
                f(ch, ctx);
            pthread_mutex_lock(&lock);
            break;
        }
        case EV_POSITION: {
            PhidgetStepper_OnPositionChangeCallback f = ch->on_position;
            void *ctx = ch->on_position_ctx;
            pthread_mutex_unlock(&lock);
            if (f)
                f(ch, ctx, ev->value);
            pthread_mutex_lock(&lock);
            break;
        }
        case EV_VELOCITY: {
            PhidgetStepper_OnVelocityChangeCallback f = ch->on_velocity;
            void *ctx = ch->on_velocity_ctx;
            pthread_mutex_unlock(&lock);
            if (f)
                f(ch, ctx, ev->value);
            pthread_mutex_lock(&lock);
            break;
        }
        case EV_STOPPED: {
            PhidgetStepper_OnStoppedCallback f = ch->on_stopped;
            void *ctx = ch->on_stopped_ctx;
            pthread_mutex_unlock(&lock);
            if (f)
                f(ch, ctx);
            pthread_mutex_lock(&lock);
            break;
        }
        case EV_ERROR: {
            Phidget_OnErrorCallback f = ch->on_error;
            void *ctx = ch->on_error_ctx;
            pthread_mutex_unlock(&lock);
            if (f)
                f(ch, ctx, ev->code, ev->desc);
            pthread_mutex_lock(&lock);
            break;
        }
        }
        free(ev);
        dispatching = NULL;
        pthread_cond_broadcast(&changed);
    }
    return NULL;
}

static void init_once(void) {
    pthread_condattr_t attr;
    pthread_t sim;
    pthread_condattr_init(&attr);
    pthread_condattr_setclock(&attr, CLOCK_MONOTONIC);
    pthread_cond_init(&changed, &attr);
    pthread_cond_init(&ev_ready, NULL);
    pthread_condattr_destroy(&attr);
    last_wall = wall_now();
    if (pthread_create(&sim, NULL, sim_main, NULL) == 0)
        pthread_detach(sim);
    if (pthread_create(&dispatcher_thread, NULL, dispatch_main, NULL) == 0)
        pthread_detach(dispatcher_thread);
}

static void ensure_init(void) { pthread_once(&once, init_once); }

/* Wait on `changed` until *flag or the deadline (wall seconds; 0 = forever). Returns 1 if *flag. */
static int wait_flag_until(const int *flag, double deadline) {
    while (!*flag) {
        if (deadline > 0) {
            struct timespec ts;
            double now = wall_now();
            if (now >= deadline)
                return 0;
            ts.tv_sec = (time_t)deadline;
            ts.tv_nsec = (long)((deadline - (double)ts.tv_sec) * 1e9);
            pthread_cond_timedwait(&changed, &lock, &ts);
        } else {
            pthread_cond_wait(&changed, &lock);
        }
    }
    return 1;
}

/* Injected failure for `fn`? (cbdouble_fail_next). Called without the lock. */
static int injected(const char *fn, PhidgetReturnCode *code) {
    int i, hit = 0;
    pthread_mutex_lock(&lock);
    for (i = 0; i < n_fails; i++) {
        if (strcmp(fails[i].name, fn) == 0 || strcmp(fails[i].name, "*") == 0) {
            *code = fails[i].code;
            memmove(&fails[i], &fails[i + 1], (size_t)(n_fails - i - 1) * sizeof fails[0]);
            n_fails--;
            hit = 1;
            break;
        }
    }
    pthread_mutex_unlock(&lock);
    return hit;
}

/* Entry of every API function: start the threads, then honour an injected failure. */
#define ENTER()                                                                                                    \
    do {                                                                                                           \
        PhidgetReturnCode inj_;                                                                                    \
        ensure_init();                                                                                             \
        if (injected(__func__, &inj_))                                                                             \
            return fail(inj_, "%s: failure injected by cbdouble_fail_next", __func__);                            \
    } while (0)

static int valid(const struct cbd_channel *ch) { return ch != NULL && ch->magic == CHANNEL_MAGIC; }

#define CHECK_HANDLE(ch)                                                                                           \
    do {                                                                                                           \
        if (!valid(ch))                                                                                            \
            return fail(EPHIDGET_INVALIDARG, "%s: invalid handle", __func__);                                     \
    } while (0)

#define CHECK_PTR(p)                                                                                               \
    do {                                                                                                           \
        if ((p) == NULL)                                                                                           \
            return fail(EPHIDGET_INVALIDARG, "%s: NULL argument", __func__);                                      \
    } while (0)

/* Take the lock and require an attached channel (TESTATTACHED in the real library). */
#define LOCK_ATTACHED(ch)                                                                                          \
    do {                                                                                                           \
        pthread_mutex_lock(&lock);                                                                                 \
        if (!(ch)->attached) {                                                                                     \
            pthread_mutex_unlock(&lock);                                                                           \
            return fail(EPHIDGET_NOTATTACHED, "%s: channel is not attached", __func__);                           \
        }                                                                                                          \
    } while (0)

/* Setters also fail once the failsafe has fired, until the channel is reopened. */
#define LOCK_COMMAND(ch)                                                                                           \
    do {                                                                                                           \
        LOCK_ATTACHED(ch);                                                                                         \
        if ((ch)->failsafe_tripped) {                                                                              \
            pthread_mutex_unlock(&lock);                                                                           \
            return fail(EPHIDGET_FAILSAFE, "%s: failsafe has fired; reopen the channel", __func__);               \
        }                                                                                                          \
    } while (0)

#define UNLOCK_RETURN(code, ...)                                                                                   \
    do {                                                                                                           \
        pthread_mutex_unlock(&lock);                                                                               \
        return fail((code), __VA_ARGS__);                                                                          \
    } while (0)

#define UNLOCK_OK()                                                                                                \
    do {                                                                                                           \
        pthread_mutex_unlock(&lock);                                                                               \
        return EPHIDGET_OK;                                                                                        \
    } while (0)

/* ---- Library ---- */

API PhidgetReturnCode Phidget_getLibraryVersion(const char **libraryVersion);
API PhidgetReturnCode Phidget_getLibraryVersion(const char **libraryVersion) {
    ensure_init();
    CHECK_PTR(libraryVersion);
    *libraryVersion = "Phidget22 - Version 1.26 - cablebot test double (simulated steppers)";
    return EPHIDGET_OK;
}

API PhidgetReturnCode Phidget_getLibraryVersionNumber(const char **libraryVersionNumber);
API PhidgetReturnCode Phidget_getLibraryVersionNumber(const char **libraryVersionNumber) {
    ensure_init();
    CHECK_PTR(libraryVersionNumber);
    *libraryVersionNumber = "1.26";
    return EPHIDGET_OK;
}

static const char *describe(PhidgetReturnCode code) {
    switch (code) {
    case 0: return "Success";
    case 1: return "Not Permitted";
    case 2: return "No Such Entity";
    case 3: return "Timed Out";
    case 4: return "Op Interrupted";
    case 5: return "IO Issue";
    case 6: return "Memory Issue";
    case 7: return "Access (Permission) Issue";
    case 8: return "Address Issue";
    case 9: return "Resource Busy";
    case 10: return "Object Exists";
    case 11: return "Object is not a directory";
    case 12: return "Object is a directory";
    case 13: return "Invalid";
    case 14: return "Too many open files in system";
    case 15: return "Too many open files";
    case 16: return "Not enough space";
    case 17: return "File too Big";
    case 18: return "Read-only Filesystem";
    case 19: return "Read-only Object";
    case 20: return "Operation Not Supported";
    case 21: return "Invalid Argument";
    case 22: return "Try again";
    case 26: return "Not Empty";
    case 27: return "Duplicate";
    case 28: return "Unexpected Error";
    case 31: return "End of File";
    case 35: return "Connection Refused";
    case 37: return "Bad Credentials";
    case 40: return "No Such Device";
    case 41: return "Broken Pipe";
    case 44: return "Resolution Failure";
    case 45: return "Network Unavailable";
    case 46: return "Connection Reset";
    case 48: return "No route to host";
    case 50: return "Wrong Device";
    case 51: return "Unknown or Invalid Value";
    case 52: return "Device not Attached";
    case 53: return "Invalid or Unexpected Packet";
    case 54: return "Argument List Too Long";
    case 55: return "Bad Version";
    case 56: return "Closed";
    case 57: return "Not Configured";
    case 58: return "Keep Alive Failure";
    case 59: return "Failsafe Triggered";
    case 60: return "Invalid Value - Too High";
    case 61: return "Invalid Value - Too Low";
    case 62: return "Bad Power Supply";
    case 63: return "Power Cycle Required";
    case 64: return "Hall Sensor Error";
    case 65: return "Bad Current";
    case 66: return "Bad Connection";
    case 67: return "Negative Acknowledgement";
    default: return NULL;
    }
}

API PhidgetReturnCode Phidget_getErrorDescription(PhidgetReturnCode errorCode, const char **errorString);
API PhidgetReturnCode Phidget_getErrorDescription(PhidgetReturnCode errorCode, const char **errorString) {
    const char *s;
    ensure_init();
    CHECK_PTR(errorString);
    s = describe(errorCode);
    if (s == NULL)
        return fail(EPHIDGET_INVALIDARG, "unknown error code %u", errorCode);
    *errorString = s;
    return EPHIDGET_OK;
}

API PhidgetReturnCode Phidget_getLastError(PhidgetReturnCode *errorCode, const char **errorString, char *errorDetail,
                                           size_t *errorDetailLen);
API PhidgetReturnCode Phidget_getLastError(PhidgetReturnCode *errorCode, const char **errorString, char *errorDetail,
                                           size_t *errorDetailLen) {
    size_t need;
    ensure_init();
    CHECK_PTR(errorCode);
    *errorCode = last_error;
    if (errorString)
        *errorString = describe(last_error);
    need = strlen(last_error_detail) + 1;
    if (errorDetailLen) {
        if (errorDetail && *errorDetailLen > 0)
            snprintf(errorDetail, *errorDetailLen, "%s", last_error_detail);
        *errorDetailLen = need; /* with errorDetail NULL this tells the caller how big a buffer to pass */
    }
    return EPHIDGET_OK;
}

/* ---- Create / delete ---- */

API PhidgetReturnCode PhidgetStepper_create(PhidgetStepperHandle *ch);
API PhidgetReturnCode PhidgetStepper_create(PhidgetStepperHandle *ch) {
    struct cbd_channel *c;
    ENTER();
    CHECK_PTR(ch);
    c = calloc(1, sizeof *c);
    if (c == NULL)
        return fail(EPHIDGET_NOMEMORY, "out of memory");
    c->magic = CHANNEL_MAGIC;
    c->serial = PHIDGET_ANY;
    c->hub_port = PHIDGET_ANY;
    c->channel = PHIDGET_ANY;
    c->rescale = 1.0;
    pthread_mutex_lock(&lock);
    c->next_all = all_channels;
    all_channels = c;
    pthread_mutex_unlock(&lock);
    *ch = c;
    return EPHIDGET_OK;
}

static void close_locked(struct cbd_channel *ch) {
    if (!ch->open)
        return;
    ch->open = 0;
    if (ch->attached)
        unbind(ch); /* BP_CLOSERESET: the board stops and disengages; no detach event on close */
    purge_events(ch);
    wait_not_dispatching(ch);
    try_attach_all(); /* the freed board may go to another waiting channel */
}

API PhidgetReturnCode Phidget_close(PhidgetHandle ch);
API PhidgetReturnCode Phidget_close(PhidgetHandle ch) {
    ENTER();
    CHECK_HANDLE(ch);
    pthread_mutex_lock(&lock);
    close_locked(ch);
    UNLOCK_OK();
}

API PhidgetReturnCode PhidgetStepper_delete(PhidgetStepperHandle *ch);
API PhidgetReturnCode PhidgetStepper_delete(PhidgetStepperHandle *ch) {
    struct cbd_channel *c, **pp;
    ENTER();
    if (ch == NULL || *ch == NULL)
        return EPHIDGET_OK;
    c = *ch;
    CHECK_HANDLE(c);
    *ch = NULL;
    pthread_mutex_lock(&lock);
    close_locked(c);
    purge_events(c);
    wait_not_dispatching(c);
    for (pp = &all_channels; *pp; pp = &(*pp)->next_all) {
        if (*pp == c) {
            *pp = c->next_all;
            break;
        }
    }
    c->magic = 0;
    pthread_mutex_unlock(&lock);
    free(c);
    return EPHIDGET_OK;
}

/* ---- Addressing ---- */

API PhidgetReturnCode Phidget_setDeviceSerialNumber(PhidgetHandle ch, int32_t deviceSerialNumber);
API PhidgetReturnCode Phidget_setDeviceSerialNumber(PhidgetHandle ch, int32_t deviceSerialNumber) {
    ENTER();
    CHECK_HANDLE(ch);
    pthread_mutex_lock(&lock);
    ch->serial = deviceSerialNumber;
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_getDeviceSerialNumber(PhidgetHandle ch, int32_t *deviceSerialNumber);
API PhidgetReturnCode Phidget_getDeviceSerialNumber(PhidgetHandle ch, int32_t *deviceSerialNumber) {
    ENTER();
    CHECK_HANDLE(ch);
    CHECK_PTR(deviceSerialNumber);
    pthread_mutex_lock(&lock);
    *deviceSerialNumber = ch->attached ? ch->dev->serial : ch->serial;
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_setHubPort(PhidgetHandle ch, int hubPort);
API PhidgetReturnCode Phidget_setHubPort(PhidgetHandle ch, int hubPort) {
    ENTER();
    CHECK_HANDLE(ch);
    if (hubPort < PHIDGET_ANY || hubPort > 15)
        return fail(EPHIDGET_INVALIDARG, "hub port %d out of range", hubPort);
    pthread_mutex_lock(&lock);
    ch->hub_port = hubPort;
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_getHubPort(PhidgetHandle ch, int *hubPort);
API PhidgetReturnCode Phidget_getHubPort(PhidgetHandle ch, int *hubPort) {
    ENTER();
    CHECK_HANDLE(ch);
    CHECK_PTR(hubPort);
    pthread_mutex_lock(&lock);
    *hubPort = ch->attached ? ch->dev->hub_port : ch->hub_port;
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_setChannel(PhidgetHandle ch, int channel);
API PhidgetReturnCode Phidget_setChannel(PhidgetHandle ch, int channel) {
    ENTER();
    CHECK_HANDLE(ch);
    pthread_mutex_lock(&lock);
    ch->channel = channel;
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_getChannel(PhidgetHandle ch, int *channel);
API PhidgetReturnCode Phidget_getChannel(PhidgetHandle ch, int *channel) {
    ENTER();
    CHECK_HANDLE(ch);
    CHECK_PTR(channel);
    pthread_mutex_lock(&lock);
    *channel = ch->attached ? ch->dev->channel : ch->channel;
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_setIsHubPortDevice(PhidgetHandle ch, int isHubPortDevice);
API PhidgetReturnCode Phidget_setIsHubPortDevice(PhidgetHandle ch, int isHubPortDevice) {
    ENTER();
    CHECK_HANDLE(ch);
    if (isHubPortDevice != 0 && isHubPortDevice != 1)
        return fail(EPHIDGET_INVALIDARG, "isHubPortDevice must be 0 or 1");
    pthread_mutex_lock(&lock);
    ch->is_hub_port_device = isHubPortDevice;
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_getIsHubPortDevice(PhidgetHandle ch, int *isHubPortDevice);
API PhidgetReturnCode Phidget_getIsHubPortDevice(PhidgetHandle ch, int *isHubPortDevice) {
    ENTER();
    CHECK_HANDLE(ch);
    CHECK_PTR(isHubPortDevice);
    pthread_mutex_lock(&lock);
    *isHubPortDevice = ch->attached ? 0 : ch->is_hub_port_device;
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_getChannelClass(PhidgetHandle ch, Phidget_ChannelClass *channelClass);
API PhidgetReturnCode Phidget_getChannelClass(PhidgetHandle ch, Phidget_ChannelClass *channelClass) {
    ENTER();
    CHECK_HANDLE(ch);
    CHECK_PTR(channelClass);
    *channelClass = PHIDCHCLASS_STEPPER;
    return EPHIDGET_OK;
}

API PhidgetReturnCode Phidget_getDeviceSKU(PhidgetHandle ch, const char **deviceSKU);
API PhidgetReturnCode Phidget_getDeviceSKU(PhidgetHandle ch, const char **deviceSKU) {
    ENTER();
    CHECK_HANDLE(ch);
    CHECK_PTR(deviceSKU);
    LOCK_ATTACHED(ch);
    *deviceSKU = ch->dev->spec->sku;
    UNLOCK_OK();
}

/* ---- Open / close ---- */

API PhidgetReturnCode Phidget_open(PhidgetHandle ch);
API PhidgetReturnCode Phidget_open(PhidgetHandle ch) {
    ENTER();
    CHECK_HANDLE(ch);
    pthread_mutex_lock(&lock);
    ch->open = 1;
    try_attach_all();
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_openWaitForAttachment(PhidgetHandle ch, uint32_t timeout);
API PhidgetReturnCode Phidget_openWaitForAttachment(PhidgetHandle ch, uint32_t timeout) {
    double deadline;
    int ok;
    ENTER();
    CHECK_HANDLE(ch);
    deadline = timeout == 0 ? 0 : wall_now() + timeout / 1000.0;
    pthread_mutex_lock(&lock);
    ch->open = 1;
    try_attach_all();
    /* From inside a handler the attach event cannot run before we return: wait for the binding only. */
    ok = wait_flag_until(pthread_equal(pthread_self(), dispatcher_thread) ? &ch->attached : &ch->attach_done,
                         deadline);
    if (!ok) {
        close_locked(ch);
        UNLOCK_RETURN(EPHIDGET_TIMEOUT, "openWaitForAttachment: no matching device within %u ms", timeout);
    }
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_getIsOpen(PhidgetHandle ch, int *isOpen);
API PhidgetReturnCode Phidget_getIsOpen(PhidgetHandle ch, int *isOpen) {
    ENTER();
    CHECK_HANDLE(ch);
    CHECK_PTR(isOpen);
    pthread_mutex_lock(&lock);
    *isOpen = ch->open;
    UNLOCK_OK();
}

API PhidgetReturnCode Phidget_getAttached(PhidgetHandle ch, int *attached);
API PhidgetReturnCode Phidget_getAttached(PhidgetHandle ch, int *attached) {
    ENTER();
    CHECK_HANDLE(ch);
    CHECK_PTR(attached);
    pthread_mutex_lock(&lock);
    *attached = ch->attached && ch->attach_done;
    UNLOCK_OK();
}

/* ---- Handlers ---- */

#define SET_HANDLER(field, fptr, ctx)                                                                              \
    do {                                                                                                           \
        ENTER();                                                                                                   \
        CHECK_HANDLE(ch);                                                                                          \
        pthread_mutex_lock(&lock);                                                                                 \
        ch->field = (fptr);                                                                                        \
        ch->field##_ctx = (ctx);                                                                                   \
        UNLOCK_OK();                                                                                               \
    } while (0)

API PhidgetReturnCode Phidget_setOnAttachHandler(PhidgetHandle ch, Phidget_OnAttachCallback fptr, void *ctx);
API PhidgetReturnCode Phidget_setOnAttachHandler(PhidgetHandle ch, Phidget_OnAttachCallback fptr, void *ctx) {
    SET_HANDLER(on_attach, fptr, ctx);
}

API PhidgetReturnCode Phidget_setOnDetachHandler(PhidgetHandle ch, Phidget_OnDetachCallback fptr, void *ctx);
API PhidgetReturnCode Phidget_setOnDetachHandler(PhidgetHandle ch, Phidget_OnDetachCallback fptr, void *ctx) {
    SET_HANDLER(on_detach, fptr, ctx);
}

API PhidgetReturnCode Phidget_setOnErrorHandler(PhidgetHandle ch, Phidget_OnErrorCallback fptr, void *ctx);
API PhidgetReturnCode Phidget_setOnErrorHandler(PhidgetHandle ch, Phidget_OnErrorCallback fptr, void *ctx) {
    SET_HANDLER(on_error, fptr, ctx);
}

API PhidgetReturnCode PhidgetStepper_setOnPositionChangeHandler(PhidgetStepperHandle ch,
                                                                PhidgetStepper_OnPositionChangeCallback fptr,
                                                                void *ctx);
API PhidgetReturnCode PhidgetStepper_setOnPositionChangeHandler(PhidgetStepperHandle ch,
                                                                PhidgetStepper_OnPositionChangeCallback fptr,
                                                                void *ctx) {
    SET_HANDLER(on_position, fptr, ctx);
}

API PhidgetReturnCode PhidgetStepper_setOnVelocityChangeHandler(PhidgetStepperHandle ch,
                                                                PhidgetStepper_OnVelocityChangeCallback fptr,
                                                                void *ctx);
API PhidgetReturnCode PhidgetStepper_setOnVelocityChangeHandler(PhidgetStepperHandle ch,
                                                                PhidgetStepper_OnVelocityChangeCallback fptr,
                                                                void *ctx) {
    SET_HANDLER(on_velocity, fptr, ctx);
}

API PhidgetReturnCode PhidgetStepper_setOnStoppedHandler(PhidgetStepperHandle ch,
                                                         PhidgetStepper_OnStoppedCallback fptr, void *ctx);
API PhidgetReturnCode PhidgetStepper_setOnStoppedHandler(PhidgetStepperHandle ch,
                                                         PhidgetStepper_OnStoppedCallback fptr, void *ctx) {
    SET_HANDLER(on_stopped, fptr, ctx);
}

/* ---- Data interval ---- */

static PhidgetReturnCode set_data_interval(struct cbd_channel *ch, uint32_t ms, const char *fn) {
    const struct board_spec *s;
    LOCK_COMMAND(ch);
    s = ch->dev->spec;
    if (ms < s->min_data_interval || ms > s->max_data_interval)
        UNLOCK_RETURN(EPHIDGET_INVALIDARG, "%s: %u ms outside %u..%u", fn, ms, s->min_data_interval,
                      s->max_data_interval);
    ch->data_interval = ms;
    ch->next_data_time = sim_time + ms / 1000.0;
    UNLOCK_OK();
}

API PhidgetReturnCode PhidgetStepper_setDataInterval(PhidgetStepperHandle ch, uint32_t dataInterval);
API PhidgetReturnCode PhidgetStepper_setDataInterval(PhidgetStepperHandle ch, uint32_t dataInterval) {
    ENTER();
    CHECK_HANDLE(ch);
    return set_data_interval(ch, dataInterval, __func__);
}

API PhidgetReturnCode Phidget_setDataInterval(PhidgetHandle ch, uint32_t dataInterval);
API PhidgetReturnCode Phidget_setDataInterval(PhidgetHandle ch, uint32_t dataInterval) {
    ENTER();
    CHECK_HANDLE(ch);
    return set_data_interval(ch, dataInterval, __func__);
}

#define GETTER(name, type, expr)                                                                                   \
    API PhidgetReturnCode name(PhidgetStepperHandle ch, type *out);                                                \
    API PhidgetReturnCode name(PhidgetStepperHandle ch, type *out) {                                               \
        ENTER();                                                                                                   \
        CHECK_HANDLE(ch);                                                                                          \
        CHECK_PTR(out);                                                                                            \
        LOCK_ATTACHED(ch);                                                                                         \
        *out = (expr);                                                                                             \
        UNLOCK_OK();                                                                                               \
    }

/* Like GETTER, for values a board without the feature does not have. */
#define GETTER_IF(name, type, supported, expr)                                                                     \
    API PhidgetReturnCode name(PhidgetStepperHandle ch, type *out);                                                \
    API PhidgetReturnCode name(PhidgetStepperHandle ch, type *out) {                                               \
        ENTER();                                                                                                   \
        CHECK_HANDLE(ch);                                                                                          \
        CHECK_PTR(out);                                                                                            \
        LOCK_ATTACHED(ch);                                                                                         \
        if (!(supported))                                                                                          \
            UNLOCK_RETURN(EPHIDGET_UNSUPPORTED, "%s: not supported by %s", __func__, ch->dev->spec->sku);         \
        *out = (expr);                                                                                             \
        UNLOCK_OK();                                                                                               \
    }

GETTER(PhidgetStepper_getDataInterval, uint32_t, ch->data_interval)
GETTER(Phidget_getDataInterval, uint32_t, ch->data_interval)
GETTER(PhidgetStepper_getMinDataInterval, uint32_t, ch->dev->spec->min_data_interval)
GETTER(PhidgetStepper_getMaxDataInterval, uint32_t, ch->dev->spec->max_data_interval)

/* ---- Position, offset, rescale (positions in counts; reported = (count + offset) * rescale) ---- */

GETTER(PhidgetStepper_getPosition, double, reported(ch, (double)ch->position))
GETTER(PhidgetStepper_getTargetPosition, double, reported(ch, (double)ch->target))
GETTER(PhidgetStepper_getMinPosition, double,
       ((double)ch->dev->spec->min_position + (double)ch->offset) * dabs(ch->rescale))
GETTER(PhidgetStepper_getMaxPosition, double,
       ((double)ch->dev->spec->max_position + (double)ch->offset) * dabs(ch->rescale))
GETTER(PhidgetStepper_getRescaleFactor, double, ch->rescale)
GETTER(PhidgetStepper_getVelocity, double, ch->velocity * ch->rescale)
GETTER(PhidgetStepper_getIsMoving, int, ch->is_moving)
GETTER(PhidgetStepper_getEngaged, int, ch->engaged)
GETTER(PhidgetStepper_getControlMode, PhidgetStepper_ControlMode, ch->mode)

API PhidgetReturnCode PhidgetStepper_setTargetPosition(PhidgetStepperHandle ch, double targetPosition);
API PhidgetReturnCode PhidgetStepper_setTargetPosition(PhidgetStepperHandle ch, double targetPosition) {
    double counts;
    const struct board_spec *s;
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_COMMAND(ch);
    s = ch->dev->spec;
    counts = targetPosition / ch->rescale - (double)ch->offset;
    if (!(counts >= (double)s->min_position && counts <= (double)s->max_position))
        UNLOCK_RETURN(EPHIDGET_INVALIDARG, "target %g is outside the board's position range", targetPosition);
    ch->target = round_i64(counts);
    if (ch->engaged && ch->velocity_limit != 0 && (ch->position != ch->target || ch->mode == CONTROL_MODE_RUN))
        ch->is_moving = 1;
    UNLOCK_OK();
}

API PhidgetReturnCode PhidgetStepper_setRescaleFactor(PhidgetStepperHandle ch, double rescaleFactor);
API PhidgetReturnCode PhidgetStepper_setRescaleFactor(PhidgetStepperHandle ch, double rescaleFactor) {
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_ATTACHED(ch); /* library-side only: works after a failsafe too */
    if (rescaleFactor == 0 || rescaleFactor != rescaleFactor)
        UNLOCK_RETURN(EPHIDGET_INVALIDARG, "rescale factor must be non-zero");
    ch->rescale = rescaleFactor;
    UNLOCK_OK();
}

API PhidgetReturnCode PhidgetStepper_addPositionOffset(PhidgetStepperHandle ch, double positionOffset);
API PhidgetReturnCode PhidgetStepper_addPositionOffset(PhidgetStepperHandle ch, double positionOffset) {
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_ATTACHED(ch);
    ch->offset += round_i64(positionOffset / ch->rescale);
    UNLOCK_OK();
}

/* ---- Velocity and acceleration ---- */

/* STEP: a speed, |v| of the limit; RUN: signed, the sign is the direction (stepper.c in libphidget22). */
GETTER(PhidgetStepper_getVelocityLimit, double,
       ch->mode == CONTROL_MODE_STEP ? dabs(ch->velocity_limit * ch->rescale) : ch->velocity_limit * ch->rescale)
GETTER(PhidgetStepper_getMinVelocityLimit, double,
       ch->mode == CONTROL_MODE_STEP ? 0.0 : -ch->dev->spec->max_velocity_limit * dabs(ch->rescale))
GETTER(PhidgetStepper_getMaxVelocityLimit, double, ch->dev->spec->max_velocity_limit * dabs(ch->rescale))
GETTER(PhidgetStepper_getAcceleration, double, ch->acceleration * dabs(ch->rescale))
GETTER(PhidgetStepper_getMinAcceleration, double, ch->dev->spec->min_acceleration * dabs(ch->rescale))
GETTER(PhidgetStepper_getMaxAcceleration, double, ch->dev->spec->max_acceleration * dabs(ch->rescale))

API PhidgetReturnCode PhidgetStepper_setVelocityLimit(PhidgetStepperHandle ch, double velocityLimit);
API PhidgetReturnCode PhidgetStepper_setVelocityLimit(PhidgetStepperHandle ch, double velocityLimit) {
    double counts, max;
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_COMMAND(ch);
    max = ch->dev->spec->max_velocity_limit;
    counts = ch->mode == CONTROL_MODE_STEP ? velocityLimit / dabs(ch->rescale) : velocityLimit / ch->rescale;
    if (!(counts >= (ch->mode == CONTROL_MODE_STEP ? 0.0 : -max) && counts <= max))
        UNLOCK_RETURN(EPHIDGET_INVALIDARG, "velocity limit %g outside the board's range", velocityLimit);
    ch->velocity_limit = counts;
    if (ch->engaged && counts != 0 && ch->position != ch->target)
        ch->is_moving = 1;
    if (ch->mode == CONTROL_MODE_RUN) {
        /* The library turns RUN into a move to the end of the range. */
        if (counts > 0)
            ch->target = ch->dev->spec->max_position;
        else if (counts < 0)
            ch->target = ch->dev->spec->min_position;
        if (ch->engaged && counts != 0)
            ch->is_moving = 1;
    }
    UNLOCK_OK();
}

API PhidgetReturnCode PhidgetStepper_setAcceleration(PhidgetStepperHandle ch, double acceleration);
API PhidgetReturnCode PhidgetStepper_setAcceleration(PhidgetStepperHandle ch, double acceleration) {
    double counts;
    const struct board_spec *s;
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_COMMAND(ch);
    s = ch->dev->spec;
    counts = acceleration / dabs(ch->rescale);
    if (!(counts >= s->min_acceleration && counts <= s->max_acceleration))
        UNLOCK_RETURN(EPHIDGET_INVALIDARG, "acceleration %g outside the board's range", acceleration);
    ch->acceleration = counts;
    UNLOCK_OK();
}

API PhidgetReturnCode PhidgetStepper_setControlMode(PhidgetStepperHandle ch, PhidgetStepper_ControlMode controlMode);
API PhidgetReturnCode PhidgetStepper_setControlMode(PhidgetStepperHandle ch, PhidgetStepper_ControlMode controlMode) {
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_COMMAND(ch);
    if (controlMode != CONTROL_MODE_STEP && controlMode != CONTROL_MODE_RUN)
        UNLOCK_RETURN(EPHIDGET_INVALIDARG, "Specified ControlMode is unsupported by this device.");
    ch->mode = controlMode;
    UNLOCK_OK();
}

/* ---- Engage, currents ---- */

API PhidgetReturnCode PhidgetStepper_setEngaged(PhidgetStepperHandle ch, int engaged);
API PhidgetReturnCode PhidgetStepper_setEngaged(PhidgetStepperHandle ch, int engaged) {
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_COMMAND(ch);
    if (engaged != 0 && engaged != 1)
        UNLOCK_RETURN(EPHIDGET_INVALIDARG, "engaged must be 0 or 1");
    ch->engaged = engaged;
    if (engaged && ch->velocity_limit != 0 && (ch->position != ch->target || ch->mode == CONTROL_MODE_RUN))
        ch->is_moving = 1;
    UNLOCK_OK();
}

GETTER(PhidgetStepper_getCurrentLimit, double, ch->current_limit)
GETTER(PhidgetStepper_getMinCurrentLimit, double, ch->dev->spec->min_current)
GETTER(PhidgetStepper_getMaxCurrentLimit, double, ch->dev->spec->max_current)

API PhidgetReturnCode PhidgetStepper_setCurrentLimit(PhidgetStepperHandle ch, double currentLimit);
API PhidgetReturnCode PhidgetStepper_setCurrentLimit(PhidgetStepperHandle ch, double currentLimit) {
    const struct board_spec *s;
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_COMMAND(ch);
    s = ch->dev->spec;
    if (!(currentLimit >= s->min_current && currentLimit <= s->max_current))
        UNLOCK_RETURN(EPHIDGET_INVALIDARG, "current limit %g outside %g..%g A", currentLimit, s->min_current,
                      s->max_current);
    ch->current_limit = currentLimit;
    UNLOCK_OK();
}

API PhidgetReturnCode PhidgetStepper_getHoldingCurrentLimit(PhidgetStepperHandle ch, double *holdingCurrentLimit);
API PhidgetReturnCode PhidgetStepper_getHoldingCurrentLimit(PhidgetStepperHandle ch, double *holdingCurrentLimit) {
    ENTER();
    CHECK_HANDLE(ch);
    CHECK_PTR(holdingCurrentLimit);
    LOCK_ATTACHED(ch);
    if (!ch->dev->spec->has_holding_current)
        UNLOCK_RETURN(EPHIDGET_UNSUPPORTED, "%s has no holding current", ch->dev->spec->sku);
    if (!ch->holding_known)
        UNLOCK_RETURN(EPHIDGET_UNKNOWNVAL, "holding current limit has not been set");
    *holdingCurrentLimit = ch->holding_current_limit;
    UNLOCK_OK();
}

API PhidgetReturnCode PhidgetStepper_setHoldingCurrentLimit(PhidgetStepperHandle ch, double holdingCurrentLimit);
API PhidgetReturnCode PhidgetStepper_setHoldingCurrentLimit(PhidgetStepperHandle ch, double holdingCurrentLimit) {
    const struct board_spec *s;
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_COMMAND(ch);
    s = ch->dev->spec;
    if (!s->has_holding_current)
        UNLOCK_RETURN(EPHIDGET_UNSUPPORTED, "%s has no holding current", s->sku);
    if (!(holdingCurrentLimit >= s->min_current && holdingCurrentLimit <= s->max_current))
        UNLOCK_RETURN(EPHIDGET_INVALIDARG, "holding current %g outside %g..%g A", holdingCurrentLimit,
                      s->min_current, s->max_current);
    ch->holding_current_limit = holdingCurrentLimit;
    ch->holding_known = 1;
    UNLOCK_OK();
}

/* ---- Failsafe ---- */

GETTER_IF(PhidgetStepper_getMinFailsafeTime, uint32_t, ch->dev->spec->max_failsafe != 0,
          ch->dev->spec->min_failsafe)
GETTER_IF(PhidgetStepper_getMaxFailsafeTime, uint32_t, ch->dev->spec->max_failsafe != 0,
          ch->dev->spec->max_failsafe)

API PhidgetReturnCode PhidgetStepper_enableFailsafe(PhidgetStepperHandle ch, uint32_t failsafeTime);
API PhidgetReturnCode PhidgetStepper_enableFailsafe(PhidgetStepperHandle ch, uint32_t failsafeTime) {
    const struct board_spec *s;
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_COMMAND(ch);
    s = ch->dev->spec;
    if (s->max_failsafe == 0)
        UNLOCK_RETURN(EPHIDGET_UNSUPPORTED, "%s has no failsafe", s->sku);
    if (failsafeTime < s->min_failsafe || failsafeTime > s->max_failsafe)
        UNLOCK_RETURN(EPHIDGET_INVALIDARG, "failsafe time %u outside %u..%u ms", failsafeTime, s->min_failsafe,
                      s->max_failsafe);
    ch->failsafe_enabled = 1;
    ch->failsafe_period = failsafeTime / 1000.0;
    ch->failsafe_deadline = sim_time + ch->failsafe_period;
    UNLOCK_OK();
}

/* Only resetFailsafe restarts the timer; other commands do not (docs/PHIDGET.md). */
API PhidgetReturnCode PhidgetStepper_resetFailsafe(PhidgetStepperHandle ch);
API PhidgetReturnCode PhidgetStepper_resetFailsafe(PhidgetStepperHandle ch) {
    ENTER();
    CHECK_HANDLE(ch);
    LOCK_COMMAND(ch);
    if (ch->dev->spec->max_failsafe == 0)
        UNLOCK_RETURN(EPHIDGET_UNSUPPORTED, "%s has no failsafe", ch->dev->spec->sku);
    if (ch->failsafe_enabled)
        ch->failsafe_deadline = sim_time + ch->failsafe_period;
    UNLOCK_OK();
}

/* ---- Test hooks ---- */

API uint32_t cbdouble_plug(int32_t serial, int hub_port, int channel, int kind) {
    const struct board_spec *s = spec_for(kind);
    struct device *d;
    int i;
    ensure_init();
    if (s == NULL)
        return EPHIDGET_INVALIDARG;
    pthread_mutex_lock(&lock);
    d = find_device(serial, hub_port, channel);
    if (d && d->plugged) {
        pthread_mutex_unlock(&lock);
        return EPHIDGET_DUPLICATE;
    }
    if (d == NULL) {
        for (i = 0; i < MAX_DEVICES && devices[i].used; i++)
            ;
        if (i == MAX_DEVICES) {
            pthread_mutex_unlock(&lock);
            return EPHIDGET_NOSPC;
        }
        d = &devices[i];
        memset(d, 0, sizeof *d);
        d->used = 1;
        d->serial = serial;
        d->hub_port = hub_port;
        d->channel = channel;
    }
    d->spec = s;
    d->plugged = 1;
    d->count = 0; /* powered up: the board counts from 0; the shaft stays where it is */
    d->vel = 0;
    d->owner = NULL;
    try_attach_all();
    pthread_mutex_unlock(&lock);
    return EPHIDGET_OK;
}

static void unplug_locked(struct device *d) {
    struct cbd_channel *ch = d->owner;
    d->plugged = 0;
    if (ch) {
        unbind(ch);
        push_event(ch, EV_DETACH, 0);
    }
    d->vel = 0;
}

API uint32_t cbdouble_unplug(int32_t serial, int hub_port, int channel) {
    struct device *d;
    ensure_init();
    pthread_mutex_lock(&lock);
    d = find_device(serial, hub_port, channel);
    if (d == NULL || !d->plugged) {
        pthread_mutex_unlock(&lock);
        return EPHIDGET_NOENT;
    }
    unplug_locked(d);
    pthread_mutex_unlock(&lock);
    return EPHIDGET_OK;
}

API void cbdouble_set_time_scale(double scale) {
    ensure_init();
    pthread_mutex_lock(&lock);
    time_scale = scale > 0 ? scale : 0;
    pthread_mutex_unlock(&lock);
}

API double cbdouble_time_scale(void) {
    double s;
    ensure_init();
    pthread_mutex_lock(&lock);
    s = time_scale;
    pthread_mutex_unlock(&lock);
    return s;
}

API double cbdouble_sim_time(void) {
    double t;
    ensure_init();
    pthread_mutex_lock(&lock);
    t = sim_time;
    pthread_mutex_unlock(&lock);
    return t;
}

API void cbdouble_advance(double ms) {
    ensure_init();
    if (!(ms > 0))
        return;
    pthread_mutex_lock(&lock);
    advance_locked(ms / 1000.0);
    pthread_mutex_unlock(&lock);
}

API uint32_t cbdouble_fail_next(const char *function_name, uint32_t code) {
    const char *name = function_name && function_name[0] ? function_name : "*";
    ensure_init();
    if (code == 0 || strlen(name) >= sizeof fails[0].name)
        return EPHIDGET_INVALIDARG;
    pthread_mutex_lock(&lock);
    if (n_fails == MAX_FAILS) {
        pthread_mutex_unlock(&lock);
        return EPHIDGET_NOSPC;
    }
    snprintf(fails[n_fails].name, sizeof fails[n_fails].name, "%s", name);
    fails[n_fails].code = code;
    n_fails++;
    pthread_mutex_unlock(&lock);
    return EPHIDGET_OK;
}

API void cbdouble_reset(void) {
    int i;
    ensure_init();
    pthread_mutex_lock(&lock);
    for (i = 0; i < MAX_DEVICES; i++) {
        if (devices[i].used && devices[i].plugged)
            unplug_locked(&devices[i]);
        memset(&devices[i], 0, sizeof devices[i]);
    }
    n_fails = 0;
    time_scale = 1.0;
    sim_time = 0;
    last_wall = wall_now();
    pthread_mutex_unlock(&lock);
}

API uint32_t cbdouble_true_position(int32_t serial, int hub_port, int channel, double *counts) {
    struct device *d;
    ensure_init();
    if (counts == NULL)
        return EPHIDGET_INVALIDARG;
    pthread_mutex_lock(&lock);
    d = find_device(serial, hub_port, channel);
    if (d)
        *counts = d->phys;
    pthread_mutex_unlock(&lock);
    return d ? EPHIDGET_OK : EPHIDGET_NOENT;
}

API uint32_t cbdouble_slip(int32_t serial, int hub_port, int channel, double counts) {
    struct device *d;
    ensure_init();
    pthread_mutex_lock(&lock);
    d = find_device(serial, hub_port, channel);
    if (d)
        d->phys += counts;
    pthread_mutex_unlock(&lock);
    return d ? EPHIDGET_OK : EPHIDGET_NOENT;
}

API uint32_t cbdouble_wait_idle(uint32_t timeout_ms) {
    double deadline;
    ensure_init();
    deadline = timeout_ms == 0 ? 0 : wall_now() + timeout_ms / 1000.0;
    pthread_mutex_lock(&lock);
    while (ev_head != NULL || dispatching != NULL) {
        struct timespec ts;
        if (deadline > 0 && wall_now() >= deadline) {
            pthread_mutex_unlock(&lock);
            return EPHIDGET_TIMEOUT;
        }
        if (deadline > 0) {
            ts.tv_sec = (time_t)deadline;
            ts.tv_nsec = (long)((deadline - (double)ts.tv_sec) * 1e9);
            pthread_cond_timedwait(&changed, &lock, &ts);
        } else {
            pthread_cond_wait(&changed, &lock);
        }
    }
    pthread_mutex_unlock(&lock);
    return EPHIDGET_OK;
}
