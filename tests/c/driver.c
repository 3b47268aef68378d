/* C test driver of pam.fmu: pam_driver [--so PATH] COMMAND...
 *   threads     8 instances with different parameters in 8 threads, bit-identical to
 *               the same runs done one after the other
 *   states      FMU-state round trips, serialization, corrupt and foreign bytes
 *   abuse       NULL instances and pointers, calls after errors: no crash, fmi2Error
 *   memory N    N instantiate/initialize/step/free cycles; prints resident memory
 * Prints "FAIL: ..." per failed check and exits 1 if any; the Python tests run it, in
 * the normal build, the ASan+UBSan build and (by hand) under valgrind. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host.h"
#include "pam_vr.h"

enum { NTHREADS = 8, THREAD_STEPS = 400 };

/* Holds the threads until all exist, so that the eight runs really overlap. */
typedef struct {
    pthread_mutex_t lock;
    pthread_cond_t go;
    int waiting, total;
} start_gate;

typedef struct {
    const fmi_api *f;
    run_plan plan;
    double *out;
    int done;
    log_sink sink;
    start_gate *gate;
} job;

static void wait_at(start_gate *g)
{
    pthread_mutex_lock(&g->lock);
    ++g->waiting;
    pthread_cond_broadcast(&g->go);
    while (g->waiting < g->total) pthread_cond_wait(&g->go, &g->lock);
    pthread_mutex_unlock(&g->lock);
}

static void *run_job(void *arg)
{
    job *j = (job *)arg;
    if (j->gate) wait_at(j->gate);
    j->done = host_run(j->f, &j->plan, j->out, &j->sink);
    return NULL;
}

static void test_threads(const fmi_api *f)
{
    const size_t per_run = (size_t)THREAD_STEPS * NOUT;
    double *sequential = calloc(NTHREADS * per_run, sizeof(double));
    double *parallel = calloc(NTHREADS * per_run, sizeof(double));
    job jobs[NTHREADS];
    pthread_t tid[NTHREADS];
    int started[NTHREADS];
    start_gate gate = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, 0, NTHREADS};
    if (!sequential || !parallel) {
        fail("out of memory");
        free(sequential), free(parallel);
        return;
    }
    for (int i = 0; i < NTHREADS; ++i) {
        memset(&jobs[i], 0, sizeof jobs[i]);
        jobs[i].f = f;
        jobs[i].plan = plan_variant(i, THREAD_STEPS);
        jobs[i].out = sequential + i * per_run;
        run_job(&jobs[i]);
        CHECK(jobs[i].done == THREAD_STEPS, "sequential run %d stopped after %d steps: %s", i,
              jobs[i].done, jobs[i].sink.last);
    }
    for (int i = 0; i < NTHREADS; ++i) {
        jobs[i].out = parallel + i * per_run;
        jobs[i].gate = &gate;
        started[i] = pthread_create(&tid[i], NULL, run_job, &jobs[i]) == 0;
        if (!started[i]) { /* the others must not wait for it */
            fail("pthread_create %d", i);
            pthread_mutex_lock(&gate.lock);
            gate.total--;
            pthread_cond_broadcast(&gate.go);
            pthread_mutex_unlock(&gate.lock);
        }
    }
    for (int i = 0; i < NTHREADS; ++i)
        if (started[i]) pthread_join(tid[i], NULL);
    for (int i = 0; i < NTHREADS; ++i) {
        CHECK(jobs[i].done == THREAD_STEPS, "threaded run %d stopped after %d steps", i,
              jobs[i].done);
        CHECK(memcmp(sequential + i * per_run, parallel + i * per_run, per_run * sizeof(double)) ==
                  0,
              "run %d differs between its thread and the sequential run", i);
        for (int k = i + 1; k < NTHREADS; ++k) /* a driver bug would make them all equal */
            CHECK(memcmp(sequential + i * per_run, sequential + k * per_run,
                         per_run * sizeof(double)) != 0,
                  "runs %d and %d are identical: the variants are not distinct", i, k);
    }
    printf("threads: %d runs of %d steps, bit-identical in threads and in sequence\n", NTHREADS,
           THREAD_STEPS);
    free(sequential);
    free(parallel);
}

static long resident_kb(void)
{
    long pages_total = 0, pages_resident = 0;
    FILE *fp = fopen("/proc/self/statm", "r");
    if (!fp) return -1;
    if (fscanf(fp, "%ld %ld", &pages_total, &pages_resident) != 2) pages_resident = -1;
    fclose(fp);
    return pages_resident < 0 ? -1 : pages_resident * (sysconf(_SC_PAGESIZE) / 1024);
}

/* One full life cycle, with every allocating path once: instance, solver, states,
 * serialized bytes, a reset and a rejected call. */
static void cycle(const fmi_api *f, int i)
{
    log_sink sink = {0, 0, ""};
    fmi2CallbackFunctions cb = host_callbacks(&sink);
    run_plan p = plan_variant(i % NTHREADS, 2);
    fmi2Component c = host_start(f, &cb, &p);
    if (!c) return;
    fmi2FMUstate s = NULL, copy = NULL;
    size_t size = 0;
    CHECK(host_steps(f, c, 0.0, 1e-3, 2, NULL) == 2, "cycle %d: steps failed", i);
    CHECK(f->GetFMUstate(c, &s) == fmi2OK, "cycle %d: get state", i);
    CHECK(f->SerializedFMUstateSize(c, s, &size) == fmi2OK, "cycle %d: state size", i);
    fmi2Byte *bytes = malloc(size);
    if (bytes && f->SerializeFMUstate(c, s, bytes, size) == fmi2OK)
        CHECK(f->DeSerializeFMUstate(c, bytes, size, &copy) == fmi2OK, "cycle %d: deserialize", i);
    free(bytes);
    CHECK(f->SetFMUstate(c, copy) == fmi2OK, "cycle %d: set state", i);
    CHECK(f->DoStep(c, 0.0, 1e-3, fmi2True) == fmi2Error, "cycle %d: a wrong time was accepted", i);
    CHECK(f->Reset(c) == fmi2OK, "cycle %d: reset", i);
    CHECK(f->FreeFMUstate(c, &s) == fmi2OK && f->FreeFMUstate(c, &copy) == fmi2OK,
          "cycle %d: free states", i);
    f->FreeInstance(c);
}

static void test_memory(const fmi_api *f, int cycles)
{
    long at_1000 = -1, at_100 = -1;
    for (int i = 1; i <= cycles && !failures; ++i) {
        cycle(f, i);
        if (i == 100) at_100 = resident_kb();
        if (i == 1000) at_1000 = resident_kb();
    }
    printf("memory: cycles %d rss_kb_100 %ld rss_kb_1000 %ld rss_kb_end %ld\n", cycles, at_100,
           at_1000, resident_kb());
}

int test_states(const fmi_api *f);
void test_forged(const fmi_api *f);
void test_abuse(const fmi_api *f);

int main(int argc, char **argv)
{
    const char *so = PAM_SO;
    int a = 1;
    if (argc > 2 && strcmp(argv[1], "--so") == 0) so = argv[2], a = 3;
    if (a >= argc) {
        printf("usage: %s [--so PATH] threads|states|abuse|memory N ...\n", argv[0]);
        return 2;
    }
    fmi_api f;
    if (fmi_load(&f, so)) return 1;
    for (; a < argc; ++a) {
        if (strcmp(argv[a], "threads") == 0)
            test_threads(&f);
        else if (strcmp(argv[a], "states") == 0)
            test_states(&f), test_forged(&f);
        else if (strcmp(argv[a], "abuse") == 0)
            test_abuse(&f);
        else if (strcmp(argv[a], "memory") == 0 && a + 1 < argc)
            test_memory(&f, atoi(argv[++a]));
        else {
            printf("unknown command %s\n", argv[a]);
            fmi_unload(&f);
            return 2;
        }
    }
    fmi_unload(&f);
    printf(failures ? "%d checks failed\n" : "all checks passed\n", failures);
    return failures ? 1 : 0;
}
