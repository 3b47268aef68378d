/* What the FMI 3.0 glue asks of a unit beyond fmu_unit.h: the FMI 3.0 type of each
 * variable of its table, the structural parameters among them, the independent variable,
 * array outputs whose lengths are structural parameters, and the time of the unit's next
 * event, at which a step may return early. An FMI 3.0 binary links one file that defines
 * fmi3_unit(). */
#ifndef FMI3_UNIT_H
#define FMI3_UNIT_H

#include "fmu_unit.h"

/* The FMI 3.0 types of the table's variables. An Enumeration is read and set as Int64. */
enum { FMI3_FLOAT64, FMI3_INT32, FMI3_INT64, FMI3_UINT64, FMI3_BOOLEAN };

/* A computed Float64 array: its length is the value of the structural parameter size_vr
 * (one <Dimension valueReference=.../> in modelDescription.xml). */
typedef struct {
    const char *name;
    unsigned vr, size_vr;
} fmi3_array;

/* The most arrays a unit may have: the glue keeps a pointer to each on its stack. */
#define FMI3_MAX_ARRAYS 8

typedef struct {
    const fmu_unit_class *unit;
    const char *token; /* the instantiationToken of modelDescription.xml */
    unsigned time_vr;  /* the independent variable, time */
    /* the structural parameters (UInt64, variability fixed: set in configuration mode
     * only), and the Integer variables that are Int32; every other Integer variable is an
     * Enumeration */
    const unsigned *structural;
    int nstructural;
    const unsigned *int32;
    int nint32;
    const fmi3_array *arrays;
    int narrays;
    /* every array's values at the unit's time, array k into values[k] (as long as its
     * structural parameter says); with no unit, those of config's initial state at t0 */
    void (*read_arrays)(const void *unit, const void *config, double t0, double *const values[]);
    /* the first event after the unit's time (beyond its drift allowance), or +inf */
    double (*next_event)(const void *unit);
} fmi3_unit_class;

const fmi3_unit_class *fmi3_unit(void);

#endif
