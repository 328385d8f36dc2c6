/* Source and sink selection. */
#include "check.h"

static uint32_t bottom_loop(const appg_mesh *m) {
    for (uint32_t l = 0; l < 2; l++) {
        appg_boundary_loop info;
        OK(appg_mesh_boundary_loop(m, l, &info, &err));
        if (info.mean_z < 0.5) return l;
    }
    CHECK(!"no bottom loop");
    return 0;
}

static void text_of(const appg_ends *e, char *text, size_t cap) {
    size_t len = 0;
    OK(appg_ends_warnings(e, text, cap, &len, &err));
    CHECK(len == strlen(text) + 1);
}

int main(void) {
    double *xyz;
    uint32_t *idx, *sizes;
    size_t nv, ni, nf;
    cylinder(16, 4, &xyz, &nv, &idx, &ni, &sizes, &nf);
    appg_mesh *m = NULL;
    OK(appg_mesh_new(xyz, nv, idx, ni, sizes, nf, NULL, &m, &err));
    uint32_t bottom = bottom_loop(m);

    /* automatic: the lowest loop is the source, the other the only sink */
    appg_ends *e = NULL;
    OK(appg_ends_select(m, -1, NULL, 0, NULL, 0, &e, &err));
    int64_t loop = -5;
    OK(appg_ends_source_loop(e, &loop, &err));
    CHECK(loop == (int64_t)bottom);
    uint32_t src[16], sink_v[16], sink_o[2];
    size_t len = 0, olen = 0;
    OK(appg_ends_source(e, src, 16, &len, &err));
    CHECK(len == 16);
    for (size_t i = 0; i < len; i++) CHECK(xyz[3 * src[i] + 2] == 0.0);
    OK(appg_ends_sinks(e, sink_v, 16, &len, sink_o, 2, &olen, &err));
    CHECK(len == 16 && olen == 2 && sink_o[0] == 0 && sink_o[1] == 16);
    for (size_t i = 0; i < len; i++) CHECK(xyz[3 * sink_v[i] + 2] == 1.0);
    char text[512];
    text_of(e, text, sizeof text);
    CHECK(text[0] == '\0');
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "`vertices` needs 16", appg_ends_source(e, src, 3, &len, &err));
    appg_ends_free(e);

    /* the top as source: it does not face down, which is reported */
    OK(appg_ends_select(m, 1 - (int64_t)bottom, NULL, 0, NULL, 0, &e, &err));
    text_of(e, text, sizeof text);
    CHECK(strstr(text, "does not face down") != NULL);
    appg_ends_free(e);

    /* explicit vertex sets (compas_slicer's boundaryLOW / boundaryHIGH) */
    const uint32_t low[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    const uint32_t high[] = {64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79};
    OK(appg_ends_select(m, -1, low, 16, high, 16, &e, &err));
    OK(appg_ends_source_loop(e, &loop, &err));
    CHECK(loop == (int64_t)bottom); /* the set is a whole loop */
    OK(appg_ends_sinks(e, sink_v, 16, &len, sink_o, 2, &olen, &err));
    CHECK(len == 16 && memcmp(sink_v, high, sizeof high) == 0);
    appg_ends_free(e);
    /* vertices off the boundary are a valid source too, on no loop */
    const uint32_t ring[] = {16, 17, 18};
    OK(appg_ends_select(m, -1, ring, 3, NULL, 0, &e, &err));
    OK(appg_ends_source_loop(e, &loop, &err));
    CHECK(loop == -1);
    uint32_t both_v[32], both_o[3];
    OK(appg_ends_sinks(e, both_v, 32, &len, both_o, 3, &olen, &err)); /* then both loops are sinks */
    CHECK(len == 32 && olen == 3 && both_o[1] == 16);
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`out`", appg_ends_source_loop(e, NULL, &err));
    appg_ends_free(e);

    /* bad selections */
    appg_ends *untouched = (appg_ends *)&untouched; /* not NULL: every failed call must clear it */
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "source loop 5 does not exist", appg_ends_select(m, 5, NULL, 0, NULL, 0, &untouched, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "source_loop -2", appg_ends_select(m, -2, NULL, 0, NULL, 0, &untouched, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "source_loop 0", appg_ends_select(m, 0, low, 16, NULL, 0, &untouched, &err));
    const uint32_t far[] = {9999};
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "source vertex 9999 does not exist", appg_ends_select(m, -1, far, 1, NULL, 0, &untouched, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "vertex 0 is in both", appg_ends_select(m, -1, low, 16, low, 4, &untouched, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`source_vertices` is NULL but its length is 4", appg_ends_select(m, -1, NULL, 4, NULL, 0, &untouched, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`mesh`", appg_ends_select(NULL, -1, NULL, 0, NULL, 0, &untouched, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`out`", appg_ends_select(m, -1, NULL, 0, NULL, 0, NULL, &err));
    CHECK(untouched == NULL); /* the failed calls cleared the output */
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`ends`", appg_ends_source(NULL, NULL, 0, &len, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`ends`", appg_ends_source_loop(NULL, &loop, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`ends`", appg_ends_sinks(NULL, NULL, 0, &len, NULL, 0, &olen, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`ends`", appg_ends_warnings(NULL, NULL, 0, &len, &err));

    /* a disk has one boundary loop: nothing to print towards */
    const double tri_xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t tri[] = {0, 1, 2}, three[] = {3};
    appg_mesh *disk = NULL;
    OK(appg_mesh_new(tri_xyz, 3, tri, 3, three, 1, NULL, &disk, &err));
    EXPECT(APPG_STATUS_TOPOLOGY, "no sink", appg_ends_select(disk, -1, NULL, 0, NULL, 0, &untouched, &err));
    appg_mesh_free(disk);

    appg_ends_free(NULL);
    appg_mesh_free(m);
    free(xyz);
    free(idx);
    free(sizes);
    puts("ends: ok");
    return 0;
}
