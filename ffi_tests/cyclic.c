/* A cyclic input through the ABI: two branches rejoining into one (a diamond, genus 1), built from
   a skeleton with one link. The graph reports its cycle; the lattice weaves the merge, whose
   merged curve is a branch's first curve and whose tops are the last curves of two other branches,
   each joined to it in the graph; the path has no violation. Bad links are refused by name. */
#include "check.h"

/* Trunk 0-1 splitting into arms 1-2 and 1-3; node 4 above them, on arm 2's branch and linked
   from arm 3's top; node 5 the one sink above. */
static const double xyz[] = {0, 0, 0, 0, 0, 250, 150, 0, 450, -150, 0, 450, 0, 0, 650, 0, 0, 900};
static const double radii[] = {70, 65, 45, 45, 60, 55};
static const uint32_t parents[] = {UINT32_MAX, 0, 1, 1, 2, 4};
enum { N_NODES = 6 };

static appg_prototype_options coarse(void) {
    appg_prototype_options o = appg_prototype_options_default();
    o.resolution.value = 16; /* 715 vertices: quick under valgrind */
    return o;
}

static void bad_links(void) {
    appg_prototype_options o = coarse();
    appg_mesh *untouched = (appg_mesh *)&untouched; /* not NULL: every failed call must clear it */
    const uint32_t missing[] = {3, 9}, doubled[] = {1, 2}, itself[] = {4, 4};
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "link 3 -> 9 names a node that does not exist",
           appg_prototype_from_cyclic_skeleton(xyz, radii, parents, N_NODES, missing, 1, &o, NULL, &untouched, &err));
    CHECK(untouched == NULL);
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "would double a segment",
           appg_prototype_from_cyclic_skeleton(xyz, radii, parents, N_NODES, doubled, 1, &o, NULL, &untouched, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "join a node to itself",
           appg_prototype_from_cyclic_skeleton(xyz, radii, parents, N_NODES, itself, 1, &o, NULL, &untouched, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`links` is NULL but its length is 2",
           appg_prototype_from_cyclic_skeleton(xyz, radii, parents, N_NODES, NULL, 1, &o, NULL, &untouched, &err));
    /* No link: the tree of appg_prototype_from_skeleton, a sink at each arm's top. */
    appg_mesh *tree = NULL;
    int64_t genus = -1;
    size_t loops = 0;
    OK(appg_prototype_from_cyclic_skeleton(xyz, radii, parents, N_NODES, NULL, 0, &o, NULL, &tree, &err));
    OK(appg_mesh_genus(tree, &genus, &err));
    OK(appg_mesh_n_boundary_loops(tree, &loops, &err));
    CHECK(genus == 0 && loops == 3);
    appg_mesh_free(tree);
}

/* Whether the graph joins curves `a` and `b`. */
static int joined(const uint32_t *pairs, size_t n_pairs, uint32_t a, uint32_t b) {
    for (size_t e = 0; e < n_pairs; e += 2)
        if ((pairs[e] == a && pairs[e + 1] == b) || (pairs[e] == b && pairs[e + 1] == a)) return 1;
    return 0;
}

int main(void) {
    bad_links();
    appg_prototype_options o = coarse();
    const uint32_t links[] = {3, 4};
    appg_mesh *mesh = NULL;
    OK(appg_prototype_from_cyclic_skeleton(xyz, radii, parents, N_NODES, links, 1, &o, NULL, &mesh, &err));
    int64_t genus = -1;
    size_t loops = 0, len = 0;
    OK(appg_mesh_genus(mesh, &genus, &err));
    OK(appg_mesh_n_boundary_loops(mesh, &loops, &err));
    CHECK(genus == 1 && loops == 2); /* the root opening and the one sink */
    chain c = chain_build(mesh);

    /* the graph: one cycle, four branches (trunk, two arms, the top) */
    char text[4096];
    OK(appg_graph_report_json(c.graph, text, sizeof text, &len, &err));
    CHECK(strstr(text, "\"class\":\"cyclic\"") != NULL);
    size_t n_cc = 0, n_co = 0, n_bc = 0, n_bo = 0, n_pairs = 0;
    uint32_t cycle_offsets[4], bo[8];
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_graph_cycles(c.graph, NULL, 0, &n_cc, cycle_offsets, 4, &n_co, &err));
    CHECK(n_co == 2 && n_cc > 2);
    uint32_t *bc = malloc(c.n_curves * sizeof(uint32_t));
    CHECK(bc);
    OK(appg_graph_branches(c.graph, bc, c.n_curves, &n_bc, bo, 8, &n_bo, &err));
    CHECK(n_bo == 5 && n_bc == c.n_curves);
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_graph_edges(c.graph, NULL, 0, &n_pairs, &err));
    uint32_t *pairs = malloc(n_pairs * sizeof(uint32_t));
    CHECK(pairs);
    OK(appg_graph_edges(c.graph, pairs, n_pairs, &len, &err));
    CHECK(n_pairs == 2 * c.n_curves); /* a tree's n - 1 edges and one more closing the cycle */

    /* the lattice: one joint (the split) and one merge of two tops into the top branch */
    uint32_t mc[8], mo[8];
    size_t n_mc = 0, n_mo = 0;
    OK(appg_lattice_joints(c.lattice, mc, 8, &n_mc, mo, 8, &n_mo, &err));
    CHECK(n_mc == 3 && n_mo == 2);
    OK(appg_lattice_merges(c.lattice, mc, 8, &n_mc, mo, 8, &n_mo, &err));
    CHECK(n_mc == 3 && n_mo == 2 && mo[0] == 0 && mo[1] == 3);
    int merged_first = 0, tops_last = 0;
    for (size_t b = 0; b + 1 < n_bo; b++) {
        merged_first += mc[0] == bc[bo[b]];
        tops_last += (mc[1] == bc[bo[b + 1] - 1]) + (mc[2] == bc[bo[b + 1] - 1]);
    }
    CHECK(merged_first == 1 && tops_last == 2 && mc[1] != mc[2]);
    CHECK(joined(pairs, n_pairs, mc[1], mc[0]) && joined(pairs, n_pairs, mc[2], mc[0]));

    /* the path: printable */
    char *report = NULL;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_report_json(c.path, NULL, 0, &len, &err));
    report = malloc(len);
    CHECK(report);
    OK(appg_path_report_json(c.path, report, len, &len, &err));
    CHECK(strstr(report, "\"n_violations\":0") != NULL);
    free(report);
    free(pairs);
    free(bc);
    chain_free(&c);
    printf("cyclic: ok (merged curve %u from tops %u and %u)\n", mc[0], mc[1], mc[2]);
    return 0;
}
