/* What the FMI glue asks of a simulation unit: its variables (one table, with each
 * value's place in the unit's one configuration block), its outputs, and a life cycle
 * of create, advance, read, save and restore. Every FMU of the project is the glue
 * linked with one unit, the one its fmu_unit() (FMI 2.0) or fmi3_unit() (FMI 3.0,
 * fmi3_unit.h) returns. Nothing here knows FMI's types. */
#ifndef FMU_UNIT_H
#define FMU_UNIT_H

#include <stddef.h>

enum { FMU_REAL = 0, FMU_INTEGER = 1, FMU_BOOLEAN = 2 };
enum { FMU_INPUT = 0, FMU_PARAMETER = 1 };

/* A settable variable. Real values are doubles in the configuration block, Integer and
 * Boolean values ints. */
typedef struct {
    const char *name;
    unsigned vr;
    int kind, causality;
    double start, min, max;
    int min_open; /* 1: the value must be strictly above min */
    const char *unit, *description;
    size_t offset; /* where the value lives in the configuration block */
} fmu_var;

/* The most computed variables a unit may have: the glue reads them into a buffer of
 * this size. */
#define FMU_MAX_OUTPUTS 64

/* What a unit's message reports. */
enum { FMU_LOG_ERROR, FMU_LOG_WARNING, FMU_LOG_EVENT, FMU_LOG_SOLVER };
typedef void (*fmu_log)(void *env, int level, const char *message);

typedef struct fmu_unit_class {
    const char *guid;
    const fmu_var *vars;
    int nvars;
    /* the computed variables: names, and references first_output_vr + index */
    const char *const *outputs;
    int noutputs;
    unsigned first_output_vr;
    size_t config_size;
    /* the combinations of values that single bounds cannot express: 0, or -1 with a
     * message naming the variables */
    int (*check)(const void *config, char *msg, size_t msg_len);
    /* a unit at t0 in its initial state; the configuration (checked) outlives it and
     * may change only in its inputs. NULL on failure, logged. */
    void *(*create)(const void *config, double t0, double rtol, fmu_log log, void *env);
    void (*destroy)(void *unit);
    /* 0, or -1 (logged) with the unit at the last time it reached */
    int (*advance)(void *unit, double t_end);
    double (*time)(const void *unit);
    void (*read_outputs)(const void *unit, double *out);
    /* the outputs of the initial state, before a unit exists */
    void (*start_outputs)(const void *config, double t0, double *out);
    /* the input of table row var has a new value in the configuration */
    void (*input_changed)(void *unit, int var);
    /* the primary data of a unit's state, as doubles: how many, save, and restore with
     * every value checked (0, or -1 with a message) */
    int (*state_size)(const void *config);
    void (*save)(const void *unit, double *state);
    int (*restore)(void *unit, const double *state, char *msg, size_t msg_len);
    /* a line of solver statistics for the logSolver category */
    void (*describe)(const void *unit, char *text, size_t len);
} fmu_unit_class;

/* The unit an FMI 2.0 binary is built with, for the FMI 2.0 glue: each FMU's binding
 * defines it in its one *_fmu.c. */
const fmu_unit_class *fmu_unit(void);

/* The table operations, for any unit's table. */
void fmu_table_defaults(const fmu_unit_class *cls, void *config);
double fmu_table_get(const fmu_unit_class *cls, const void *config, int row);
/* 0, or -1 with a message naming the variable and the value */
int fmu_table_set(const fmu_unit_class *cls, void *config, int row, double value, char *msg,
                  size_t msg_len);
/* every value within its bounds, then the unit's combinations */
int fmu_table_check(const fmu_unit_class *cls, const void *config, char *msg, size_t msg_len);
/* the table row of a value reference, or -1 */
int fmu_table_row(const fmu_unit_class *cls, unsigned vr);

#endif
