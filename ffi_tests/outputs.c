/* Every output of every call is cleared by a failure: handles become NULL, counts and values 0,
   `*len` of a caller buffer 0 (a host's `out IntPtr` never keeps a stale handle it might free
   twice). One failing call per function, each starting from a non-NULL / non-zero output;
   tests/c_harness.rs checks that every function of the header with an output is here. */
#include "check.h"

/* `var` starts as garbage; `call` must fail and leave it `cleared`. */
#define CLEARS(var, garbage, cleared, call)                                        \
    do {                                                                           \
        appg_error *err = NULL;                                                    \
        var = garbage;                                                             \
        int32_t status_ = (call);                                                  \
        if (status_ == APPG_STATUS_OK || var != cleared) {                         \
            fprintf(stderr, "%s:%d: %s\n  returned %s, output %s\n", __FILE__,     \
                    __LINE__, #call, appg_status_str(status_),                     \
                    var == cleared ? "cleared" : "NOT cleared");                   \
            exit(1);                                                               \
        }                                                                          \
        appg_error_free(err);                                                      \
        n_checked++;                                                               \
    } while (0)

#define HANDLE(type, var, call) CLEARS(var, (type *)&garbage, NULL, call)
#define SIZE(var, call) CLEARS(var, (size_t)77, (size_t)0, call)

static int n_checked;
static double garbage;

int main(void) {
    size_t len = 0, len2 = 0, n = 0;
    double d = 0;
    int64_t i64 = 0;
    const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t tri[] = {0, 1, 2}, three[] = {3};

    appg_mesh *mesh = NULL;
    HANDLE(appg_mesh, mesh, appg_mesh_new(xyz, 3, tri, 3, three, 0, NULL, &mesh, &err));
    HANDLE(appg_mesh, mesh, appg_mesh_load("no/such/mesh.obj", NULL, &mesh, &err));
    appg_prototype_options po = appg_prototype_options_default();
    HANDLE(appg_mesh, mesh, appg_prototype_build(99, &po, NULL, &mesh, &err));
    HANDLE(appg_mesh, mesh, appg_prototype_from_skeleton(xyz, xyz, tri, 1, &po, NULL, &mesh, &err));
    HANDLE(appg_mesh, mesh, appg_prototype_from_cyclic_skeleton(xyz, xyz, tri, 1, tri, 1, &po, NULL, &mesh, &err));
    SIZE(n, appg_mesh_n_vertices(NULL, &n, &err));
    SIZE(n, appg_mesh_n_triangles(NULL, &n, &err));
    SIZE(n, appg_mesh_n_faces(NULL, &n, &err));
    SIZE(n, appg_mesh_n_boundary_loops(NULL, &n, &err));
    CLEARS(i64, 77, 0, appg_mesh_genus(NULL, &i64, &err));
    SIZE(len, appg_mesh_positions(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_mesh_triangles(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_mesh_triangle_faces(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_mesh_boundary_loops(NULL, NULL, 0, &len, NULL, 0, &len2, &err));
    SIZE(len2, appg_mesh_boundary_loops(NULL, NULL, 0, &len, NULL, 0, &len2, &err));
    appg_boundary_loop info;
    info.perimeter = 77;
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_boundary_loop(NULL, 0, &info, &err));
    CHECK(info.perimeter == 0 && info.n_vertices == 0);
    n_checked++;
    SIZE(len, appg_mesh_warnings(NULL, NULL, 0, &len, &err));

    appg_ends *ends = NULL;
    HANDLE(appg_ends, ends, appg_ends_select(NULL, -1, NULL, 0, NULL, 0, &ends, &err));
    SIZE(len, appg_ends_source(NULL, NULL, 0, &len, &err));
    CLEARS(i64, 77, 0, appg_ends_source_loop(NULL, &i64, &err));
    SIZE(len, appg_ends_sinks(NULL, NULL, 0, &len, NULL, 0, &len2, &err));
    SIZE(len, appg_ends_warnings(NULL, NULL, 0, &len, &err));

    appg_heat_options ho = appg_heat_options_default();
    appg_heat_solver *solver = NULL;
    HANDLE(appg_heat_solver, solver, appg_heat_solver_new(NULL, &ho, NULL, &solver, &err));
    SIZE(len, appg_heat_solver_distance(NULL, tri, 1, NULL, 0, &len, &err));
    appg_field_options fo = appg_field_options_default();
    appg_layer_field *field = NULL;
    HANDLE(appg_layer_field, field, appg_heat_solver_layer_field(NULL, NULL, &fo, NULL, &field, &err));
    CLEARS(d, 77.0, 0.0, appg_layer_field_interval(NULL, &d, &err));
    SIZE(len, appg_layer_field_values(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_layer_field_sink_values(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_layer_field_sink_layers(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_layer_field_warnings(NULL, NULL, 0, &len, &err));

    appg_slice_options so = appg_slice_options_default();
    appg_layers *layers = NULL;
    HANDLE(appg_layers, layers, appg_layers_slice(NULL, NULL, &so, NULL, &layers, &err));
    HANDLE(appg_layers, layers, appg_layers_slice_values(NULL, xyz, 3, 1.0, &so, NULL, &layers, &err));
    SIZE(n, appg_layers_n_curves(NULL, &n, &err));
    SIZE(len, appg_layers_levels(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_layers_points(NULL, NULL, 0, &len, NULL, 0, &len2, &err));
    SIZE(len, appg_layers_curves(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_layers_warnings(NULL, NULL, 0, &len, &err));
    HANDLE(appg_layers, layers, appg_layers_adjust(NULL, NULL, NULL, &layers, &err));

    appg_graph *graph = NULL;
    HANDLE(appg_graph, graph, appg_graph_build(NULL, xyz, 3, NULL, &graph, &err));
    SIZE(n, appg_graph_n_curves(NULL, &n, &err));
    SIZE(len, appg_graph_edges(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_graph_joints(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_graph_branches(NULL, NULL, 0, &len, NULL, 0, &len2, &err));
    SIZE(len, appg_graph_branch_parents(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_graph_curve_paths(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_graph_cycles(NULL, NULL, 0, &len, NULL, 0, &len2, &err));
    SIZE(len, appg_graph_report_json(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_graph_warnings(NULL, NULL, 0, &len, &err));

    appg_order *order = NULL;
    HANDLE(appg_order, order, appg_order_dfs(NULL, NULL, &order, &err));
    HANDLE(appg_order, order, appg_order_lfs(NULL, NULL, &order, &err));
    HANDLE(appg_order, order, appg_order_new(NULL, NULL, tri, 3, &order, &err));
    HANDLE(appg_order, order, appg_order_from_branches(NULL, NULL, tri, 1, APPG_ORDER_RULES_PRINTABLE, &order, &err));
    SIZE(len, appg_order_next(NULL, NULL, 0, APPG_ORDER_RULES_PRINTABLE, NULL, 0, &len, &err));
    SIZE(len, appg_order_curves(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_order_jumps(NULL, NULL, 0, &len, &err));
    CLEARS(d, 77.0, 0.0, appg_order_jump_travel(NULL, &d, &err));

    appg_lattice_options lo = appg_lattice_options_default();
    appg_lattice *lattice = NULL;
    HANDLE(appg_lattice, lattice, appg_lattice_build(NULL, NULL, NULL, NULL, &lo, NULL, &lattice, &err));
    SIZE(len, appg_lattice_nodes(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_lattice_node_paths(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_lattice_struts(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_lattice_strut_kinds(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_lattice_joints(NULL, NULL, 0, &len, NULL, 0, &len2, &err));
    SIZE(len, appg_lattice_merges(NULL, NULL, 0, &len, NULL, 0, &len2, &err));
    SIZE(len, appg_lattice_warnings(NULL, NULL, 0, &len, &err));

    appg_path_options pao = appg_path_options_default();
    appg_path *path = NULL;
    HANDLE(appg_path, path, appg_path_build(NULL, NULL, NULL, &pao, NULL, &path, &err));
    HANDLE(appg_path, path, appg_pipeline_run(NULL, NULL, NULL, &path, &err));
    SIZE(len, appg_path_visits_xyz(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_path_visit_axes(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_path_visits(NULL, NULL, 0, &len, NULL, 0, &len2, &err));
    SIZE(len, appg_path_report_json(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_path_checks_json(NULL, NULL, 0, &len, &err));

    appg_simulation *sim = NULL;
    HANDLE(appg_simulation, sim, appg_robot_simulate(NULL, NULL, NULL, NULL, &sim, &err));
    appg_robot_summary rs;
    rs.samples = 77;
    rs.base[0] = 77;
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`simulation`", appg_simulation_summary(NULL, &rs, &err));
    CHECK(rs.samples == 0 && rs.base[0] == 0);
    n_checked++;
    SIZE(len, appg_simulation_issues(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_simulation_joints(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_simulation_visit_samples(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_simulation_report_json(NULL, NULL, 0, &len, &err));
    appg_export *krl = NULL;
    HANDLE(appg_export, krl, appg_simulation_export(NULL, NULL, APPG_EXPORT_KRL, NULL, &krl, &err));

    appg_structure *structure = NULL;
    HANDLE(appg_structure, structure, appg_structure_analyse(NULL, NULL, NULL, &structure, &err));
    appg_structure_figures ss;
    ss.states = 77;
    ss.worst_mm = 77;
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`structure`", appg_structure_summary(NULL, &ss, &err));
    CHECK(ss.states == 0 && ss.worst_mm == 0);
    n_checked++;
    SIZE(len, appg_structure_layers(NULL, NULL, 0, &len, &err));
    SIZE(len, appg_structure_unsupported(NULL, 0, NULL, 0, &len, NULL, 0, &len2, &err));
    SIZE(len2, appg_structure_unsupported(NULL, 0, NULL, 0, &len, NULL, 0, &len2, &err));
    SIZE(len, appg_structure_report_json(NULL, NULL, 0, &len, &err));

    appg_export *export = NULL;
    HANDLE(appg_export, export, appg_path_export(NULL, APPG_EXPORT_CSV, NULL, &export, &err));
    SIZE(n, appg_export_n_files(NULL, &n, &err));
    SIZE(len, appg_export_file_name(NULL, 0, NULL, 0, &len, &err));
    SIZE(len, appg_export_file_text(NULL, 0, NULL, 0, &len, &err));

    /* appg_cancel_token_new cannot fail but for a NULL `out`, which has nothing to clear. */
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`out`", appg_cancel_token_new(NULL, &err));
    printf("outputs: %d failing calls, every output cleared\n", n_checked);
    return 0;
}
