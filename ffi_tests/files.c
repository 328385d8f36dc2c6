/* Mesh files through the ABI: save and load back, and every kind of bad file. argv[1]: a scratch directory. */
#include "check.h"

static char path_buf[4096];

static const char *in_scratch(const char *dir, const char *name) {
    snprintf(path_buf, sizeof path_buf, "%s/%s", dir, name);
    return path_buf;
}

static void write_text(const char *path, const char *text) {
    FILE *f = fopen(path, "wb");
    CHECK(f != NULL);
    CHECK(fputs(text, f) >= 0);
    CHECK(fclose(f) == 0);
}

static void round_trip(const appg_mesh *m, const char *path, const double *xyz, size_t nv) {
    OK(appg_mesh_save(m, path, &err));
    appg_mesh *back = NULL;
    OK(appg_mesh_load(path, NULL, &back, &err));
    size_t n = 0, len = 0;
    OK(appg_mesh_n_vertices(back, &n, &err));
    CHECK(n == nv);
    OK(appg_mesh_n_triangles(back, &n, &err));
    CHECK(n == 128);
    OK(appg_mesh_n_boundary_loops(back, &n, &err));
    CHECK(n == 2);
    double *pos = malloc(3 * nv * sizeof(double));
    CHECK(pos);
    OK(appg_mesh_positions(back, pos, 3 * nv, &len, &err));
    /* STL welds and may renumber: compare the sets by their sums */
    double sum_in = 0, sum_out = 0;
    for (size_t i = 0; i < 3 * nv; i++) {
        sum_in += xyz[i] * (double)(i % 3 + 1);
        sum_out += pos[i] * (double)(i % 3 + 1);
    }
    CHECK_NEAR(sum_in, sum_out, 1e-4);
    free(pos);
    appg_mesh_free(back);
}

int main(int argc, char **argv) {
    CHECK(argc == 2);
    const char *dir = argv[1];
    double *xyz;
    uint32_t *idx, *sizes;
    size_t nv, ni, nf;
    cylinder(16, 4, &xyz, &nv, &idx, &ni, &sizes, &nf);
    appg_mesh *m = NULL;
    OK(appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, &m, &err));

    round_trip(m, in_scratch(dir, "cylinder.obj"), xyz, nv);
    round_trip(m, in_scratch(dir, "cylinder.ply"), xyz, nv);
    round_trip(m, in_scratch(dir, "cylinder.STL"), xyz, nv);

    appg_mesh *out = (appg_mesh *)&out; /* not NULL: every failed call must clear it */
    EXPECT(APPG_STATUS_IO, "no-such-file.obj", appg_mesh_load(in_scratch(dir, "no-such-file.obj"), NULL, &out, &err));
    write_text(in_scratch(dir, "short.obj"), "v 0 0 0\nv 1 0\nf 1 2 3\n");
    EXPECT(APPG_STATUS_PARSE, "line 2", appg_mesh_load(path_buf, NULL, &out, &err));
    write_text(in_scratch(dir, "range.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    EXPECT(APPG_STATUS_PARSE, "line 4", appg_mesh_load(path_buf, NULL, &out, &err));
    write_text(in_scratch(dir, "closed.obj"),
               "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n");
    EXPECT(APPG_STATUS_INVALID_MESH, "closed.obj", appg_mesh_load(path_buf, NULL, &out, &err));
    write_text(in_scratch(dir, "bad.ply"), "ply\nformat ascii 1.0\nelement vertex 2\nend_header\n0 0\n");
    EXPECT(APPG_STATUS_PARSE, "bad.ply", appg_mesh_load(path_buf, NULL, &out, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "unknown mesh file type", appg_mesh_load(in_scratch(dir, "mesh.xyz"), NULL, &out, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "not valid UTF-8", appg_mesh_load("\xff.obj", NULL, &out, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`path`", appg_mesh_load(NULL, NULL, &out, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`out`", appg_mesh_load(in_scratch(dir, "cylinder.obj"), NULL, NULL, &err));
    CHECK(out == NULL); /* the failed calls cleared the output */

    EXPECT(APPG_STATUS_IO, "no-such-dir", appg_mesh_save(m, in_scratch(dir, "no-such-dir/x.obj"), &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "unknown mesh file type", appg_mesh_save(m, in_scratch(dir, "x.dxf"), &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_mesh_save(NULL, in_scratch(dir, "x.obj"), &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`path`", appg_mesh_save(m, NULL, &err));

    appg_mesh_free(m);
    free(xyz);
    free(idx);
    free(sizes);
    puts("files: ok");
    return 0;
}
