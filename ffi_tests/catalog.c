/* The bad-input catalog: every case calls the ABI with one malformed input, checks the status
   and that the message names the fault, and becomes a row of <scratch>/bad-input-catalog.md,
   which tests/c_harness.rs compares with docs/bad-input-catalog.md. Nothing may abort. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"

#include <unistd.h>

#define MAX_CASES 96

static FILE *doc;
static int n_cases;
static int32_t statuses[MAX_CASES];
static char *messages[MAX_CASES];

/* Checks one case like EXPECT, refuses a (status, message) pair already listed, writes its row. */
static void row(const char *what, int32_t got, appg_error *err, int32_t want, const char *needle, const char *call,
                int line) {
    const char *message = appg_error_message(err);
    if (got != want || appg_error_status(err) != want || strlen(message) == 0 ||
        strstr(message, needle) == NULL) {
        fprintf(stderr, "catalog.c:%d: %s\n  returned %s, expected %s; message \"%s\" should contain \"%s\"\n", line,
                call, appg_status_str(got), appg_status_str(want), message, needle);
        exit(1);
    }
    CHECK(n_cases < MAX_CASES);
    for (int i = 0; i < n_cases; i++) {
        if (statuses[i] == got && strcmp(messages[i], message) == 0) {
            fprintf(stderr, "catalog.c:%d: %s repeats case %d's status and message\n", line, what, i + 1);
            exit(1);
        }
    }
    statuses[n_cases] = got;
    messages[n_cases] = strdup(message);
    CHECK(messages[n_cases]);
    n_cases++;
    fprintf(doc, "| %d | %s | `%s` | ", n_cases, what, appg_status_str(got));
    for (const char *c = message; *c; c++) {
        if (*c == '|') fputs("\\|", doc);
        else if (*c == '\n') fputs("<br>", doc);
        else fputc(*c, doc);
    }
    fputs(" |\n", doc);
    appg_error_free(err);
}

#define CASE(what, want, needle, call)                                                               \
    do {                                                                                             \
        appg_error *err = NULL;                                                                      \
        int32_t status_ = (call);                                                                    \
        row((what), status_, err, (want), (needle), #call, __LINE__);                                \
    } while (0)

/* A copy of `n` elements of `p`. */
static void *dup_array(const void *p, size_t n, size_t size) {
    void *q = malloc(n * size);
    CHECK(q);
    memcpy(q, p, n * size);
    return q;
}

static void mesh_cases(void) {
    double *xyz;
    uint32_t *idx, *sizes;
    size_t nv, ni, nf;
    cylinder(16, 4, &xyz, &nv, &idx, &ni, &sizes, &nf);
    appg_mesh *m = (appg_mesh *)&m; /* not NULL: every failed call must clear it */

    CASE("mesh: NULL coordinates with a length", APPG_STATUS_NULL_ARGUMENT, "`xyz` is NULL but its length is 240",
         appg_mesh_new(NULL, nv, idx, ni, sizes, nf, NULL, &m, &err));
    CASE("mesh: NULL output pointer", APPG_STATUS_NULL_ARGUMENT, "`out` is NULL",
         appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, NULL, &err));
    CASE("mesh: face sizes do not add up to the index count", APPG_STATUS_INVALID_MESH, "add up to",
         appg_mesh_new(xyz, nv, idx, ni - 1, sizes, nf, NULL, &m, &err));
    CASE("mesh: no vertices", APPG_STATUS_INVALID_MESH, "no vertices", appg_mesh_new(xyz, 0, idx, ni, sizes, nf, NULL, &m, &err));

    double *bad = dup_array(xyz, 3 * nv, sizeof(double));
    bad[3 * 5 + 1] = NAN;
    CASE("mesh: NaN coordinate", APPG_STATUS_INVALID_MESH, "vertex 5", appg_mesh_new(bad, nv, idx, ni, sizes, nf, NULL, &m, &err));
    bad[3 * 5 + 1] = 1e300;
    CASE("mesh: huge coordinate (1e300)", APPG_STATUS_INVALID_MESH, "vertex 5",
         appg_mesh_new(bad, nv, idx, ni, sizes, nf, NULL, &m, &err));
    free(bad);

    uint32_t *bad_idx = dup_array(idx, ni, sizeof(uint32_t));
    bad_idx[6] = 9001;
    CASE("mesh: vertex index out of range", APPG_STATUS_INVALID_MESH, "9001",
         appg_mesh_new(xyz, nv, bad_idx, ni, sizes, nf, NULL, &m, &err));
    bad_idx[6] = bad_idx[5];
    CASE("mesh: a face repeats a vertex", APPG_STATUS_INVALID_MESH, "face 1",
         appg_mesh_new(xyz, nv, bad_idx, ni, sizes, nf, NULL, &m, &err));
    free(bad_idx);
    uint32_t *bad_sizes = dup_array(sizes, nf, sizeof(uint32_t));
    bad_sizes[0] = 2;
    bad_sizes[1] = 6;
    CASE("mesh: a face of two vertices", APPG_STATUS_INVALID_MESH, "face 0",
         appg_mesh_new(xyz, nv, idx, ni, bad_sizes, nf, NULL, &m, &err));
    free(bad_sizes);

    const double tet[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const uint32_t tet_tris[] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2}, threes[] = {3, 3, 3, 3};
    CASE("mesh: closed (no boundary to print from)", APPG_STATUS_INVALID_MESH, "closed",
         appg_mesh_new(tet, 4, tet_tris, 12, threes, 4, NULL, &m, &err));
    const double fan[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
    const uint32_t fan_tris[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    CASE("mesh: non-manifold edge", APPG_STATUS_INVALID_MESH, "non-manifold edge (0, 1)",
         appg_mesh_new(fan, 5, fan_tris, 9, threes, 3, NULL, &m, &err));
    const uint32_t flipped[] = {0, 1, 2, 0, 1, 3};
    const double quad[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    CASE("mesh: inconsistent face orientation", APPG_STATUS_INVALID_MESH, "orient",
         appg_mesh_new(quad, 4, flipped, 6, threes, 2, NULL, &m, &err));

    /* two cylinders side by side: several components */
    double *two_xyz = malloc(6 * nv * sizeof(double));
    uint32_t *two_idx = malloc(2 * ni * sizeof(uint32_t)), *two_sizes = malloc(2 * nf * sizeof(uint32_t));
    CHECK(two_xyz && two_idx && two_sizes);
    for (size_t i = 0; i < 3 * nv; i++) two_xyz[i] = two_xyz[3 * nv + i] = xyz[i];
    for (size_t v = 0; v < nv; v++) two_xyz[3 * (nv + v)] += 5.0;
    for (size_t i = 0; i < ni; i++) two_idx[i] = idx[i], two_idx[ni + i] = idx[i] + (uint32_t)nv;
    for (size_t f = 0; f < nf; f++) two_sizes[f] = two_sizes[nf + f] = sizes[f];
    CASE("mesh: several components", APPG_STATUS_INVALID_MESH, "2 connected components",
         appg_mesh_new(two_xyz, 2 * nv, two_idx, 2 * ni, two_sizes, 2 * nf, NULL, &m, &err));
    free(two_xyz);
    free(two_idx);
    free(two_sizes);

    CASE("mesh file: missing", APPG_STATUS_IO, "missing.obj", appg_mesh_load("missing.obj", NULL, &m, &err));
    FILE *f = fopen("broken.obj", "w");
    CHECK(f);
    fputs("v 0 0 0\nv 1 0 0\nf 1 2 7\n", f);
    fclose(f);
    CASE("mesh file: face index beyond the vertices", APPG_STATUS_PARSE, "broken.obj", appg_mesh_load("broken.obj", NULL, &m, &err));
    CASE("mesh file: unknown extension", APPG_STATUS_INVALID_ARGUMENT, ".xyz", appg_mesh_load("mesh.xyz", NULL, &m, &err));
    CASE("mesh file: path not UTF-8", APPG_STATUS_INVALID_ARGUMENT, "not valid UTF-8", appg_mesh_load("\xff.obj", NULL, &m, &err));

    /* skeletons, the test tubes of appg_prototype_from_cyclic_skeleton: a Y */
    appg_prototype_options po = appg_prototype_options_default();
    const double knots[] = {0, 0, 0, 0, 0, 200, 120, 0, 400, -120, 0, 400};
    const double radii[] = {40, 40, 30, 30}, nan_radii[] = {40, 40, NAN, 30};
    const uint32_t parents[] = {UINT32_MAX, 0, 1, 1}, late[] = {UINT32_MAX, 0, 3, 1}, beyond[] = {2, 9};
    CASE("skeleton: a parent after its child", APPG_STATUS_INVALID_ARGUMENT, "node 2 has parent 3",
         appg_prototype_from_cyclic_skeleton(knots, radii, late, 4, NULL, 0, &po, NULL, &m, &err));
    CASE("skeleton: NaN radius", APPG_STATUS_INVALID_ARGUMENT, "node 2 has radius",
         appg_prototype_from_cyclic_skeleton(knots, nan_radii, parents, 4, NULL, 0, &po, NULL, &m, &err));
    CASE("skeleton: a link to a node that does not exist", APPG_STATUS_INVALID_ARGUMENT, "link 2 -> 9 names a node that does not exist",
         appg_prototype_from_cyclic_skeleton(knots, radii, parents, 4, beyond, 1, &po, NULL, &m, &err));
    CHECK(m == NULL); /* the failed calls cleared the output */

    /* a disk: one boundary loop, nothing to print towards */
    const double tri_xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t tri[] = {0, 1, 2};
    appg_mesh *disk = NULL;
    OK(appg_mesh_new(tri_xyz, 3, tri, 3, threes, 1, NULL, &disk, &err));
    appg_ends *e = NULL;
    CASE("ends: a single boundary loop (no sink)", APPG_STATUS_TOPOLOGY, "no sink",
         appg_ends_select(disk, -1, NULL, 0, NULL, 0, &e, &err));
    appg_mesh_free(disk);
    free(xyz);
    free(idx);
    free(sizes);
}

static chain build_chain(void) {
    appg_prototype_options po = appg_prototype_options_default();
    po.resolution.value = 16;
    po.smoothing_rounds = 2;
    appg_mesh *mesh = NULL;
    OK(appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &po, NULL, &mesh, &err));
    return chain_build(mesh);
}

static void stage_cases(const chain *c) {
    size_t len = 0;
    appg_ends *e = NULL;
    CASE("ends: source loop out of range", APPG_STATUS_INVALID_ARGUMENT, "source loop 7 does not exist",
         appg_ends_select(c->mesh, 7, NULL, 0, NULL, 0, &e, &err));
    const uint32_t far[] = {99999};
    CASE("ends: source vertex out of range", APPG_STATUS_INVALID_ARGUMENT, "source vertex 99999 does not exist",
         appg_ends_select(c->mesh, -1, far, 1, NULL, 0, &e, &err));

    double *d = malloc(c->nv * sizeof(double));
    CHECK(d);
    uint32_t source[1] = {0};
    CASE("heat: no source vertex", APPG_STATUS_INVALID_ARGUMENT, "source vertex set is empty",
         appg_heat_solver_distance(c->solver, source, 0, d, c->nv, &len, &err));
    appg_heat_options ho = appg_heat_options_default();
    ho.time_step_factor = -1;
    appg_heat_solver *s = NULL;
    CASE("heat: negative time step factor", APPG_STATUS_INVALID_ARGUMENT, "time_step_factor",
         appg_heat_solver_new(c->mesh, &ho, NULL, &s, &err));
    ho = appg_heat_options_default();
    ho.boundary = 3;
    CASE("heat: unknown boundary condition", APPG_STATUS_INVALID_ARGUMENT, "3 is not a known heat boundary condition",
         appg_heat_solver_new(c->mesh, &ho, NULL, &s, &err));
    ho = appg_heat_options_default();
    ho.intrinsic_delaunay = 2;
    CASE("heat: intrinsic_delaunay neither 0 nor 1", APPG_STATUS_INVALID_ARGUMENT, "2 is neither 0 nor 1",
         appg_heat_solver_new(c->mesh, &ho, NULL, &s, &err));
    appg_layer_field *f = NULL;
    appg_field_options fo = appg_field_options_default();
    fo.spacing.value = 0.0;
    CASE("field: zero layer interval", APPG_STATUS_INVALID_ARGUMENT, "spacing.interval must be a finite number > 0, got 0",
         appg_heat_solver_layer_field(c->solver, c->ends, &fo, NULL, &f, &err));
    fo.spacing.value = NAN;
    CASE("field: NaN layer interval", APPG_STATUS_INVALID_ARGUMENT, "layer spacing value NaN is not a finite number",
         appg_heat_solver_layer_field(c->solver, c->ends, &fo, NULL, &f, &err));
    fo.spacing.value = 1e9;
    CASE("field: layer interval beyond the farthest sink", APPG_STATUS_INVALID_ARGUMENT, "not shorter than the distance from the source",
         appg_heat_solver_layer_field(c->solver, c->ends, &fo, NULL, &f, &err));
    fo = appg_field_options_default();
    fo.kind = 5;
    CASE("field: unknown field kind", APPG_STATUS_INVALID_ARGUMENT, "5 is not a known field kind",
         appg_heat_solver_layer_field(c->solver, c->ends, &fo, NULL, &f, &err));
    fo = appg_field_options_default();
    fo.spacing.kind = APPG_SPACING_COUNT;
    fo.spacing.value = 1;
    CASE("field: a layer count of one", APPG_STATUS_INVALID_ARGUMENT, "spacing.count must be at least 2",
         appg_heat_solver_layer_field(c->solver, c->ends, &fo, NULL, &f, &err));
    fo.spacing.value = 12.5;
    CASE("field: a layer count that is no whole number", APPG_STATUS_INVALID_ARGUMENT, "12.5",
         appg_heat_solver_layer_field(c->solver, c->ends, &fo, NULL, &f, &err));
    fo.spacing.kind = 4;
    CASE("field: unknown spacing kind", APPG_STATUS_INVALID_ARGUMENT, "4 is not a known layer spacing kind",
         appg_heat_solver_layer_field(c->solver, c->ends, &fo, NULL, &f, &err));
    CASE("heat: output buffer too small", APPG_STATUS_BUFFER_TOO_SMALL, "needs",
         appg_heat_solver_distance(c->solver, source, 1, d, 3, &len, &err));
    CHECK(len == c->nv); /* the needed size comes back */
    free(d);

    appg_slice_options so = appg_slice_options_default();
    appg_layers *l = NULL;
    CASE("slicing: field shorter than the mesh", APPG_STATUS_INVALID_ARGUMENT, "the field has",
         appg_layers_slice_values(c->mesh, c->values, c->nv - 1, 20.0, &so, NULL, &l, &err));
    double saved = c->values[7];
    c->values[7] = NAN;
    CASE("slicing: NaN in the field", APPG_STATUS_INVALID_ARGUMENT, "vertex 7",
         appg_layers_slice_values(c->mesh, c->values, c->nv, 20.0, &so, NULL, &l, &err));
    c->values[7] = saved;
    CASE("slicing: negative layer interval", APPG_STATUS_INVALID_ARGUMENT, "layer interval",
         appg_layers_slice_values(c->mesh, c->values, c->nv, -20.0, &so, NULL, &l, &err));
    CASE("slicing: layer interval so small the layers would be countless", APPG_STATUS_INVALID_ARGUMENT, "layers",
         appg_layers_slice_values(c->mesh, c->values, c->nv, 1e-9, &so, NULL, &l, &err));
    CASE("slicing: layer interval larger than the whole field", APPG_STATUS_INVALID_ARGUMENT, "whole field range",
         appg_layers_slice_values(c->mesh, c->values, c->nv, 1e9, &so, NULL, &l, &err));
    so.saddle_clearance = 0.9;
    CASE("slicing: saddle clearance out of range", APPG_STATUS_INVALID_ARGUMENT, "saddle_clearance",
         appg_layers_slice(c->mesh, c->field, &so, NULL, &l, &err));
    so = appg_slice_options_default();
    CASE("slicing: NULL field", APPG_STATUS_NULL_ARGUMENT, "`field` is NULL", appg_layers_slice(c->mesh, NULL, &so, NULL, &l, &err));

    appg_graph *g = NULL;
    CASE("graph: NULL layers", APPG_STATUS_NULL_ARGUMENT, "`layers` is NULL", appg_graph_build(c->mesh, c->values, c->nv, NULL, &g, &err));

    size_t n = 0;
    OK(appg_layers_n_curves(c->layers, &n, &err));
    uint32_t *seq = malloc(n * sizeof(uint32_t)), *edited = malloc(n * sizeof(uint32_t));
    CHECK(seq && edited);
    OK(appg_order_curves(c->order, seq, n, &len, &err));
    for (size_t i = 0; i < n; i++) edited[i] = seq[n - 1 - i];
    CASE("order: a curve before the one beneath it", APPG_STATUS_TOPOLOGY, "Criteria 2", appg_order_validate(c->graph, edited, n, APPG_ORDER_RULES_PAPER, &err));
    memcpy(edited, seq, n * sizeof(uint32_t));
    edited[n - 1] = edited[0];
    CASE("order: a curve printed twice", APPG_STATUS_TOPOLOGY, "already printed", appg_order_validate(c->graph, edited, n, APPG_ORDER_RULES_PAPER, &err));
    CASE("order: a curve left out", APPG_STATUS_TOPOLOGY, "lists", appg_order_validate(c->graph, seq, n - 1, APPG_ORDER_RULES_PAPER, &err));
    edited[n - 1] = 5000;
    CASE("order: curve index out of range", APPG_STATUS_TOPOLOGY, "curve 5000 does not exist", appg_order_validate(c->graph, edited, n, APPG_ORDER_RULES_PAPER, &err));
    appg_order *o = NULL;
    memcpy(edited, seq, n * sizeof(uint32_t));
    edited[0] = seq[1];
    edited[1] = seq[0];
    OK(appg_order_new(c->graph, c->layers, edited, n, &o, &err));
    appg_layers *a = NULL;
    CASE("curve adjust: along an invalid order", APPG_STATUS_TOPOLOGY, "invalid printing order",
         appg_layers_adjust(c->layers, c->graph, o, &a, &err));
    appg_order_free(o);
    free(seq);
    free(edited);

    appg_lattice_options lo = appg_lattice_options_default();
    appg_lattice *lat = NULL;
    lo.offset = 5000;
    CASE("lattice: offset larger than the branch", APPG_STATUS_INVALID_ARGUMENT, "more than 10 times the mean radius",
         appg_lattice_build(NULL, c->adjusted, c->graph, c->order, &lo, NULL, &lat, &err));
    lo = appg_lattice_options_default();
    lo.node_interval = -1;
    CASE("lattice: negative node interval", APPG_STATUS_INVALID_ARGUMENT, "node_interval",
         appg_lattice_build(NULL, c->adjusted, c->graph, c->order, &lo, NULL, &lat, &err));
    lo = appg_lattice_options_default();
    lo.strut_min = 50;
    lo.strut_max = 40;
    CASE("lattice: min strut length above the max", APPG_STATUS_INVALID_ARGUMENT, "strut_min 50 mm must be below strut_max 40 mm",
         appg_lattice_build(NULL, c->adjusted, c->graph, c->order, &lo, NULL, &lat, &err));
    lo = appg_lattice_options_default();
    lo.offset_mode = 7;
    CASE("lattice: unknown offset mode", APPG_STATUS_INVALID_ARGUMENT, "7 is not a known offset mode",
         appg_lattice_build(NULL, c->adjusted, c->graph, c->order, &lo, NULL, &lat, &err));
    lo = appg_lattice_options_default();
    lo.strut_diameter = 12;
    CASE("lattice: strut diameter beyond the shortest strut", APPG_STATUS_INVALID_ARGUMENT, "strut_diameter 12 mm must be below strut_min",
         appg_lattice_build(NULL, c->adjusted, c->graph, c->order, &lo, NULL, &lat, &err));
    lo = appg_lattice_options_default();
    lo.offset_mode = APPG_OFFSET_SURFACE_NORMAL;
    CASE("lattice: surface-normal offsets without the mesh", APPG_STATUS_INVALID_ARGUMENT, "needs the mesh",
         appg_lattice_build(NULL, c->adjusted, c->graph, c->order, &lo, NULL, &lat, &err));
    appg_lattice_free(lat);

    appg_path_options pao = appg_path_options_default();
    appg_path *p = NULL;
    pao.travel_speed = NAN;
    CASE("path: NaN travel speed", APPG_STATUS_INVALID_ARGUMENT, "travel_speed", appg_path_build(c->lattice, c->graph, c->adjusted, &pao, NULL, &p, &err));
    pao = appg_path_options_default();
    pao.max_tilt_deg = 120;
    CASE("path: tilt limit beyond 90 degrees", APPG_STATUS_INVALID_ARGUMENT, "max_tilt_deg",
         appg_path_build(c->lattice, c->graph, c->adjusted, &pao, NULL, &p, &err));
    pao = appg_path_options_default();
    pao.speed = NAN;
    CASE("path: NaN speed", APPG_STATUS_INVALID_ARGUMENT, "speed", appg_path_build(c->lattice, c->graph, c->adjusted, &pao, NULL, &p, &err));
    CASE("path: NULL lattice", APPG_STATUS_NULL_ARGUMENT, "`lattice` is NULL",
         appg_path_build(NULL, c->graph, c->adjusted, &pao, NULL, &p, &err));

    appg_simulation *sim = NULL;
    CASE("robot: a nozzle of negative length", APPG_STATUS_INVALID_ARGUMENT, "tool.length",
         appg_robot_simulate(c->lattice, c->path, "{\"tool\": {\"length\": -100}}", NULL, &sim, &err));
    CASE("robot: an arm given in part", APPG_STATUS_INVALID_ARGUMENT, "missing field",
         appg_robot_simulate(c->lattice, c->path, "{\"arm\": {\"name\": \"my_arm\", \"a1\": 25}}", NULL, &sim, &err));
    CASE("robot: a misspelt option", APPG_STATUS_INVALID_ARGUMENT, "unknown field `free_rotaton`",
         appg_robot_simulate(c->lattice, c->path, "{\"free_rotaton\": false}", NULL, &sim, &err));
    CASE("robot: a joint speed share above 1", APPG_STATUS_INVALID_ARGUMENT, "margins.speed_fraction",
         appg_robot_simulate(c->lattice, c->path, "{\"margins\": {\"speed_fraction\": 3}}", NULL, &sim, &err));
    CASE("robot: a nozzle longer than the arm reaches", APPG_STATUS_INVALID_ARGUMENT, "longer than the arm's reach",
         appg_robot_simulate(c->lattice, c->path, "{\"tool\": {\"length\": 2000}}", NULL, &sim, &err));
    CASE("robot: a NaN in the base frame", APPG_STATUS_INVALID_ARGUMENT, "JSON has only finite numbers",
         appg_robot_simulate(c->lattice, c->path,
                             "{\"placement\": {\"base\": {\"x\": NaN, \"y\": 0, \"z\": 0, \"a\": 0, \"b\": 0, \"c\": 0}}}",
                             NULL, &sim, &err));
    CASE("robot: a base frame beyond any cell", APPG_STATUS_INVALID_ARGUMENT, "placement base frame must be finite",
         appg_robot_simulate(c->lattice, c->path,
                             "{\"placement\": {\"base\": {\"x\": 1e300, \"y\": 0, \"z\": 0, \"a\": 0, \"b\": 0, \"c\": 0}}}",
                             NULL, &sim, &err));
    appg_lattice_options again = appg_lattice_options_default();
    appg_lattice *other = NULL;
    OK(appg_lattice_build(NULL, c->adjusted, c->graph, c->order, &again, NULL, &other, &err));
    CASE("robot: a path sequenced from another lattice", APPG_STATUS_INVALID_ARGUMENT,
         "the path was not sequenced from this lattice", appg_robot_simulate(other, c->path, NULL, NULL, &sim, &err));
    appg_lattice_free(other);
    appg_structure *st = NULL;
    CASE("structure: a zero tolerance", APPG_STATUS_INVALID_ARGUMENT, "tolerance",
         appg_structure_analyse(c->lattice, "{\"tolerance\": 0}", NULL, &st, &err));
    CASE("structure: a shear modulus beyond E/2", APPG_STATUS_INVALID_ARGUMENT, "shear_modulus",
         appg_structure_analyse(c->lattice, "{\"material\": {\"custom\": {\"young_modulus\": 3000, \"shear_modulus\": 2000}}}", NULL, &st, &err));
    CASE("structure: options that are no object", APPG_STATUS_INVALID_ARGUMENT, "structure options",
         appg_structure_analyse(c->lattice, "1.5", NULL, &st, &err));

    appg_export *x = NULL;
    CASE("export: unknown format", APPG_STATUS_INVALID_ARGUMENT, "format 9 is not an export format", appg_path_export(c->path, 9, NULL, &x, &err));
    double small[8];
    CASE("mesh: positions buffer too small", APPG_STATUS_BUFFER_TOO_SMALL, "`xyz` needs",
         appg_mesh_positions(c->mesh, small, 8, &len, &err));
    CHECK(len == 3 * c->nv); /* the needed size comes back */
    OK(appg_path_export(c->path, APPG_EXPORT_KRL, NULL, &x, &err));
    CASE("export: KRL into a missing directory", APPG_STATUS_IO, "no/such/dir", appg_export_write_dir(x, "no/such/dir", &err));
    CASE("export: a file index out of range", APPG_STATUS_INVALID_ARGUMENT, "file 999 does not exist",
         appg_export_file_text(x, 999, NULL, 0, &len, &err));
    appg_export_free(x);
    x = NULL;
    CASE("export: misspelt robot setting", APPG_STATUS_INVALID_ARGUMENT, "unknown field `tool_number`",
         appg_path_export(c->path, APPG_EXPORT_RAPID, "{\"rapid\": {\"tool_number\": 1}}", &x, &err));
    CASE("export: KRL $OUT beyond the controller", APPG_STATUS_INVALID_ARGUMENT, "$OUT[1..4096], got 5000",
         appg_path_export(c->path, APPG_EXPORT_KRL, "{\"krl\": {\"extruder_output\": 5000}}", &x, &err));
    CASE("export: settings that are not JSON", APPG_STATUS_INVALID_ARGUMENT, "export settings",
         appg_path_export(c->path, APPG_EXPORT_GCODE, "tool=3", &x, &err));
    CASE("export: settings that are a JSON array", APPG_STATUS_INVALID_ARGUMENT, "export settings must be a JSON object",
         appg_path_export(c->path, APPG_EXPORT_GCODE, "[1, 2]", &x, &err));
    CHECK(x == NULL);

    CASE("pipeline: malformed JSON options", APPG_STATUS_INVALID_ARGUMENT, "options:",
         appg_pipeline_run(c->mesh, "{\"field\": ", NULL, &p, &err));
    CASE("pipeline: unknown option (the flat options of ABI 2)", APPG_STATUS_INVALID_ARGUMENT, "unknown field `layer_interval`",
         appg_pipeline_run(c->mesh, "{\"layer_interval\": 20}", NULL, &p, &err));
    CASE("pipeline: options that are a JSON array", APPG_STATUS_INVALID_ARGUMENT, "options must be a JSON object",
         appg_pipeline_run(c->mesh, "[]", NULL, &p, &err));
    CASE("pipeline: a stage's options that are no object", APPG_STATUS_INVALID_ARGUMENT, "options.lattice must be a JSON object",
         appg_pipeline_run(c->mesh, "{\"lattice\": 15}", NULL, &p, &err));
    CASE("pipeline: an enum value in the wrong spelling", APPG_STATUS_INVALID_ARGUMENT, "unknown variant `Equalised`",
         appg_pipeline_run(c->mesh, "{\"field\": {\"kind\": \"Equalised\"}}", NULL, &p, &err));
    CASE("pipeline: huge layer count", APPG_STATUS_INVALID_ARGUMENT, "layer",
         appg_pipeline_run(c->mesh, "{\"field\": {\"spacing\": {\"count\": 4000000000}}}", NULL, &p, &err));
    appg_cancel_token *token = NULL;
    OK(appg_cancel_token_new(&token, &err));
    OK(appg_cancel_token_cancel(token, &err));
    appg_monitor monitor = {NULL, NULL, token};
    CASE("pipeline: cancelled", APPG_STATUS_CANCELLED, "cancelled",
         appg_pipeline_run(c->mesh, NULL, &monitor, &p, &err));
    appg_cancel_token_free(token);
    CHECK(p == NULL);

    CASE("any call: a bug inside the library (forced panic)", APPG_STATUS_PANIC, "appg_test_panic was called", appg_test_panic(&err));
}

int main(int argc, char **argv) {
    CHECK(argc == 2 && chdir(argv[1]) == 0); /* relative file names: messages do not depend on the machine */
    doc = fopen("bad-input-catalog.md", "w");
    CHECK(doc);
    fputs("# Bad-input catalog of the C ABI\n\n"
          "Generated by `ffi_tests/catalog.c` (run by `cargo test --test c_harness`, also under valgrind), which\n"
          "checks every row: the call returns the status, its error carries the message, nothing aborts, and no\n"
          "two rows share a status and message. Regenerate with `APPG_UPDATE_CATALOG=1 cargo test --release --test\n"
          "c_harness`.\n\n"
          "| # | Case | Status | Message |\n|---|---|---|---|\n",
          doc);
    mesh_cases();
    chain c = build_chain();
    stage_cases(&c);
    chain_free(&c);

    /* Calls that cannot fail: releasing NULL is a no-op (freeing a handle twice is undefined). */
    appg_mesh_free(NULL);
    appg_ends_free(NULL);
    appg_heat_solver_free(NULL);
    appg_layer_field_free(NULL);
    appg_layers_free(NULL);
    appg_graph_free(NULL);
    appg_order_free(NULL);
    appg_lattice_free(NULL);
    appg_path_free(NULL);
    appg_cancel_token_free(NULL);
    appg_export_free(NULL);
    appg_simulation_free(NULL);
    appg_structure_free(NULL);
    appg_error_free(NULL);
    CHECK(appg_test_panic(NULL) == APPG_STATUS_PANIC);
    fprintf(doc, "\nEvery `appg_*_free(NULL)` is a no-op (checked for all %d handle types and the error object); freeing a\n"
                 "handle twice is undefined. A NULL `err` is allowed everywhere: the status is still returned.\n",
            13);
    CHECK(fclose(doc) == 0);
    for (int i = 0; i < n_cases; i++) free(messages[i]);
    CHECK(n_cases >= 30);
    printf("catalog: %d bad inputs, each its own status and message\n", n_cases);
    return 0;
}
