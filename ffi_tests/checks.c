/* The checks after the path through the ABI: the robot cell simulation (placement given here, as
   a lab's measured BASE_DATA, so the program runs in seconds under valgrind) and the structure
   check of every printed state; their figures agree with their issue and layer lists, bad
   options are refused by name, wires from elsewhere are refused, the monitor cancels them, and
   the one-call pipeline returns both reports. */
#include "check.h"

static chain build(void) {
    appg_prototype_options po = appg_prototype_options_default();
    po.height = 250;
    po.resolution.value = 16;
    po.smoothing_rounds = 2;
    appg_mesh *mesh = NULL;
    OK(appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &po, NULL, &mesh, &err));
    return chain_build(mesh);
}

/* A monitor that cancels its token at the first report past the stage's start. */
typedef struct {
    appg_cancel_token *token;
    int reports;
    double last;
} canceller;

static void cancel_when_under_way(void *userdata, uint32_t stage, const char *name, double fraction) {
    (void)stage;
    (void)name;
    canceller *c = userdata;
    c->reports++;
    c->last = fraction;
    if (fraction > 0.0) OK(appg_cancel_token_cancel(c->token, &err));
}

static const char *ROBOT = "{\"sampling\": {\"max_step_mm\": 5, \"max_step_deg\": 5}, "
                           "\"placement\": {\"base\": {\"x\": 780, \"y\": 0, \"z\": 0, \"a\": -90, \"b\": 0, \"c\": 0}}}";

static void robot_cell(const chain *c) {
    appg_simulation *sim = NULL;
    OK(appg_robot_simulate(c->lattice, c->path, ROBOT, NULL, &sim, &err));
    appg_robot_summary s;
    OK(appg_simulation_summary(sim, &s, &err));
    CHECK(s.automatic == 0 && s.base[0] == 780 && s.base[3] == -90);
    CHECK(s.feasible == 1 && s.reachable_share == 1.0);
    CHECK(s.samples >= c->n_visits && s.time_s > 0);
    CHECK(s.worst_wrist_deg >= 0 && s.worst_wrist_visit < c->n_visits);

    size_t n = 0, len = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_simulation_issues(sim, NULL, 0, &n, &err));
    appg_robot_issue *issues = malloc((n + 1) * sizeof(appg_robot_issue));
    CHECK(issues != NULL);
    OK(appg_simulation_issues(sim, issues, n, &len, &err));
    size_t errors = 0, warnings = 0;
    for (size_t i = 0; i < n; i++) {
        const appg_robot_issue *x = &issues[i];
        CHECK(x->kind <= APPG_ROBOT_ISSUE_PLATE_COLLISION && x->visit < c->n_visits);
        CHECK(x->first_sample <= x->sample && x->sample <= x->last_sample && x->last_sample < s.samples);
        if (x->kind == APPG_ROBOT_ISSUE_NOZZLE_COLLISION) CHECK(x->other_strut != APPG_NONE && x->margin < 0);
        errors += x->level == APPG_LEVEL_ERROR;
        warnings += x->level == APPG_LEVEL_WARNING;
    }
    CHECK(errors == s.errors && warnings == s.warnings);
    free(issues);

    double *joints = malloc(6 * s.samples * sizeof(double));
    CHECK(joints != NULL);
    OK(appg_simulation_joints(sim, joints, 6 * s.samples, &len, &err));
    CHECK(len == 6 * s.samples);
    for (size_t k = 0; k < len; k++) CHECK(fabs(joints[k]) <= 350.0); /* inside A6's absolute range */
    free(joints);
    uint32_t *at = malloc(c->n_visits * sizeof(uint32_t));
    CHECK(at != NULL);
    OK(appg_simulation_visit_samples(sim, at, c->n_visits, &len, &err));
    CHECK(len == c->n_visits);
    for (size_t v = 1; v < len; v++) CHECK(at[v - 1] < at[v] && at[v] < s.samples);
    free(at);

    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_simulation_report_json(sim, NULL, 0, &len, &err));
    char *text = malloc(len);
    CHECK(text != NULL);
    OK(appg_simulation_report_json(sim, text, len, &len, &err));
    CHECK(strstr(text, "\"placement\"") != NULL && strstr(text, "\"first_joints_deg\"") != NULL);
    if (s.errors > 0) CHECK(strstr(text, "\"fix\"") != NULL);
    free(text);

    /* The KRL as simulated: it starts at the simulated first pose, not at a home with A5 = 0. */
    appg_export *krl = NULL;
    OK(appg_simulation_export(sim, c->path, APPG_EXPORT_KRL, NULL, &krl, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_export_file_text(krl, 0, NULL, 0, &len, &err));
    char *src = malloc(len);
    CHECK(src != NULL);
    OK(appg_export_file_text(krl, 0, src, len, &len, &err));
    CHECK(strstr(src, "PTP APPG_START") != NULL && strstr(src, "simulated with the part at BASE_DATA[1]") != NULL);
    free(src);
    appg_export_free(krl);
    /* The RAPID as simulated: from the simulated first pose, with the configuration monitored. */
    OK(appg_simulation_export(sim, c->path, APPG_EXPORT_RAPID, NULL, &krl, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_export_file_text(krl, 0, NULL, 0, &len, &err));
    src = malloc(len);
    CHECK(src != NULL);
    OK(appg_export_file_text(krl, 0, src, len, &len, &err));
    CHECK(strstr(src, "MoveAbsJ appg_start") != NULL && strstr(src, "ConfL \\On;") != NULL);
    free(src);
    appg_export_free(krl);
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "is not an export format",
           appg_simulation_export(sim, c->path, 99, NULL, &krl, &err));
    CHECK(krl == NULL);
    appg_path *other_path = NULL;
    appg_path_options pao = appg_path_options_default();
    OK(appg_path_build(c->lattice, c->graph, c->adjusted, &pao, NULL, &other_path, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the simulation ran another path than this one",
           appg_simulation_export(sim, other_path, APPG_EXPORT_KRL, NULL, &krl, &err));
    CHECK(krl == NULL);
    appg_path_free(other_path);
    appg_simulation_free(sim);

    /* Bad options by name, wires from elsewhere, a cancel within the stage: *out stays NULL. */
    sim = (appg_simulation *)&len;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "tool.length", appg_robot_simulate(c->lattice, c->path, "{\"tool\": {\"length\": -1}}", NULL, &sim, &err));
    CHECK(sim == NULL);
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "unknown field `tol`", appg_robot_simulate(c->lattice, c->path, "{\"tol\": 1}", NULL, &sim, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "robot options", appg_robot_simulate(c->lattice, c->path, "[]", NULL, &sim, &err));
    appg_lattice *other = NULL;
    appg_lattice_options lo = appg_lattice_options_default();
    OK(appg_lattice_build(NULL, c->adjusted, c->graph, c->order, &lo, NULL, &other, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the path was not sequenced from this lattice",
           appg_robot_simulate(other, c->path, ROBOT, NULL, &sim, &err));
    canceller k = {0};
    OK(appg_cancel_token_new(&k.token, &err));
    appg_monitor m = {cancel_when_under_way, &k, k.token};
    EXPECT(APPG_STATUS_CANCELLED, "cancelled", appg_robot_simulate(c->lattice, c->path, ROBOT, &m, &sim, &err));
    CHECK(sim == NULL && k.reports >= 2 && k.last > 0 && k.last < 1);
    appg_cancel_token_free(k.token);
    appg_lattice_free(other);
    printf("checks: robot cell: %zu samples, %zu errors, %zu warnings, |A5| >= %.1f deg\n", s.samples, s.errors,
           s.warnings, s.worst_wrist_deg);
}

static void structure(const chain *c) {
    appg_structure *st = NULL;
    OK(appg_structure_analyse(c->lattice, NULL, NULL, &st, &err));
    appg_structure_figures s;
    OK(appg_structure_summary(st, &s, &err));
    CHECK(s.states == c->n_curves && s.tolerance == 1.5 && s.unstable == 0);
    CHECK(s.pass == 1 && s.worst_mm > 0 && s.worst_mm < s.tolerance && s.worst_node != APPG_NONE);
    appg_structure_layer *layers = malloc(c->n_curves * sizeof(appg_structure_layer));
    uint32_t *order = malloc(c->n_curves * sizeof(uint32_t));
    CHECK(layers != NULL && order != NULL);
    size_t len = 0;
    OK(appg_structure_layers(st, layers, c->n_curves, &len, &err));
    OK(appg_order_curves(c->order, order, c->n_curves, &len, &err));
    double worst = 0;
    for (size_t i = 0; i < len; i++) {
        CHECK(layers[i].curve == order[i] && layers[i].pass == 1);
        if (layers[i].max_displacement_mm > worst) worst = layers[i].max_displacement_mm;
    }
    CHECK(worst == s.worst_mm); /* the worst state is the worst layer's */
    free(layers);
    free(order);
    uint32_t nodes[4], offsets[4];
    size_t n_nodes = 9, n_offsets = 9;
    OK(appg_structure_unsupported(st, 0, nodes, 4, &n_nodes, offsets, 4, &n_offsets, &err));
    CHECK(n_nodes == 0 && n_offsets == 1 && offsets[0] == 0);
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "does not exist",
           appg_structure_unsupported(st, s.states, nodes, 4, &n_nodes, offsets, 4, &n_offsets, &err));
    CHECK(n_nodes == 0 && n_offsets == 0);
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_structure_report_json(st, NULL, 0, &len, &err));
    char *text = malloc(len);
    CHECK(text != NULL);
    OK(appg_structure_report_json(st, text, len, &len, &err));
    CHECK(strstr(text, "\"layers\"") != NULL && strstr(text, "\"stable\"") != NULL);
    free(text);
    appg_structure_free(st);
    st = (appg_structure *)&len;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "tolerance", appg_structure_analyse(c->lattice, "{\"tolerance\": 0}", NULL, &st, &err));
    CHECK(st == NULL);
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "steel", appg_structure_analyse(c->lattice, "{\"material\": \"steel\"}", NULL, &st, &err));
    printf("checks: structure: %zu states, largest deflection %.4f mm\n", s.states, s.worst_mm);
}

static void pipeline(const chain *c) {
    appg_path *path = NULL;
    OK(appg_pipeline_run(c->mesh, "{\"structure\": {}}", NULL, &path, &err));
    size_t len = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_checks_json(path, NULL, 0, &len, &err));
    char *text = malloc(len);
    CHECK(text != NULL);
    OK(appg_path_checks_json(path, text, len, &len, &err));
    CHECK(strstr(text, "\"robot\":null") != NULL && strstr(text, "\"structure\":{") != NULL);
    OK(appg_path_checks_json(c->path, text, len, &len, &err)); /* appg_path_build: none */
    CHECK(strcmp(text, "{\"robot\":null,\"structure\":null}") == 0);
    free(text);
    appg_path_free(path);
}

int main(void) {
    chain c = build();
    robot_cell(&c);
    structure(&c);
    pipeline(&c);
    chain_free(&c);
    printf("checks: ok\n");
    return 0;
}
