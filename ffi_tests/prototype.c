/* The paper's prototypes and skeleton meshes through the ABI. */
#include "check.h"

/* Checks a generated mesh: one component of genus 0 with `loops` openings, the lowest at z = 0 facing down. */
static void check_tube(const appg_mesh *m, size_t loops) {
    size_t n = 0;
    int64_t genus = -1;
    OK(appg_mesh_n_boundary_loops(m, &n, &err));
    CHECK(n == loops);
    OK(appg_mesh_genus(m, &genus, &err));
    CHECK(genus == 0);
    double lowest = INFINITY, normal_z = 0;
    for (size_t l = 0; l < loops; l++) {
        appg_boundary_loop info;
        OK(appg_mesh_boundary_loop(m, l, &info, &err));
        if (info.mean_z < lowest) {
            lowest = info.mean_z;
            normal_z = info.normal[2];
        }
    }
    CHECK_NEAR(lowest, 0.0, 1e-6);
    CHECK(normal_z < -0.999);
}

int main(void) {
    appg_prototype_options o = appg_prototype_options_default();
    CHECK(o.height == 700.0 && o.resolution.kind == APPG_RESOLUTION_SEGMENTS_AROUND_ROOT && o.resolution.value == 48.0);
    CHECK(o.branch_count == 3 && o.blend > 0.0);
    o.resolution.value = 16; /* coarse: the harness also runs under valgrind */
    o.smoothing_rounds = 2;

    appg_mesh *m = NULL;
    OK(appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &o, NULL, &m, &err));
    check_tube(m, 3);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    size_t nv = 0, len = 0;
    OK(appg_mesh_n_vertices(m, &nv, &err));
    double *xyz = malloc(3 * nv * sizeof(double));
    CHECK(xyz);
    OK(appg_mesh_positions(m, xyz, 3 * nv, &len, &err));
    for (size_t i = 0; i < len; i++) {
        lo[i % 3] = fmin(lo[i % 3], xyz[i]);
        hi[i % 3] = fmax(hi[i % 3], xyz[i]);
    }
    CHECK_NEAR(lo[2], 0.0, 1e-6);
    CHECK(hi[2] > 650.0 && hi[2] < 760.0); /* 700 mm high, tube ends tilted */
    free(xyz);
    appg_mesh_free(m);

    OK(appg_prototype_build(APPG_PROTOTYPE_MULTI_BRANCH, &o, NULL, &m, &err));
    check_tube(m, 4);
    appg_mesh_free(m);
    o.branch_count = 4;
    OK(appg_prototype_build(APPG_PROTOTYPE_MULTI_BRANCH, &o, NULL, &m, &err));
    check_tube(m, 5);
    appg_mesh_free(m);
    o.branch_count = 3;
    OK(appg_prototype_build(APPG_PROTOTYPE_MULTI_LEVEL, &o, NULL, &m, &err));
    check_tube(m, 4);
    appg_mesh_free(m);

    /* a Y from a skeleton: root, joint, two leaves */
    const double nodes[] = {0, 0, 0, 0, 0, 200, 120, 0, 400, -120, 0, 400};
    const double radii[] = {40, 40, 30, 30};
    uint32_t parents[] = {UINT32_MAX, 0, 1, 1};
    OK(appg_prototype_from_skeleton(nodes, radii, parents, 4, &o, NULL, &m, &err));
    check_tube(m, 3);
    appg_mesh_free(m);

    /* bad options and skeletons */
    appg_mesh *untouched = (appg_mesh *)&untouched; /* not NULL: every failed call must clear it */
    appg_prototype_options bad = o;
    bad.resolution.kind = 7;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "7 is not a known resolution kind", appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &bad, NULL, &untouched, &err));
    bad = o;
    bad.resolution.value = 2.5;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "2.5", appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &bad, NULL, &untouched, &err));
    bad = o;
    bad.height = -700;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "height", appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &bad, NULL, &untouched, &err));
    bad.height = NAN;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "height", appg_prototype_build(APPG_PROTOTYPE_MULTI_LEVEL, &bad, NULL, &untouched, &err));
    bad = o;
    bad.branch_count = 9;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "9", appg_prototype_build(APPG_PROTOTYPE_MULTI_BRANCH, &bad, NULL, &untouched, &err));
    bad = o;
    bad.resolution.kind = APPG_RESOLUTION_EDGE_LENGTH;
    bad.resolution.value = 60.0; /* 5 edges around the 50 mm leaves */
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "too coarse", appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &bad, NULL, &untouched, &err));
    parents[2] = 3;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "node 2 has parent 3", appg_prototype_from_skeleton(nodes, radii, parents, 4, &o, NULL, &untouched, &err));
    parents[2] = 1;
    const double bad_radii[] = {40, 40, NAN, 30};
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "node 2 has radius", appg_prototype_from_skeleton(nodes, bad_radii, parents, 4, &o, NULL, &untouched, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "at least 2 nodes", appg_prototype_from_skeleton(nodes, radii, parents, 1, &o, NULL, &untouched, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`radii`", appg_prototype_from_skeleton(nodes, NULL, parents, 4, &o, NULL, &untouched, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`options`", appg_prototype_from_skeleton(nodes, radii, parents, 4, NULL, NULL, &untouched, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`options`", appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, NULL, NULL, &untouched, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`options`", appg_prototype_build(APPG_PROTOTYPE_MULTI_BRANCH, NULL, NULL, &untouched, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`options`", appg_prototype_build(APPG_PROTOTYPE_MULTI_LEVEL, NULL, NULL, &untouched, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`out`", appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &o, NULL, NULL, &err));
    CHECK(untouched == NULL); /* the failed calls cleared the output */
    puts("prototype: ok");
    return 0;
}
