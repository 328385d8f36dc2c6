/* Every stage alone through the ABI, on a coarse two-branch prototype: heat method (from several
   threads), slicing, graph, orders (and the validator on host-edited orders), curve adjust. */
#include "check.h"

#include <threads.h>

#define THREADS 4

typedef struct {
    const appg_heat_solver *solver;
    const uint32_t *sources;
    size_t n_sources;
    double *out;
    size_t n;
} solve_job;

static int solve(void *arg) {
    solve_job *job = arg;
    size_t len = 0;
    OK(appg_heat_solver_distance(job->solver, job->sources, job->n_sources, job->out, job->n, &len, &err));
    return len == job->n ? 0 : 1;
}

static double *grab_field(const appg_layer_field *f, size_t nv) {
    double *values = malloc(nv * sizeof(double));
    size_t len = 0;
    CHECK(values);
    OK(appg_layer_field_values(f, values, nv, &len, &err));
    CHECK(len == nv);
    return values;
}

/* Sum over consecutive layers of every branch of the distance between their seams. */
static double seam_steps(const appg_layers *layers, const uint32_t *branch_curves, const uint32_t *branch_offsets,
                         size_t n_branches) {
    size_t n_xyz = 0, n_off = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_layers_points(layers, NULL, 0, &n_xyz, NULL, 0, &n_off, &err));
    double *xyz = malloc(n_xyz * sizeof(double));
    uint32_t *off = malloc(n_off * sizeof(uint32_t));
    CHECK(xyz && off);
    OK(appg_layers_points(layers, xyz, n_xyz, &n_xyz, off, n_off, &n_off, &err));
    double total = 0;
    for (size_t b = 0; b < n_branches; b++) {
        for (uint32_t k = branch_offsets[b] + 1; k < branch_offsets[b + 1]; k++) {
            const double *p = xyz + 3 * off[branch_curves[k - 1]], *q = xyz + 3 * off[branch_curves[k]];
            total += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
        }
    }
    free(xyz);
    free(off);
    return total;
}

static int progress_calls;

/* Counts the stage starts (fraction 0), which come in order. */
static void on_progress(void *userdata, uint32_t stage, const char *name, double fraction) {
    int *calls = userdata;
    CHECK(name != NULL && strlen(name) > 0 && fraction >= 0.0 && fraction <= 1.0);
    if (fraction == 0.0) {
        CHECK(stage == (uint32_t)*calls); /* stages in order */
        (*calls)++;
    }
}

int main(void) {
    appg_prototype_options po = appg_prototype_options_default();
    po.resolution.value = 16;
    po.smoothing_rounds = 2;
    appg_mesh *mesh = NULL;
    OK(appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &po, NULL, &mesh, &err));
    size_t nv = 0, len = 0;
    OK(appg_mesh_n_vertices(mesh, &nv, &err));
    appg_ends *ends = NULL;
    OK(appg_ends_select(mesh, -1, NULL, 0, NULL, 0, &ends, &err));
    size_t n_source = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_ends_source(ends, NULL, 0, &n_source, &err));
    uint32_t *source = malloc(n_source * sizeof(uint32_t));
    CHECK(source);
    OK(appg_ends_source(ends, source, n_source, &len, &err));

    /* --- heat method --- */
    appg_heat_options ho = appg_heat_options_default();
    CHECK(ho.time_step_factor > 0.0 && ho.boundary <= APPG_HEAT_BOUNDARY_AVERAGE);
    appg_heat_solver *solver = NULL;
    OK(appg_heat_solver_new(mesh, &ho, NULL, &solver, &err));
    double *dist = malloc(nv * sizeof(double));
    CHECK(dist);
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "needs", appg_heat_solver_distance(solver, source, n_source, dist, nv - 1, &len, &err));
    CHECK(len == nv);
    OK(appg_heat_solver_distance(solver, source, n_source, dist, nv, &len, &err));
    double far = 0;
    for (size_t i = 0; i < n_source; i++) CHECK(dist[source[i]] == 0.0);
    for (size_t v = 0; v < nv; v++) far = fmax(far, dist[v]);
    CHECK(far > 650.0 && far < 900.0); /* 700 mm high, leaves leaning out */

    /* the intrinsic Delaunay triangulation: close on this well-shaped mesh */
    CHECK(ho.intrinsic_delaunay == 0);
    appg_heat_options intrinsic_ho = ho;
    intrinsic_ho.intrinsic_delaunay = 1;
    appg_heat_solver *intrinsic_solver = NULL;
    OK(appg_heat_solver_new(mesh, &intrinsic_ho, NULL, &intrinsic_solver, &err));
    double *intrinsic_dist = malloc(nv * sizeof(double));
    CHECK(intrinsic_dist);
    OK(appg_heat_solver_distance(intrinsic_solver, source, n_source, intrinsic_dist, nv, &len, &err));
    double largest_change = 0;
    for (size_t v = 0; v < nv; v++) largest_change = fmax(largest_change, fabs(intrinsic_dist[v] - dist[v]));
    CHECK(largest_change < 0.01 * far);
    free(intrinsic_dist);
    appg_heat_solver_free(intrinsic_solver);

    /* the same solve from several threads on one solver: bit-identical */
    thrd_t threads[THREADS];
    solve_job jobs[THREADS];
    for (int t = 0; t < THREADS; t++) {
        jobs[t] = (solve_job){solver, source, n_source, malloc(nv * sizeof(double)), nv};
        CHECK(jobs[t].out && thrd_create(&threads[t], solve, &jobs[t]) == thrd_success);
    }
    for (int t = 0; t < THREADS; t++) {
        int rc = 1;
        CHECK(thrd_join(threads[t], &rc) == thrd_success && rc == 0);
        CHECK(memcmp(jobs[t].out, dist, nv * sizeof(double)) == 0);
        free(jobs[t].out);
    }

    const uint32_t bad_source[] = {(uint32_t)nv + 5};
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "does not exist", appg_heat_solver_distance(solver, bad_source, 1, dist, nv, &len, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "empty", appg_heat_solver_distance(solver, source, 0, dist, nv, &len, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`solver`", appg_heat_solver_distance(NULL, source, n_source, dist, nv, &len, &err));
    appg_heat_solver *no_solver = NULL;
    appg_heat_options bad_ho = ho;
    bad_ho.boundary = 3;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "3 is not a known heat boundary condition", appg_heat_solver_new(mesh, &bad_ho, NULL, &no_solver, &err));
    bad_ho = ho;
    bad_ho.time_step_factor = -1;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "time_step_factor", appg_heat_solver_new(mesh, &bad_ho, NULL, &no_solver, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`options`", appg_heat_solver_new(mesh, NULL, NULL, &no_solver, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_heat_solver_new(NULL, &ho, NULL, &no_solver, &err));
    CHECK(no_solver == NULL);

    appg_layer_field *field = NULL;
    appg_field_options fo = appg_field_options_default();
    CHECK(fo.kind == APPG_FIELD_EQUALISED && fo.spacing.kind == APPG_SPACING_INTERVAL && fo.spacing.value == 20.0);
    OK(appg_heat_solver_layer_field(solver, ends, &fo, NULL, &field, &err));
    double interval = 0;
    OK(appg_layer_field_interval(field, &interval, &err));
    CHECK(interval == 20.0);
    double sink_values[2];
    uint32_t sink_layers[2];
    OK(appg_layer_field_sink_values(field, sink_values, 2, &len, &err));
    CHECK(len == 2);
    OK(appg_layer_field_sink_layers(field, sink_layers, 2, &len, &err));
    CHECK(len == 2);
    for (int s = 0; s < 2; s++) CHECK_NEAR(sink_values[s], 20.0 * sink_layers[s], 1e-6); /* sinks are isolines */
    char text[4096];
    OK(appg_layer_field_warnings(field, text, sizeof text, &len, &err));
    CHECK(len == strlen(text) + 1);
    double *values = grab_field(field, nv);
    for (size_t i = 0; i < n_source; i++) CHECK_NEAR(values[source[i]], 0.0, 1e-9);
    appg_layer_field *no_field = NULL;
    appg_field_options bad_fo = fo;
    bad_fo.kind = 5;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "5 is not a known field kind", appg_heat_solver_layer_field(solver, ends, &bad_fo, NULL, &no_field, &err));
    bad_fo = fo;
    bad_fo.spacing.value = 0.0;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "spacing.interval", appg_heat_solver_layer_field(solver, ends, &bad_fo, NULL, &no_field, &err));
    bad_fo.spacing.value = NAN;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "NaN", appg_heat_solver_layer_field(solver, ends, &bad_fo, NULL, &no_field, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`ends`", appg_heat_solver_layer_field(solver, NULL, &fo, NULL, &no_field, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`options`", appg_heat_solver_layer_field(solver, ends, NULL, NULL, &no_field, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`field`", appg_layer_field_values(NULL, values, nv, &len, &err));
    CHECK(no_field == NULL);

    /* --- slicing --- */
    appg_slice_options so = appg_slice_options_default();
    CHECK(so.min_loop_length == 0.0 && so.saddle_clearance == 0.05);
    appg_layers *layers = NULL;
    OK(appg_layers_slice(mesh, field, &so, NULL, &layers, &err));
    size_t n_curves = 0, n_levels = 0;
    OK(appg_layers_n_curves(layers, &n_curves, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_layers_levels(layers, NULL, 0, &n_levels, &err));
    CHECK(n_levels > 20 && n_curves > n_levels); /* ~700 mm in 20 mm layers, two branches */
    double *levels = malloc(n_levels * sizeof(double));
    appg_curve_info *info = malloc(n_curves * sizeof(appg_curve_info));
    CHECK(levels && info);
    OK(appg_layers_levels(layers, levels, n_levels, &len, &err));
    for (size_t k = 1; k < n_levels; k++) CHECK(levels[k] > levels[k - 1]);
    OK(appg_layers_curves(layers, info, n_curves, &len, &err));
    CHECK(len == n_curves);
    for (size_t c = 0; c < n_curves; c++) {
        CHECK(info[c].level_index < n_levels && info[c].level == levels[info[c].level_index]);
        CHECK(info[c].closed && info[c].length > 0);
    }
    OK(appg_layers_warnings(layers, text, sizeof text, &len, &err));
    appg_layers *no_layers = NULL;
    /* The same field's values sliced at its interval: the same layers. */
    appg_layers *again = NULL;
    OK(appg_layers_slice_values(mesh, values, nv, interval, &so, NULL, &again, &err));
    size_t n_again = 0;
    OK(appg_layers_n_curves(again, &n_again, &err));
    CHECK(n_again == n_curves);
    appg_layers_free(again);
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the field has", appg_layers_slice_values(mesh, values, nv - 1, 20.0, &so, NULL, &no_layers, &err));
    double saved = values[7];
    values[7] = NAN;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "vertex 7", appg_layers_slice_values(mesh, values, nv, 20.0, &so, NULL, &no_layers, &err));
    values[7] = saved;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "layer interval", appg_layers_slice_values(mesh, values, nv, -20.0, &so, NULL, &no_layers, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, NULL, appg_layers_slice_values(mesh, values, nv, 1e-9, &so, NULL, &no_layers, &err));
    appg_slice_options bad_so = so;
    bad_so.saddle_clearance = 0.9;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "saddle_clearance", appg_layers_slice(mesh, field, &bad_so, NULL, &no_layers, &err));
    bad_so = so;
    bad_so.min_loop_length = NAN;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "min_loop_length must be a number (or 0 for none), got NaN", appg_layers_slice(mesh, field, &bad_so, NULL, &no_layers, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`field` is NULL", appg_layers_slice(mesh, NULL, &so, NULL, &no_layers, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`values` is NULL", appg_layers_slice_values(mesh, NULL, nv, 20.0, &so, NULL, &no_layers, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`layers`", appg_layers_n_curves(NULL, &len, &err));
    CHECK(no_layers == NULL);

    /* --- graph --- */
    appg_graph *graph = NULL;
    OK(appg_graph_build(mesh, values, nv, layers, &graph, &err));
    size_t graph_curves = 0, n_joints = 0, n_bc = 0, n_bo = 0;
    OK(appg_graph_n_curves(graph, &graph_curves, &err));
    CHECK(graph_curves == n_curves);
    uint32_t joints[8];
    OK(appg_graph_joints(graph, joints, 8, &n_joints, &err));
    CHECK(n_joints == 1);
    uint32_t *bc = malloc(n_curves * sizeof(uint32_t)), bo[8], parents[7], *paths = malloc(2 * n_curves * sizeof(uint32_t));
    CHECK(bc && paths);
    OK(appg_graph_branches(graph, bc, n_curves, &n_bc, bo, 8, &n_bo, &err));
    CHECK(n_bo == 4 && bo[3] == n_bc && n_bc == n_curves); /* root + two children, every curve once */
    OK(appg_graph_branch_parents(graph, parents, 7, &len, &err));
    CHECK(len == 3);
    int roots = 0;
    for (int b = 0; b < 3; b++) roots += parents[b] == APPG_NO_PARENT;
    CHECK(roots == 1);
    OK(appg_graph_curve_paths(graph, paths, 2 * n_curves, &len, &err));
    CHECK(len == 2 * n_curves);
    for (uint32_t b = 0; b < 3; b++)
        for (uint32_t k = bo[b]; k < bo[b + 1]; k++) CHECK(paths[2 * bc[k]] == b && paths[2 * bc[k] + 1] == k - bo[b]);
    size_t n_pairs = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_graph_edges(graph, NULL, 0, &n_pairs, &err));
    uint32_t *pairs = malloc(n_pairs * sizeof(uint32_t));
    CHECK(pairs);
    OK(appg_graph_edges(graph, pairs, n_pairs, &len, &err));
    CHECK(n_pairs == 2 * (n_curves - 1)); /* a tree */
    for (size_t e = 0; e < n_pairs; e += 2) CHECK(info[pairs[e]].level_index < info[pairs[e + 1]].level_index);
    size_t n_cc = 0, n_co = 0;
    OK(appg_graph_cycles(graph, NULL, 0, &n_cc, bo, 1, &n_co, &err));
    CHECK(n_cc == 0 && n_co == 1);
    OK(appg_graph_report_json(graph, text, sizeof text, &len, &err));
    CHECK(strstr(text, "\"n_branches\":3") != NULL && strstr(text, "\"n_joints\":1") != NULL);
    OK(appg_graph_warnings(graph, text, sizeof text, &len, &err));
    appg_graph *no_graph = NULL;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the field has", appg_graph_build(mesh, values, 3, layers, &no_graph, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`layers`", appg_graph_build(mesh, values, nv, NULL, &no_graph, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`graph`", appg_graph_joints(NULL, joints, 8, &len, &err));
    CHECK(no_graph == NULL);

    /* --- orders --- */
    appg_order *order = NULL, *lfs = NULL;
    OK(appg_order_dfs(graph, layers, &order, &err));
    OK(appg_order_lfs(graph, layers, &lfs, &err));
    uint32_t *seq = malloc(n_curves * sizeof(uint32_t));
    CHECK(seq);
    OK(appg_order_curves(order, seq, n_curves, &len, &err));
    CHECK(len == n_curves);
    OK(appg_order_validate(graph, seq, n_curves, APPG_ORDER_RULES_PAPER, &err));
    size_t n_jumps = 0, n_lfs_jumps = 0;
    uint32_t jumps[64];
    OK(appg_order_jumps(order, jumps, 64, &n_jumps, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_order_jumps(lfs, NULL, 0, &n_lfs_jumps, &err));
    CHECK(n_jumps >= 1 && n_lfs_jumps > n_jumps); /* DFS prints whole branches; LFS alternates */
    for (size_t j = 0; j < n_jumps; j++) CHECK(jumps[j] >= 1 && jumps[j] < n_curves);
    double travel = -1;
    OK(appg_order_jump_travel(order, &travel, &err));
    CHECK(travel > 0);

    /* host-edited orders: the validator names the fault */
    uint32_t *edited = malloc(n_curves * sizeof(uint32_t));
    CHECK(edited);
    for (size_t i = 0; i < n_curves; i++) edited[i] = seq[n_curves - 1 - i];
    EXPECT(APPG_STATUS_TOPOLOGY, "Criteria 2", appg_order_validate(graph, edited, n_curves, APPG_ORDER_RULES_PAPER, &err));
    appg_order *reversed = NULL;
    OK(appg_order_new(graph, layers, edited, n_curves, &reversed, &err));
    memcpy(edited, seq, n_curves * sizeof(uint32_t));
    edited[n_curves - 1] = edited[0];
    EXPECT(APPG_STATUS_TOPOLOGY, "already printed", appg_order_validate(graph, edited, n_curves, APPG_ORDER_RULES_PAPER, &err));
    EXPECT(APPG_STATUS_TOPOLOGY, "lists", appg_order_validate(graph, seq, n_curves - 1, APPG_ORDER_RULES_PAPER, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`curves`", appg_order_validate(graph, NULL, n_curves, APPG_ORDER_RULES_PAPER, &err));
    appg_order *same = NULL;
    OK(appg_order_new(graph, layers, seq, n_curves, &same, &err));
    size_t n_same_jumps = 0;
    OK(appg_order_jumps(same, jumps, 64, &n_same_jumps, &err));
    CHECK(n_same_jumps == n_jumps);
    appg_order_free(same);
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`graph`", appg_order_dfs(NULL, layers, &same, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`layers`", appg_order_lfs(graph, NULL, &same, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`order`", appg_order_curves(NULL, seq, n_curves, &len, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`out`", appg_order_jump_travel(order, NULL, &err));

    /* --- curve adjust --- */
    appg_layers *adjusted = NULL;
    OK(appg_layers_adjust(layers, graph, order, &adjusted, &err));
    size_t n_adj = 0;
    OK(appg_layers_n_curves(adjusted, &n_adj, &err));
    CHECK(n_adj == n_curves);
    CHECK(seam_steps(adjusted, bc, bo, 3) <= seam_steps(layers, bc, bo, 3)); /* seams line up along branches */
    appg_layers *no_adjusted = NULL;
    EXPECT(APPG_STATUS_TOPOLOGY, "invalid printing order", appg_layers_adjust(layers, graph, reversed, &no_adjusted, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`order`", appg_layers_adjust(layers, graph, NULL, &no_adjusted, &err));
    CHECK(no_adjusted == NULL);


    /* --- lattice --- */
    appg_lattice_options lo = appg_lattice_options_default();
    CHECK(lo.offset == 30.0 && lo.offset_mode == APPG_OFFSET_CENTRE_VECTOR && lo.weave_pattern == APPG_WEAVE_ZERO_ONE);
    CHECK(lo.strut_min == 10.0 && lo.strut_max == 80.0 && lo.strut_diameter == 2.0 && lo.density == APPG_DENSITY_FULL);
    appg_lattice *lattice = NULL;
    OK(appg_lattice_build(NULL, adjusted, graph, order, &lo, NULL, &lattice, &err));
    size_t n_xyz = 0, n_paths = 0, n_struts2 = 0, n_kinds = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_lattice_nodes(lattice, NULL, 0, &n_xyz, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_lattice_node_paths(lattice, NULL, 0, &n_paths, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_lattice_struts(lattice, NULL, 0, &n_struts2, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_lattice_strut_kinds(lattice, NULL, 0, &n_kinds, &err));
    CHECK(n_xyz % 3 == 0 && n_paths == 4 * (n_xyz / 3) && n_struts2 == 2 * n_kinds && n_kinds > n_xyz / 3);
    uint32_t *npaths = malloc(n_paths * sizeof(uint32_t)), *struts = malloc(n_struts2 * sizeof(uint32_t)),
             *kinds = malloc(n_kinds * sizeof(uint32_t));
    CHECK(npaths && struts && kinds);
    OK(appg_lattice_node_paths(lattice, npaths, n_paths, &len, &err));
    OK(appg_lattice_struts(lattice, struts, n_struts2, &len, &err));
    OK(appg_lattice_strut_kinds(lattice, kinds, n_kinds, &len, &err));
    for (size_t i = 0; i < n_paths; i += 4) CHECK(npaths[i] < 3 && npaths[i + 3] <= 1); /* {branch<3; layer; k}, external flag */
    for (size_t i = 0; i < n_struts2; i++) CHECK(struts[i] < n_xyz / 3);
    for (size_t i = 0; i < n_kinds; i++) CHECK(kinds[i] <= APPG_STRUT_INCLINED_ZIGZAG);
    /* The Y's one joint: the graph's joint curve carries the first curves of the two children; no merge. */
    uint32_t jc[8], jo[8];
    size_t n_jc = 0, n_jo = 0;
    OK(appg_lattice_joints(lattice, jc, 8, &n_jc, jo, 8, &n_jo, &err));
    CHECK(n_jc == 3 && n_jo == 2 && jo[0] == 0 && jo[1] == 3 && jc[0] == joints[0]);
    for (int i = 1; i < 3; i++) { /* a child branch's first curve */
        int first_of_child = 0;
        for (int b = 0; b < 3; b++) first_of_child += parents[b] != APPG_NO_PARENT && jc[i] == bc[bo[b]];
        CHECK(first_of_child == 1);
    }
    CHECK(jc[1] != jc[2]);
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_lattice_joints(lattice, jc, 2, &n_jc, jo, 8, &n_jo, &err));
    CHECK(n_jc == 3 && n_jo == 2);
    OK(appg_lattice_merges(lattice, jc, 8, &n_jc, jo, 8, &n_jo, &err));
    CHECK(n_jc == 0 && n_jo == 1 && jo[0] == 0);
    appg_lattice_options sparse_lo = lo;
    sparse_lo.density = APPG_DENSITY_SPARSE;
    appg_lattice *sparse = NULL;
    size_t n_sparse = 0;
    OK(appg_lattice_build(NULL, adjusted, graph, order, &sparse_lo, NULL, &sparse, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_lattice_strut_kinds(sparse, NULL, 0, &n_sparse, &err));
    CHECK(2 * n_sparse < n_kinds && n_sparse >= n_xyz / 3); /* about 1.5 struts per node against 4.4 */
    appg_lattice_free(sparse);
    appg_lattice *no_lattice = NULL;
    appg_lattice_options bad_lo = lo;
    bad_lo.offset_mode = 7;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "7 is not a known offset mode", appg_lattice_build(NULL, adjusted, graph, order, &bad_lo, NULL, &no_lattice, &err));
    bad_lo = lo;
    bad_lo.weave_pattern = 2;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "2 is not a known weave pattern", appg_lattice_build(NULL, adjusted, graph, order, &bad_lo, NULL, &no_lattice, &err));
    bad_lo = lo;
    bad_lo.density = 3;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "3 is not a known weave density", appg_lattice_build(NULL, adjusted, graph, order, &bad_lo, NULL, &no_lattice, &err));
    bad_lo = lo;
    bad_lo.node_interval = -1;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "node_interval", appg_lattice_build(NULL, adjusted, graph, order, &bad_lo, NULL, &no_lattice, &err));
    bad_lo = lo;
    bad_lo.offset_mode = APPG_OFFSET_SURFACE_NORMAL;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "needs the mesh", appg_lattice_build(NULL, adjusted, graph, order, &bad_lo, NULL, &no_lattice, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`order`", appg_lattice_build(NULL, adjusted, graph, NULL, &lo, NULL, &no_lattice, &err));
    CHECK(no_lattice == NULL);

    /* --- path --- */
    appg_path_options pao = appg_path_options_default();
    CHECK(pao.speed == 0.03 && pao.travel_speed == 0.0 && pao.max_tilt_deg == 30.0);
    appg_path *path = NULL;
    OK(appg_path_build(lattice, graph, adjusted, &pao, NULL, &path, &err));
    size_t n_v3 = 0, n_a3 = 0, n_vn = 0, n_vk = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_visits_xyz(path, NULL, 0, &n_v3, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_visit_axes(path, NULL, 0, &n_a3, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_visits(path, NULL, 0, &n_vn, NULL, 0, &n_vk, &err));
    CHECK(n_v3 == n_a3 && n_v3 == 3 * n_vn && n_vn == n_vk && n_vn > n_kinds); /* every strut once, plus travels */
    double *axes = malloc(n_a3 * sizeof(double));
    uint32_t *vk = malloc(n_vk * sizeof(uint32_t)), *vn = malloc(n_vn * sizeof(uint32_t));
    CHECK(axes && vk && vn);
    OK(appg_path_visit_axes(path, axes, n_a3, &len, &err));
    OK(appg_path_visits(path, vn, n_vn, &len, vk, n_vk, &len, &err));
    CHECK(vk[0] == APPG_STRUT_TRAVEL);
    for (size_t i = 0; i < n_a3; i += 3) {
        CHECK_NEAR(axes[i] * axes[i] + axes[i + 1] * axes[i + 1] + axes[i + 2] * axes[i + 2], 1.0, 1e-9);
        CHECK(axes[i + 2] <= -cos(30.5 * 3.141592653589793 / 180.0)); /* at most 30 deg from straight down */
    }
    static char report[1 << 20];
    OK(appg_path_report_json(path, report, sizeof report, &len, &err));
    CHECK(strstr(report, "\"printability\"") && strstr(report, "\"figures\""));
    appg_path *no_path = NULL;
    appg_path_options bad_pao = pao;
    bad_pao.max_tilt_deg = 95;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "max_tilt_deg", appg_path_build(lattice, graph, adjusted, &bad_pao, NULL, &no_path, &err));
    /* The path checks the lattice's own strut range (issue 11): a narrower range set on the
       lattice alone reaches the report, nothing to keep equal by hand. */
    appg_lattice_options narrow_lo = lo;
    narrow_lo.strut_min = 14;
    appg_lattice *narrow = NULL;
    OK(appg_lattice_build(NULL, adjusted, graph, order, &narrow_lo, NULL, &narrow, &err));
    OK(appg_path_build(narrow, graph, adjusted, &pao, NULL, &no_path, &err));
    OK(appg_path_report_json(no_path, report, sizeof report, &len, &err));
    CHECK(strstr(report, "\"min_mm\":10") == NULL); /* no strut judged against the path's old default range */
    CHECK(strstr(report, "\"n_violations\":0") != NULL);
    appg_path_free(no_path);
    appg_lattice_free(narrow);
    no_path = NULL;
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`lattice`", appg_path_build(NULL, graph, adjusted, &pao, NULL, &no_path, &err));

    /* --- the whole pipeline in one call, with progress --- */
    progress_calls = 0;
    appg_monitor counting = {on_progress, &progress_calls, NULL};
    OK(appg_pipeline_run(mesh, "{\"field\": {\"spacing\": {\"interval\": 20}}}", &counting, &no_path, &err));
    CHECK(progress_calls == 9);
    size_t n_pipe = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_visits_xyz(no_path, NULL, 0, &n_pipe, &err));
    CHECK(n_pipe > 0);
    appg_path_free(no_path);
    no_path = NULL;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "options:", appg_pipeline_run(mesh, "{\"field\": ", NULL, &no_path, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "field.spacing.interval",
           appg_pipeline_run(mesh, "{\"field\": {\"spacing\": {\"interval\": -3}}}", NULL, &no_path, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_pipeline_run(NULL, NULL, NULL, &no_path, &err));
    CHECK(no_path == NULL);
    appg_path_free(path);
    appg_lattice_free(lattice);
    appg_path_free(NULL);
    appg_lattice_free(NULL);
    free(axes);
    free(vk);
    free(vn);
    free(npaths);
    free(struts);
    free(kinds);
    appg_layers_free(adjusted);
    appg_order_free(reversed);
    appg_order_free(lfs);
    appg_order_free(order);
    appg_graph_free(graph);
    appg_layers_free(layers);
    appg_layer_field_free(field);
    appg_heat_solver_free(solver);
    appg_ends_free(ends);
    appg_mesh_free(mesh);
    appg_heat_solver_free(NULL);
    appg_layer_field_free(NULL);
    appg_layers_free(NULL);
    appg_graph_free(NULL);
    appg_order_free(NULL);
    free(edited);
    free(seq);
    free(pairs);
    free(paths);
    free(bc);
    free(info);
    free(levels);
    free(values);
    free(dist);
    free(source);
    puts("stages: ok");
    return 0;
}
