/* The mesh handle: construction, accessors, the buffer convention and malformed input. */
#include "check.h"

static double *xyz;
static uint32_t *idx, *sizes;
static size_t nv, ni, nf;

static appg_mesh *make(void) {
    appg_mesh *m = NULL;
    OK(appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, &m, &err));
    CHECK(m != NULL);
    return m;
}

static void counts(const appg_mesh *m) {
    size_t n = 0;
    int64_t genus = -1;
    OK(appg_mesh_n_vertices(m, &n, &err));
    CHECK(n == 80);
    OK(appg_mesh_n_faces(m, &n, &err));
    CHECK(n == 64);
    OK(appg_mesh_n_triangles(m, &n, &err));
    CHECK(n == 128);
    OK(appg_mesh_n_boundary_loops(m, &n, &err));
    CHECK(n == 2);
    OK(appg_mesh_genus(m, &genus, &err));
    CHECK(genus == 0);
}

static void arrays(const appg_mesh *m) {
    size_t len = 0;
    /* size query: NULL buffer, capacity 0 */
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "needs 240 elements", appg_mesh_positions(m, NULL, 0, &len, &err));
    CHECK(len == 240);
    double small[10];
    for (int i = 0; i < 10; i++) small[i] = -7.0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "holds 10", appg_mesh_positions(m, small, 10, &len, &err));
    for (int i = 0; i < 10; i++) CHECK(small[i] == -7.0); /* untouched */
    double pos[240];
    OK(appg_mesh_positions(m, pos, 240, &len, &err));
    CHECK(len == 240 && memcmp(pos, xyz, sizeof pos) == 0);

    uint32_t tri[384], faces[128];
    OK(appg_mesh_triangles(m, tri, 384, &len, &err));
    CHECK(len == 384);
    for (size_t i = 0; i < len; i++) CHECK(tri[i] < 80);
    OK(appg_mesh_triangle_faces(m, faces, 128, &len, &err));
    CHECK(len == 128);
    for (uint32_t t = 0; t < 128; t++) CHECK(faces[t] == t / 2); /* each quad gives two triangles */

    size_t n_verts = 0, n_offsets = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "needs 32",
           appg_mesh_boundary_loops(m, NULL, 0, &n_verts, NULL, 0, &n_offsets, &err));
    CHECK(n_verts == 32 && n_offsets == 3);
    uint32_t loop_v[32], offsets[3] = {99, 99, 99};
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "`offsets` needs 3 elements but holds 2",
           appg_mesh_boundary_loops(m, loop_v, 32, &n_verts, offsets, 2, &n_offsets, &err));
    CHECK(offsets[0] == 99); /* neither buffer written */
    OK(appg_mesh_boundary_loops(m, loop_v, 32, &n_verts, offsets, 3, &n_offsets, &err));
    CHECK(offsets[0] == 0 && offsets[1] == 16 && offsets[2] == 32);
    for (size_t l = 0; l < 2; l++) {
        appg_boundary_loop info;
        OK(appg_mesh_boundary_loop(m, l, &info, &err));
        CHECK(info.n_vertices == 16);
        CHECK_NEAR(info.perimeter, 32.0 * sin(3.141592653589793 / 16.0), 1e-12);
        CHECK_NEAR(info.centroid[0], 0.0, 1e-12);
        CHECK_NEAR(info.normal[2], info.mean_z < 0.5 ? -1.0 : 1.0, 1e-9); /* out of each opening */
        for (uint32_t k = offsets[l]; k < offsets[l + 1]; k++) CHECK_NEAR(xyz[3 * loop_v[k] + 2], info.mean_z, 1e-12);
    }
    appg_boundary_loop info;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "boundary loop 2 does not exist", appg_mesh_boundary_loop(m, 2, &info, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`out` is NULL", appg_mesh_boundary_loop(m, 0, NULL, &err));

    char text[8];
    OK(appg_mesh_warnings(m, text, sizeof text, &len, &err));
    CHECK(len == 1 && text[0] == '\0');
}

/* Every accessor refuses NULL arguments with NULL_ARGUMENT naming the argument. */
static void null_arguments(const appg_mesh *m) {
    size_t n;
    int64_t g;
    double d[1];
    uint32_t u[1];
    appg_boundary_loop info;
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_n_vertices(NULL, &n, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`out`", appg_mesh_n_vertices(m, NULL, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_n_triangles(NULL, &n, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_n_faces(NULL, &n, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_n_boundary_loops(NULL, &n, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`out`", appg_mesh_genus(m, NULL, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_genus(NULL, &g, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_positions(NULL, d, 1, &n, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`len`", appg_mesh_positions(m, d, 1, NULL, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`xyz` is NULL but its capacity is 5", appg_mesh_positions(m, NULL, 5, &n, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_triangles(NULL, u, 1, &n, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_triangle_faces(NULL, u, 1, &n, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`len`", appg_mesh_boundary_loops(m, u, 1, &n, u, 1, NULL, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_boundary_loop(NULL, 0, &info, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_warnings(NULL, NULL, 0, &n, &err));
    /* err may be NULL: the status alone comes back, nothing leaks */
    CHECK(appg_mesh_n_vertices(NULL, &n, NULL) == APPG_STATUS_NULL_ARGUMENT);
}

/* Malformed input through appg_mesh_new: each case gets its status and a message naming the element. */
static void malformed(void) {
    appg_mesh *m = (appg_mesh *)&m; /* not NULL: every failed call must clear it */
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`xyz` is NULL but its length is 240",
           appg_mesh_new(NULL, nv, idx, ni, sizes, nf, NULL, &m, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`indices`", appg_mesh_new(xyz, nv, NULL, ni, sizes, nf, NULL, &m, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`face_sizes`", appg_mesh_new(xyz, nv, idx, ni, NULL, nf, NULL, &m, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`out`", appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, NULL, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "larger than any array", appg_mesh_new(xyz, SIZE_MAX / 2, idx, ni, sizes, nf, NULL, &m, &err));
    EXPECT(APPG_STATUS_INVALID_MESH, "no vertices", appg_mesh_new(NULL, 0, idx, ni, sizes, nf, NULL, &m, &err));
    EXPECT(APPG_STATUS_INVALID_MESH, "no faces", appg_mesh_new(xyz, nv, NULL, 0, NULL, 0, NULL, &m, &err));
    EXPECT(APPG_STATUS_INVALID_MESH, "add up to 256 indices, but 255",
           appg_mesh_new(xyz, nv, idx, ni - 1, sizes, nf, NULL, &m, &err));

    uint32_t saved = idx[17];
    idx[17] = 9001;
    EXPECT(APPG_STATUS_INVALID_MESH, "face 4 uses vertex 9001, but the mesh has 80 vertices",
           appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, &m, &err));
    idx[17] = idx[16];
    EXPECT(APPG_STATUS_INVALID_MESH, "face 4 uses vertex", appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, &m, &err));
    idx[17] = saved;

    double z = xyz[3 * 5 + 1];
    xyz[3 * 5 + 1] = NAN;
    EXPECT(APPG_STATUS_INVALID_MESH, "vertex 5 has a non-finite", appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, &m, &err));
    xyz[3 * 5 + 1] = INFINITY;
    EXPECT(APPG_STATUS_INVALID_MESH, "vertex 5 has a non-finite", appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, &m, &err));
    xyz[3 * 5 + 1] = z;

    uint32_t first[4];
    memcpy(first, idx, sizeof first);
    for (int k = 0; k < 4; k++) idx[k] = first[3 - k]; /* face 0 flipped */
    EXPECT(APPG_STATUS_INVALID_MESH, "inconsistent orientation", appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, &m, &err));
    memcpy(idx, first, sizeof first);

    sizes[0] = 2;
    sizes[1] = 6;
    EXPECT(APPG_STATUS_INVALID_MESH, "face 0 has 2 vertices", appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, &m, &err));
    sizes[0] = sizes[1] = 4;

    /* zero-area triangle: three collinear points */
    const double line[] = {0, 0, 0, 1, 0, 0, 2, 0, 0};
    const uint32_t tri[] = {0, 1, 2}, three[] = {3};
    EXPECT(APPG_STATUS_INVALID_MESH, "zero area", appg_mesh_new(line, 3, tri, 3, three, 1, NULL, &m, &err));

    /* closed surface: a tetrahedron */
    const double tet[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const uint32_t tet_idx[] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2}, tet_sizes[] = {3, 3, 3, 3};
    EXPECT(APPG_STATUS_INVALID_MESH, "closed", appg_mesh_new(tet, 4, tet_idx, 12, tet_sizes, 4, NULL, &m, &err));

    /* non-manifold edge: three triangles on edge (0, 1) */
    const double fan[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
    const uint32_t fan_idx[] = {0, 1, 2, 1, 0, 3, 0, 1, 4}, fan_sizes[] = {3, 3, 3};
    EXPECT(APPG_STATUS_INVALID_MESH, "non-manifold edge (0, 1)", appg_mesh_new(fan, 5, fan_idx, 9, fan_sizes, 3, NULL, &m, &err));

    /* two components: two separate triangles */
    const double two[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0};
    const uint32_t two_idx[] = {0, 1, 2, 3, 4, 5}, two_sizes[] = {3, 3};
    EXPECT(APPG_STATUS_INVALID_MESH, "2 connected components", appg_mesh_new(two, 6, two_idx, 6, two_sizes, 2, NULL, &m, &err));

    CHECK(appg_mesh_new(xyz, nv, idx, ni - 1, sizes, nf, NULL, &m, NULL) == APPG_STATUS_INVALID_MESH);
    CHECK(m == NULL); /* the failed calls cleared the output */
}

/* An unreferenced vertex is kept and reported as a warning. */
static void warnings(void) {
    double *more = malloc((3 * nv + 3) * sizeof(double));
    CHECK(more);
    memcpy(more, xyz, 3 * nv * sizeof(double));
    more[3 * nv] = more[3 * nv + 1] = more[3 * nv + 2] = 9.0;
    appg_mesh *m = NULL;
    OK(appg_mesh_new(more, nv + 1, idx, ni, sizes, nf, NULL, &m, &err));
    size_t len = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "`text` needs", appg_mesh_warnings(m, NULL, 0, &len, &err));
    char *text = malloc(len);
    CHECK(text);
    OK(appg_mesh_warnings(m, text, len, &len, &err));
    CHECK(strlen(text) + 1 == len);
    CHECK(strstr(text, "used by no face (first: vertex 80)") != NULL);
    free(text);
    free(more);
    appg_mesh_free(m);
}

int main(void) {
    cylinder(16, 4, &xyz, &nv, &idx, &ni, &sizes, &nf);
    appg_mesh *m = make();
    counts(m);
    arrays(m);
    null_arguments(m);
    malformed();
    warnings();
    appg_mesh_free(m);
    appg_mesh_free(NULL);

    /* A success writes NULL into *err even when it held something. */
    appg_error *err = (appg_error *)&err;
    appg_mesh *m2 = NULL;
    CHECK(appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, &m2, &err) == APPG_STATUS_OK && err == NULL);
    appg_mesh_free(m2);

    free(xyz);
    free(idx);
    free(sizes);
    puts("mesh: ok");
    return 0;
}
