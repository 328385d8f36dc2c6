/* Wires that do not belong together are refused by name, however alike the handles look: every
   stage that takes two or more handles, given one from another chain (here the same prototype
   twice, so every count agrees). And one meaning of a valid order: the layer-first order is
   printable for every stage, and only the paper's rules refuse it. And Rhino's meshes: triangles
   as quads A, B, C, C, unwelded seams, documents in metres. */
#include "check.h"

static chain build(void) {
    appg_prototype_options po = appg_prototype_options_default();
    po.resolution.value = 16;
    po.smoothing_rounds = 2;
    appg_mesh *mesh = NULL;
    OK(appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &po, NULL, &mesh, &err));
    return chain_build(mesh);
}

static void mismatched(const chain *a, const chain *b) {
    appg_field_options fo = appg_field_options_default();
    appg_slice_options so = appg_slice_options_default();
    appg_lattice_options lo = appg_lattice_options_default();
    appg_path_options pao = appg_path_options_default();
    appg_layer_field *f = NULL;
    appg_layers *l = NULL;
    appg_graph *g = NULL;
    appg_order *o = NULL;
    appg_lattice *lat = NULL;
    appg_path *p = NULL;
    const uint32_t trunk[] = {0};
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the ends were chosen on another mesh than the heat solver's",
           appg_heat_solver_layer_field(a->solver, b->ends, &fo, NULL, &f, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the layer field was solved on another mesh than this one",
           appg_layers_slice(a->mesh, b->field, &so, NULL, &l, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the layers were sliced from another mesh than this one",
           appg_graph_build(a->mesh, a->values, a->nv, b->layers, &g, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the graph was built from other layers than these",
           appg_order_dfs(a->graph, b->layers, &o, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the graph was built from other layers than these",
           appg_order_lfs(a->graph, b->layers, &o, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the graph was built from other layers than these",
           appg_order_from_branches(a->graph, b->layers, trunk, 1, APPG_ORDER_RULES_PRINTABLE, &o, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the graph was built from other layers than these",
           appg_layers_adjust(b->layers, a->graph, a->order, &l, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the order was made on another graph than this one",
           appg_layers_adjust(a->layers, a->graph, b->order, &l, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the layers were not adjusted along this graph and order",
           appg_lattice_build(NULL, a->layers, a->graph, a->order, &lo, NULL, &lat, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the layers were not adjusted along this graph and order",
           appg_lattice_build(NULL, b->adjusted, a->graph, a->order, &lo, NULL, &lat, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the layers were sliced from another mesh than this one",
           appg_lattice_build(b->mesh, a->adjusted, a->graph, a->order, &lo, NULL, &lat, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the lattice was built from other layers than this path's",
           appg_path_build(a->lattice, a->graph, b->adjusted, &pao, NULL, &p, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the lattice was built from other layers than this path's",
           appg_path_build(a->lattice, a->graph, a->layers, &pao, NULL, &p, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "the lattice was built on another graph than this path's",
           appg_path_build(a->lattice, b->graph, a->adjusted, &pao, NULL, &p, &err));
    CHECK(f == NULL && l == NULL && g == NULL && o == NULL && lat == NULL && p == NULL);
}

/* The layer-first order passes every stage (printable) and fails only the paper's rules. */
static void one_meaning_of_valid(const chain *c) {
    appg_order *lfs = NULL;
    OK(appg_order_lfs(c->graph, c->layers, &lfs, &err));
    size_t n = 0, len = 0;
    OK(appg_layers_n_curves(c->layers, &n, &err));
    uint32_t *curves = malloc(n * sizeof(uint32_t));
    CHECK(curves != NULL);
    OK(appg_order_curves(lfs, curves, n, &len, &err));
    OK(appg_order_validate(c->graph, curves, n, APPG_ORDER_RULES_PRINTABLE, &err));
    EXPECT(APPG_STATUS_TOPOLOGY, "Criteria 1", appg_order_validate(c->graph, curves, n, APPG_ORDER_RULES_PAPER, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "rules 7 is not a known set of order rules",
           appg_order_validate(c->graph, curves, n, 7, &err));
    appg_layers *adjusted = NULL;
    OK(appg_layers_adjust(c->layers, c->graph, lfs, &adjusted, &err));
    appg_lattice_options lo = appg_lattice_options_default();
    appg_lattice *lattice = NULL;
    OK(appg_lattice_build(NULL, adjusted, c->graph, lfs, &lo, NULL, &lattice, &err));
    appg_path_options pao = appg_path_options_default();
    appg_path *path = NULL;
    OK(appg_path_build(lattice, c->graph, adjusted, &pao, NULL, &path, &err));

    /* Branch-level editing: the children's order swapped, and what may come next. */
    size_t nb = 0, no = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_graph_branches(c->graph, NULL, 0, &len, NULL, 0, &no, &err));
    nb = no - 1;
    CHECK(nb == 3);
    const uint32_t swapped[] = {0, 2, 1}, child_first[] = {1, 0, 2};
    appg_order *edited = NULL;
    OK(appg_order_from_branches(c->graph, c->layers, swapped, 3, APPG_ORDER_RULES_PAPER, &edited, &err));
    appg_order_free(edited);
    edited = (appg_order *)&len;
    EXPECT(APPG_STATUS_TOPOLOGY, "Criteria 2",
           appg_order_from_branches(c->graph, c->layers, child_first, 3, APPG_ORDER_RULES_PRINTABLE, &edited, &err));
    CHECK(edited == NULL);
    uint32_t next[8];
    OK(appg_order_next(c->graph, NULL, 0, APPG_ORDER_RULES_PRINTABLE, next, 8, &len, &err));
    CHECK(len == 1 && next[0] == curves[0]); /* only the plate layer can start */
    OK(appg_order_next(c->graph, curves, n, APPG_ORDER_RULES_PRINTABLE, next, 8, &len, &err));
    CHECK(len == 0); /* a whole order: nothing left */
    appg_path_free(path);
    appg_lattice_free(lattice);
    appg_layers_free(adjusted);
    appg_order_free(lfs);
    free(curves);
}

/* A unit quad strip closed into a tube (8 x 4 quads), open at both ends, as triangles A, B, C, C,
   in metres, with every vertex of the seam column doubled. */
static void rhino_meshes(void) {
    enum { NU = 8, NV = 4 };
    double xyz[3 * ((NU + 1) * (NV + 1))];
    uint32_t quads[4 * 2 * NU * NV], sizes[2 * NU * NV];
    size_t nv = 0, nq = 0;
    for (int j = 0; j <= NV; j++) {
        for (int i = 0; i <= NU; i++) { /* column NU duplicates column 0: the unwelded seam */
            double a = 2.0 * 3.141592653589793 * (i % NU) / NU;
            xyz[3 * nv] = 0.05 * cos(a);
            xyz[3 * nv + 1] = 0.05 * sin(a);
            xyz[3 * nv + 2] = 0.05 * j;
            nv++;
        }
    }
    for (int j = 0; j < NV; j++) {
        for (int i = 0; i < NU; i++) {
            uint32_t a = (uint32_t)(j * (NU + 1) + i), b = a + 1, c = b + NU + 1, d = a + NU + 1;
            const uint32_t t[2][4] = {{a, b, c, c}, {a, c, d, d}};
            for (int k = 0; k < 2; k++) {
                memcpy(&quads[4 * nq], t[k], sizeof t[k]);
                sizes[nq++] = 4;
            }
        }
    }
    appg_mesh_options mo = appg_mesh_options_default();
    CHECK(mo.unit == APPG_UNIT_MILLIMETRE && mo.weld_tolerance == 0.0);
    mo.unit = APPG_UNIT_METRE;
    appg_mesh *loose = NULL, *welded = NULL;
    OK(appg_mesh_new(xyz, nv, quads, 4 * nq, sizes, nq, &mo, &loose, &err));
    size_t n_tri = 0, loops = 0, len = 0;
    OK(appg_mesh_n_triangles(loose, &n_tri, &err));
    CHECK(n_tri == nq); /* A, B, C, C is one triangle */
    char text[1024];
    OK(appg_mesh_warnings(loose, text, sizeof text, &len, &err));
    CHECK(strstr(text, "boundary vertices coincide") != NULL && strstr(text, "weld tolerance") != NULL);
    mo.weld_tolerance = 1e-6; /* a micrometre, in the document's metres */
    OK(appg_mesh_new(xyz, nv, quads, 4 * nq, sizes, nq, &mo, &welded, &err));
    OK(appg_mesh_n_boundary_loops(welded, &loops, &err));
    CHECK(loops == 2); /* welded into a tube: two open ends */
    OK(appg_mesh_warnings(welded, text, sizeof text, &len, &err));
    CHECK(strstr(text, "welded") != NULL && strstr(text, "boundary vertices coincide") == NULL);
    /* Coordinates come back in the document's unit, lengths in mm. */
    double back[3 * ((NU + 1) * (NV + 1))];
    OK(appg_mesh_positions(welded, back, sizeof back / sizeof back[0], &len, &err));
    for (size_t k = 0; k < len; k++) CHECK_NEAR(back[k], xyz[k], 1e-12);
    appg_boundary_loop info;
    OK(appg_mesh_boundary_loop(welded, 0, &info, &err));
    CHECK_NEAR(info.perimeter, 8 * 2 * 50.0 * sin(3.141592653589793 / 8), 1e-9); /* mm */
    CHECK(info.mean_z < 1.0);                                                     /* metres */
    mo.unit = 9;
    appg_mesh *none = (appg_mesh *)&len;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "9 is not a known length unit",
           appg_mesh_new(xyz, nv, quads, 4 * nq, sizes, nq, &mo, &none, &err));
    CHECK(none == NULL);
    appg_mesh_free(loose);
    appg_mesh_free(welded);
}

int main(void) {
    chain a = build(), b = build();
    mismatched(&a, &b);
    one_meaning_of_valid(&a);
    chain_free(&a);
    chain_free(&b);
    rhino_meshes();
    puts("wiring: ok");
    return 0;
}
