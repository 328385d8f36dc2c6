/* The README's C example, compiled and run by the harness so that it stays true. */
#include "appg.h"

#include <stdio.h>

int main(void) {
    /* An open square tube: 8 vertices, 4 quads, open at z = 0 and z = 10. */
    const double xyz[] = {0, 0, 0, 10, 0, 0, 10, 10, 0, 0, 10, 0, 0, 0, 10, 10, 0, 10, 10, 10, 10, 0, 10, 10};
    const uint32_t quads[] = {0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7};
    const uint32_t sizes[] = {4, 4, 4, 4};

    appg_mesh *mesh = NULL;
    appg_error *err = NULL;
    if (appg_mesh_new(xyz, 8, quads, 16, sizes, 4, NULL, &mesh, &err) != APPG_STATUS_OK) {
        fprintf(stderr, "appg: %s\n", appg_error_message(err));
        appg_error_free(err);
        return 1;
    }
    uint32_t loops[8], offsets[3];
    size_t n_loops_vertices, n_offsets;
    if (appg_mesh_boundary_loops(mesh, loops, 8, &n_loops_vertices, offsets, 3, &n_offsets, &err) != APPG_STATUS_OK) {
        fprintf(stderr, "appg: %s\n", appg_error_message(err));
        appg_error_free(err);
        appg_mesh_free(mesh);
        return 1;
    }
    printf("%zu boundary loops, the first has %u vertices\n", n_offsets - 1, offsets[1] - offsets[0]);
    appg_mesh_free(mesh);
    return n_offsets == 3 ? 0 : 1;
}
