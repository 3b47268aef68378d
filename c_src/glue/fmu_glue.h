/* What the FMI 2.0 and FMI 3.0 glues share: the part of an instance that does not depend
 * on the FMI version (the unit, its configuration, the experiment, the log switches), and
 * the operations on it that both versions define alike: logging, the call-sequence check
 * against a rule, the experiment's checks, the start of the unit, the arguments of a step,
 * the store of a value, and FMU states (fmu_state.c). Each glue embeds an fmu_instance as
 * the first member of its own instance and names its functions in the messages, so that
 * each version's messages carry its own function names. No globals. */
#ifndef FMU_GLUE_H
#define FMU_GLUE_H

#include <stddef.h>

#include "fmu_unit.h"

/* The statuses of both versions: fmi2Status and fmi3Status agree on these four. */
enum { FMU_OK = 0, FMU_WARNING = 1, FMU_DISCARD = 2, FMU_ERROR = 3 };

/* The LogCategories of every modelDescription.xml of the project, in its order. */
enum { LOG_ERROR, LOG_WARNING, LOG_EVENTS, LOG_SOLVER, LOG_NCATEGORIES };

/* Format checking of the message functions. mingw builds use mingw's C99 printf
 * (__USE_MINGW_ANSI_STDIO), which GCC knows as gnu_printf rather than msvcrt's printf. */
#if defined(__MINGW32__)
#define PAM_PRINTF(fmt, args) __attribute__((format(gnu_printf, fmt, args)))
#elif defined(__GNUC__)
#define PAM_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define PAM_PRINTF(fmt, args)
#endif

typedef struct fmu_instance fmu_instance;

/* What the shared code must know of an FMI version. */
typedef struct {
    /* the state an error leaves an instance in: FMI 2.0's error state, FMI 3.0's
     * terminated one */
    unsigned error_state;
    const char *(*state_name)(unsigned state);
    /* hands a finished message to the master's logger */
    void (*emit)(const fmu_instance *fi, int status, const char *category, const char *text);
    /* the character the master's logger gives a meaning to, doubled in every message:
     * '%' for FMI 2.0's printf-like logger, '#' for FMI 3.0's value references */
    char escape;
    /* whether an FMU state taken in state st holds a running unit: 0 no, 1 yes, 2 either
     * (a state that errors can reach), -1 st is none of this version's states */
    int (*holds_unit)(unsigned st);
} fmu_glue;

struct fmu_instance {
    const fmu_glue *glue;
    const fmu_unit_class *cls;
    const char *token; /* the GUID or instantiation token the instance was created with */
    char *name;
    unsigned state;
    int log_on[LOG_NCATEGORIES];
    void *config; /* the one configuration block: parameters and inputs */
    void *unit;   /* the running unit, from the end of initialization */
    double t_start, t_stop, rtol;
    int stop_defined;
    double t_last_success;
};

/* -- logging (fmu_glue.c) */

/* Logs through the glue's logger if the category is on. The text may hold the escape
 * character. */
void fmu_logf(fmu_instance *fi, int status, int category, const char *fmt, ...) PAM_PRINTF(4, 5);
/* Logs an error, moves the instance to the version's error state, returns FMU_ERROR. */
int fmu_fail(fmu_instance *fi, const char *fmt, ...) PAM_PRINTF(2, 3);
/* The index of a log category of the model descriptions, or -1. */
int fmu_log_category(const char *name);
/* A unit's messages into the instance's log categories (an fmu_log for create). */
void fmu_unit_message(void *env, int level, const char *message);
/* The categories named (all of them if n is 0) on or off: FMU_OK or FMU_ERROR, logged. */
int fmu_set_debug_logging(fmu_instance *fi, const char *fn, int on, size_t n,
                          const char *const categories[]);

/* -- the call-sequence rules: 1 if allowed is a mask that holds the instance's state,
 * else logs "fn: not allowed in state '...'", moves to the error state, returns 0 */
int fmu_allowed(fmu_instance *fi, const char *fn, unsigned allowed);

/* -- life cycle (fmu_glue.c) */

/* Fills in fi (its glue, state and log switches already set) with its own copy of name
 * and a configuration of defaults; 0, or -1 when memory runs out, for the caller to
 * report through an instance that does not need the memory. */
int fmu_open(fmu_instance *fi, const fmu_unit_class *cls, const char *token, const char *name);
void fmu_close(fmu_instance *fi);
/* Back to the values of a fresh instance: no unit, the defaults, no experiment. */
void fmu_defaults(fmu_instance *fi);
/* The experiment's tolerance, start and stop, each checked: FMU_OK or FMU_ERROR. */
int fmu_experiment(fmu_instance *fi, const char *fn, int tolerance_defined, double tolerance,
                   double start, int stop_defined, double stop);
/* The end of initialization: the whole configuration checked, the unit created. */
int fmu_start(fmu_instance *fi, const char *fn);
/* The checks of a communication step from t of length h, and where it ends (the stop
 * time where the master meant it): FMU_OK or FMU_ERROR. */
int fmu_step_end(fmu_instance *fi, const char *fn, double t, double h, double *t_end);
/* Advances the unit to t_end and logs its statistics: 0, or -1 with t_last_success the
 * time it reached. */
int fmu_advance(fmu_instance *fi, double t_end);

/* -- values (fmu_glue.c) */

/* The index of vr among the unit's computed variables, or -1. */
int fmu_output_index(const fmu_instance *fi, unsigned vr);
/* Outputs and locals at the instance's time (before a unit exists, those of the initial
 * state of the values set so far), in the unit's output order. */
void fmu_current_outputs(fmu_instance *fi, double *out);
/* The array arguments of a get or set: 1, or logs and returns 0. */
int fmu_arguments_ok(fmu_instance *fi, const char *fn, const void *vr, size_t nvr,
                     const void *values);
/* Stores value into table row row, within its bounds, and tells a running unit of a new
 * input: FMU_OK or FMU_ERROR. */
int fmu_store(fmu_instance *fi, const char *fn, int row, double value);

/* -- FMU states of primary data (fmu_state.c); each returns FMU_OK or FMU_ERROR. fn names
 * the calling function in messages; serialize names the size function too. */
int fmu_state_get(fmu_instance *fi, const char *fn, void **state);
int fmu_state_set(fmu_instance *fi, const char *fn, void *state);
int fmu_state_free(fmu_instance *fi, const char *fn, void **state);
int fmu_state_size(fmu_instance *fi, const char *fn, void *state, size_t *size);
int fmu_state_serialize(fmu_instance *fi, const char *fn, const char *size_fn, void *state,
                        unsigned char *bytes, size_t size);
int fmu_state_deserialize(fmu_instance *fi, const char *fn, const unsigned char *bytes, size_t size,
                          void **state);

#endif
