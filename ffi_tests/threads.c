/* Threads through the ABI: eight threads run the whole chain at once on one shared mesh and one
   shared heat solver and get bit-identical results to a single-threaded run; cancellation from
   inside a stage (from the progress callback) and from another thread returns CANCELLED and
   frees everything (valgrind checks the "frees"). */
#include "check.h"

#include <stdatomic.h>
#include <threads.h>
#include <time.h>

#define THREADS 8

/* What a run produced, as flat arrays compared byte for byte. */
typedef struct {
    double *field, *nodes, *visits, *axes;
    uint32_t *kinds;
    size_t n_field, n_nodes, n_visits, n_kinds;
    double *pipeline_visits;
    size_t n_pipeline_visits;
} run_result;

typedef struct {
    const appg_mesh *mesh;
    const appg_heat_solver *solver;
    run_result result;
} job;

static double *grab_doubles(appg_status (*get)(const void *, double *, size_t, size_t *, appg_error **),
                            const void *self, size_t *n) {
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, get(self, NULL, 0, n, &err));
    double *buf = malloc(*n * sizeof(double));
    CHECK(buf);
    size_t len = 0;
    OK(get(self, buf, *n, &len, &err));
    CHECK(len == *n);
    return buf;
}

/* The getters differ only in the handle type; these adapters give them one signature. */
static appg_status field_values(const void *f, double *b, size_t c, size_t *l, appg_error **e) {
    return appg_layer_field_values(f, b, c, l, e);
}
static appg_status lattice_nodes(const void *x, double *b, size_t c, size_t *l, appg_error **e) {
    return appg_lattice_nodes(x, b, c, l, e);
}
static appg_status path_xyz(const void *p, double *b, size_t c, size_t *l, appg_error **e) {
    return appg_path_visits_xyz(p, b, c, l, e);
}
static appg_status path_axes(const void *p, double *b, size_t c, size_t *l, appg_error **e) {
    return appg_path_visit_axes(p, b, c, l, e);
}

/* Every stage alone on the shared mesh and solver, then the one-call pipeline. */
static int run_chain(void *arg) {
    job *j = arg;
    run_result *r = &j->result;
    size_t nv = 0, len = 0;
    OK(appg_mesh_n_vertices(j->mesh, &nv, &err));
    appg_ends *ends = NULL;
    OK(appg_ends_select(j->mesh, -1, NULL, 0, NULL, 0, &ends, &err));
    appg_layer_field *field = NULL;
    appg_field_options fo = appg_field_options_default();
    OK(appg_heat_solver_layer_field(j->solver, ends, &fo, NULL, &field, &err));
    r->field = grab_doubles(field_values, field, &r->n_field);
    CHECK(r->n_field == nv);
    appg_slice_options so = appg_slice_options_default();
    appg_layers *layers = NULL, *adjusted = NULL;
    OK(appg_layers_slice(j->mesh, field, &so, NULL, &layers, &err));
    appg_graph *graph = NULL;
    OK(appg_graph_build(j->mesh, r->field, nv, layers, &graph, &err));
    appg_order *order = NULL;
    OK(appg_order_dfs(graph, layers, &order, &err));
    OK(appg_layers_adjust(layers, graph, order, &adjusted, &err));
    appg_lattice_options lo = appg_lattice_options_default();
    appg_lattice *lattice = NULL;
    OK(appg_lattice_build(NULL, adjusted, graph, order, &lo, NULL, &lattice, &err));
    r->nodes = grab_doubles(lattice_nodes, lattice, &r->n_nodes);
    appg_path_options po = appg_path_options_default();
    appg_path *path = NULL;
    OK(appg_path_build(lattice, graph, adjusted, &po, NULL, &path, &err));
    r->visits = grab_doubles(path_xyz, path, &r->n_visits);
    r->axes = grab_doubles(path_axes, path, &len);
    CHECK(len == r->n_visits);
    size_t n_nodes = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_visits(path, NULL, 0, &n_nodes, NULL, 0, &r->n_kinds, &err));
    uint32_t *visit_nodes = malloc(n_nodes * sizeof(uint32_t));
    r->kinds = malloc(r->n_kinds * sizeof(uint32_t));
    CHECK(visit_nodes && r->kinds);
    OK(appg_path_visits(path, visit_nodes, n_nodes, &len, r->kinds, r->n_kinds, &len, &err));
    free(visit_nodes);
    appg_path *whole = NULL;
    OK(appg_pipeline_run(j->mesh, NULL, NULL, &whole, &err)); /* the defaults: equalised field, 20 mm */
    r->pipeline_visits = grab_doubles(path_xyz, whole, &r->n_pipeline_visits);
    appg_path_free(whole);
    appg_path_free(path);
    appg_lattice_free(lattice);
    appg_layers_free(adjusted);
    appg_order_free(order);
    appg_graph_free(graph);
    appg_layers_free(layers);
    appg_layer_field_free(field);
    appg_ends_free(ends);
    return 0;
}

static int same_doubles(const double *a, size_t na, const double *b, size_t nb) {
    return na == nb && memcmp(a, b, na * sizeof(double)) == 0;
}

static int same_result(const run_result *a, const run_result *b) {
    return same_doubles(a->field, a->n_field, b->field, b->n_field) &&
           same_doubles(a->nodes, a->n_nodes, b->nodes, b->n_nodes) &&
           same_doubles(a->visits, a->n_visits, b->visits, b->n_visits) &&
           same_doubles(a->axes, a->n_visits, b->axes, b->n_visits) &&
           same_doubles(a->pipeline_visits, a->n_pipeline_visits, b->pipeline_visits, b->n_pipeline_visits) &&
           a->n_kinds == b->n_kinds && memcmp(a->kinds, b->kinds, a->n_kinds * sizeof(uint32_t)) == 0;
}

static void free_result(run_result *r) {
    free(r->field);
    free(r->nodes);
    free(r->visits);
    free(r->axes);
    free(r->kinds);
    free(r->pipeline_visits);
}

/* --- cancellation --- */

typedef struct {
    const appg_cancel_token *token;
    uint32_t cancel_stage; /* cancel at this stage's first within-stage report */
    uint32_t last_stage;
    double last_fraction;
    int reports, within_reports;
    atomic_int started, cancelled; /* the cross-thread handshake */
    double cancelled_ms;           /* when the other thread cancelled */
} watch;

static void cancel_within(void *userdata, uint32_t stage, const char *name, double fraction) {
    watch *w = userdata;
    CHECK(name != NULL && strlen(name) > 0 && fraction >= 0.0 && fraction <= 1.0);
    /* stages in order; fractions grow within a stage */
    CHECK(w->reports == 0 || stage > w->last_stage || (stage == w->last_stage && fraction > w->last_fraction));
    w->reports++;
    w->within_reports += fraction > 0.0 && fraction < 1.0;
    w->last_stage = stage;
    w->last_fraction = fraction;
    if (stage == w->cancel_stage && fraction > 0.0) OK(appg_cancel_token_cancel(w->token, &err));
}

/* Lets the other thread cancel as the heat method starts, and waits until it has. */
static void cancel_from_afar(void *userdata, uint32_t stage, const char *name, double fraction) {
    watch *w = userdata;
    (void)name;
    w->last_stage = stage;
    w->last_fraction = fraction;
    if (stage == 1 && fraction == 0.0) {
        atomic_store(&w->started, 1);
        while (!atomic_load(&w->cancelled)) thrd_yield();
    }
}

static double now_ms(void);

static int canceller(void *arg) {
    watch *w = arg;
    while (!atomic_load(&w->started)) thrd_yield();
    appg_error *err = NULL;
    int32_t status = appg_cancel_token_cancel(w->token, &err);
    w->cancelled_ms = now_ms();
    appg_error_free(err);
    atomic_store(&w->cancelled, 1);
    return status;
}

static double now_ms(void) {
    struct timespec t;
    timespec_get(&t, TIME_UTC);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

static void cancellation(const appg_mesh *mesh) {
    /* uncancelled: every long stage reports within-stage fractions */
    watch w = {0};
    w.cancel_stage = UINT32_MAX;
    appg_monitor watching = {cancel_within, &w, NULL};
    appg_path *path = NULL, *cleared = (appg_path *)&w;
    OK(appg_pipeline_run(mesh, NULL, &watching, &path, &err));
    CHECK(w.last_stage == 8 && w.within_reports >= 10);
    appg_path_free(path);

    /* cancelled from the callback at the first report inside the heat method, slicing, lattice, path */
    const uint32_t stages[] = {1, 3, 7, 8};
    for (size_t i = 0; i < sizeof stages / sizeof stages[0]; i++) {
        appg_cancel_token *token = NULL;
        OK(appg_cancel_token_new(&token, &err));
        watch c = {0};
        c.token = token;
        c.cancel_stage = stages[i];
        appg_monitor cancelling = {cancel_within, &c, token};
        cleared = (appg_path *)&w;
        EXPECT(APPG_STATUS_CANCELLED, "cancelled", appg_pipeline_run(mesh, NULL, &cancelling, &cleared, &err));
        CHECK(cleared == NULL);
        /* the run stopped at that report: nothing after it */
        CHECK(c.last_stage == stages[i] && c.last_fraction > 0.0 && c.last_fraction < 1.0);
        appg_cancel_token_free(token);
    }

    /* cancelled from another thread while the heat method runs */
    appg_cancel_token *token = NULL;
    OK(appg_cancel_token_new(&token, &err));
    watch far = {0};
    far.token = token;
    appg_monitor afar = {cancel_from_afar, &far, token};
    thrd_t t;
    CHECK(thrd_create(&t, canceller, &far) == thrd_success);
    cleared = (appg_path *)&w;
    EXPECT(APPG_STATUS_CANCELLED, "cancelled", appg_pipeline_run(mesh, NULL, &afar, &cleared, &err));
    double took = now_ms() - far.cancelled_ms;
    int rc = -1;
    CHECK(thrd_join(t, &rc) == thrd_success && rc == APPG_STATUS_OK);
    CHECK(cleared == NULL && far.last_stage == 1);
    printf("threads: cross-thread cancel returned CANCELLED in stage 1, %.2f ms after the cancel\n", took);
    appg_cancel_token_free(token);
    appg_cancel_token_free(NULL);
}

/* Each long stage called alone takes the same monitor: it reports its fractions (stage 0, its
   name) and a cancel from the callback at its first within-stage report stops it there. */
typedef struct {
    appg_cancel_token *token;
    int reports;
    double last;
    const char *name;
} alone;

static void cancel_alone(void *userdata, uint32_t stage, const char *name, double fraction) {
    alone *a = userdata;
    CHECK(stage == 0 && strcmp(name, a->name) == 0 && (a->reports == 0 || fraction > a->last));
    a->reports++;
    a->last = fraction;
    if (fraction > 0.0) OK(appg_cancel_token_cancel(a->token, &err));
}

static appg_monitor alone_monitor(alone *a, const char *name) {
    a->reports = 0;
    a->last = 0.0;
    a->name = name;
    appg_cancel_token_free(a->token);
    a->token = NULL;
    OK(appg_cancel_token_new(&a->token, &err));
    return (appg_monitor){cancel_alone, a, a->token};
}

/* The cancelled call returned CANCELLED at a within-stage report and cleared its output. */
#define CANCELLED_ALONE(a, out, call)                                             \
    do {                                                                          \
        out = (void *)&a;                                                         \
        EXPECT(APPG_STATUS_CANCELLED, "cancelled", call);                         \
        CHECK(out == NULL && a.reports >= 2 && a.last > 0.0 && a.last < 1.0);     \
    } while (0)

static void stages_alone(const appg_mesh *mesh, const appg_heat_solver *solver) {
    alone a = {0};
    appg_monitor m;
    appg_prototype_options po = appg_prototype_options_default();
    po.resolution.value = 16;
    po.smoothing_rounds = 2;
    appg_mesh *no_mesh = NULL;
    m = alone_monitor(&a, "prototype");
    CANCELLED_ALONE(a, no_mesh, appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &po, &m, &no_mesh, &err));
    appg_heat_options ho = appg_heat_options_default();
    appg_heat_solver *no_solver = NULL;
    m = alone_monitor(&a, "heat method: precompute");
    CANCELLED_ALONE(a, no_solver, appg_heat_solver_new(mesh, &ho, &m, &no_solver, &err));

    appg_ends *ends = NULL;
    OK(appg_ends_select(mesh, -1, NULL, 0, NULL, 0, &ends, &err));
    appg_field_options fo = appg_field_options_default();
    appg_layer_field *field = NULL, *no_field = NULL;
    m = alone_monitor(&a, "heat method: layer field");
    CANCELLED_ALONE(a, no_field, appg_heat_solver_layer_field(solver, ends, &fo, &m, &no_field, &err));
    OK(appg_heat_solver_layer_field(solver, ends, &fo, NULL, &field, &err));
    appg_slice_options so = appg_slice_options_default();
    appg_layers *layers = NULL, *no_layers = NULL, *adjusted = NULL;
    m = alone_monitor(&a, "slicing");
    CANCELLED_ALONE(a, no_layers, appg_layers_slice(mesh, field, &so, &m, &no_layers, &err));
    OK(appg_layers_slice(mesh, field, &so, NULL, &layers, &err));
    size_t nv = 0, len = 0;
    OK(appg_mesh_n_vertices(mesh, &nv, &err));
    double *values = malloc(nv * sizeof(double));
    CHECK(values != NULL);
    OK(appg_layer_field_values(field, values, nv, &len, &err));
    appg_graph *graph = NULL;
    OK(appg_graph_build(mesh, values, nv, layers, &graph, &err));
    appg_order *order = NULL;
    OK(appg_order_dfs(graph, layers, &order, &err));
    OK(appg_layers_adjust(layers, graph, order, &adjusted, &err));
    appg_lattice_options lo = appg_lattice_options_default();
    appg_lattice *lattice = NULL, *no_lattice = NULL;
    m = alone_monitor(&a, "lattice");
    CANCELLED_ALONE(a, no_lattice, appg_lattice_build(NULL, adjusted, graph, order, &lo, &m, &no_lattice, &err));
    OK(appg_lattice_build(NULL, adjusted, graph, order, &lo, NULL, &lattice, &err));
    appg_path_options pao = appg_path_options_default();
    appg_path *no_path = NULL;
    m = alone_monitor(&a, "path");
    CANCELLED_ALONE(a, no_path, appg_path_build(lattice, graph, adjusted, &pao, &m, &no_path, &err));
    appg_cancel_token_free(a.token);
    free(values);
    appg_lattice_free(lattice);
    appg_layers_free(adjusted);
    appg_order_free(order);
    appg_graph_free(graph);
    appg_layers_free(layers);
    appg_layer_field_free(field);
    appg_ends_free(ends);
    puts("threads: every long stage called alone reports and stops at a cancel");
}

int main(void) {
    appg_prototype_options po = appg_prototype_options_default();
    po.resolution.value = 16;
    po.smoothing_rounds = 2;
    appg_mesh *mesh = NULL;
    OK(appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &po, NULL, &mesh, &err));
    appg_heat_options ho = appg_heat_options_default();
    appg_heat_solver *solver = NULL;
    OK(appg_heat_solver_new(mesh, &ho, NULL, &solver, &err));

    job reference = {mesh, solver, {0}};
    CHECK(run_chain(&reference) == 0);
    CHECK(reference.result.n_visits > 300 && reference.result.n_pipeline_visits == reference.result.n_visits);
    job jobs[THREADS];
    thrd_t threads[THREADS];
    for (int i = 0; i < THREADS; i++) {
        jobs[i] = (job){mesh, solver, {0}};
        CHECK(thrd_create(&threads[i], run_chain, &jobs[i]) == thrd_success);
    }
    for (int i = 0; i < THREADS; i++) {
        int rc = 1;
        CHECK(thrd_join(threads[i], &rc) == thrd_success && rc == 0);
        CHECK(same_result(&jobs[i].result, &reference.result));
        free_result(&jobs[i].result);
    }
    printf("threads: %d threads on one mesh and one solver match the single run (%zu visits)\n", THREADS,
           reference.result.n_visits / 3);
    free_result(&reference.result);

    cancellation(mesh);
    stages_alone(mesh, solver);
    appg_heat_solver_free(solver);
    appg_mesh_free(mesh);
    puts("threads: ok");
    return 0;
}
