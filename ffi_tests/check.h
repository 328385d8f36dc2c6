/* Assertions shared by the C harness programs (each ffi_tests/<name>.c is one program). */
#ifndef APPG_CHECK_H
#define APPG_CHECK_H

#include "appg.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK(cond)                                                                                  \
    do {                                                                                             \
        if (!(cond)) {                                                                               \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);                  \
            exit(1);                                                                                 \
        }                                                                                            \
    } while (0)

#define CHECK_NEAR(a, b, tol) CHECK(fabs((double)(a) - (double)(b)) <= (tol))

/* Checks the status of `call` (which must pass `&err`), the error object it returned and, when
   `needle` is not NULL, that the message contains `needle`; frees the error. */
static inline void expect_status(int32_t got, appg_error *err, int32_t want, const char *needle, const char *call,
                                 const char *file, int line) {
    int ok = got == want;
    if (ok && want == APPG_STATUS_OK) {
        ok = err == NULL;
    } else if (ok) {
        ok = err != NULL && appg_error_status(err) == want && strlen(appg_error_message(err)) > 0 &&
             (needle == NULL || strstr(appg_error_message(err), needle) != NULL);
    }
    if (!ok) {
        fprintf(stderr, "%s:%d: %s\n  returned %s (%d), expected %s; message: \"%s\"; expected it to contain \"%s\"\n",
                file, line, call, appg_status_str(got), (int)got, appg_status_str(want), appg_error_message(err),
                needle ? needle : "");
        exit(1);
    }
    appg_error_free(err);
}

#define EXPECT(want, needle, call)                                                                   \
    do {                                                                                             \
        appg_error *err = NULL;                                                                      \
        int32_t status_ = (call);                                                                    \
        expect_status(status_, err, (want), (needle), #call, __FILE__, __LINE__);                    \
    } while (0)

#define OK(call) EXPECT(APPG_STATUS_OK, NULL, call)

/* An open cylinder of nu x nv quads, radius 1 and height 1, axis z, bottom loop at z = 0.
   Arrays are malloc'ed; the caller frees them. */
static inline void cylinder(size_t nu, size_t nv, double **xyz, size_t *n_vertices, uint32_t **indices,
                            size_t *n_indices, uint32_t **sizes, size_t *n_faces) {
    const double tau = 6.283185307179586;
    *n_vertices = nu * (nv + 1);
    *n_faces = nu * nv;
    *n_indices = 4 * *n_faces;
    *xyz = malloc(3 * *n_vertices * sizeof(double));
    *indices = malloc(*n_indices * sizeof(uint32_t));
    *sizes = malloc(*n_faces * sizeof(uint32_t));
    CHECK(*xyz && *indices && *sizes);
    for (size_t j = 0; j <= nv; j++) {
        for (size_t i = 0; i < nu; i++) {
            double *p = *xyz + 3 * (j * nu + i);
            p[0] = cos(tau * (double)i / (double)nu);
            p[1] = sin(tau * (double)i / (double)nu);
            p[2] = (double)j / (double)nv;
        }
    }
    for (size_t j = 0; j < nv; j++) {
        for (size_t i = 0; i < nu; i++) {
            uint32_t *q = *indices + 4 * (j * nu + i);
            q[0] = (uint32_t)(j * nu + i);
            q[1] = (uint32_t)(j * nu + (i + 1) % nu);
            q[2] = (uint32_t)((j + 1) * nu + (i + 1) % nu);
            q[3] = (uint32_t)((j + 1) * nu + i);
            (*sizes)[j * nu + i] = 4;
        }
    }
}

/* Every stage's handle on one mesh, with default options, from the ends to the path. */
typedef struct {
    appg_mesh *mesh;
    appg_ends *ends;
    appg_heat_solver *solver;
    appg_layer_field *field;
    double *values;
    size_t nv, n_curves, n_visits;
    appg_layers *layers, *adjusted;
    appg_graph *graph;
    appg_order *order;
    appg_lattice *lattice;
    appg_path *path;
} chain;

/* Runs every stage on `mesh`, which the chain then owns (`chain_free` frees it). */
static inline chain chain_build(appg_mesh *mesh) {
    chain c = {0};
    c.mesh = mesh;
    OK(appg_mesh_n_vertices(c.mesh, &c.nv, &err));
    OK(appg_ends_select(c.mesh, -1, NULL, 0, NULL, 0, &c.ends, &err));
    appg_heat_options ho = appg_heat_options_default();
    OK(appg_heat_solver_new(c.mesh, &ho, NULL, &c.solver, &err));
    appg_field_options fo = appg_field_options_default();
    OK(appg_heat_solver_layer_field(c.solver, c.ends, &fo, NULL, &c.field, &err));
    c.values = malloc(c.nv * sizeof(double));
    CHECK(c.values);
    size_t len = 0;
    OK(appg_layer_field_values(c.field, c.values, c.nv, &len, &err));
    appg_slice_options so = appg_slice_options_default();
    OK(appg_layers_slice(c.mesh, c.field, &so, NULL, &c.layers, &err));
    OK(appg_layers_n_curves(c.layers, &c.n_curves, &err));
    OK(appg_graph_build(c.mesh, c.values, c.nv, c.layers, &c.graph, &err));
    OK(appg_order_dfs(c.graph, c.layers, &c.order, &err));
    OK(appg_layers_adjust(c.layers, c.graph, c.order, &c.adjusted, &err));
    appg_lattice_options lo = appg_lattice_options_default();
    OK(appg_lattice_build(NULL, c.adjusted, c.graph, c.order, &lo, NULL, &c.lattice, &err));
    appg_path_options pao = appg_path_options_default();
    OK(appg_path_build(c.lattice, c.graph, c.adjusted, &pao, NULL, &c.path, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_visits_xyz(c.path, NULL, 0, &len, &err));
    c.n_visits = len / 3;
    return c;
}

static inline void chain_free(chain *c) {
    appg_path_free(c->path);
    appg_lattice_free(c->lattice);
    appg_layers_free(c->adjusted);
    appg_order_free(c->order);
    appg_graph_free(c->graph);
    appg_layers_free(c->layers);
    free(c->values);
    appg_layer_field_free(c->field);
    appg_heat_solver_free(c->solver);
    appg_ends_free(c->ends);
    appg_mesh_free(c->mesh);
}

#endif
