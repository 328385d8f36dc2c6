/* A layer left out through the ABI: random tree 239 of the Rust tests, at the default 20 mm
   layers. Between its four children the surface bulges into a dome whose top the field slices as
   one short loop with nothing above it, too short for any ring of 10 mm struts. The lattice gives
   that curve no node and says so in `appg_lattice_warnings`; the path has no violation. */
#include "check.h"

/* The skeleton of `prototype::random_skeleton(239, 3)`: a trunk splitting four ways at node 1. */
static const double xyz[] = {
    0.0, 0.0, 0.0,
    0.0, 0.0, 207.5570629143042,
    131.60310967982488, -18.03866403700593, 387.3197409462082,
    188.78315546343768, 76.93608661876964, 629.7826017146509,
    92.28650493926312, -78.26101183901844, 628.4791785199535,
    216.43093034387135, -104.08783826296909, 805.5178734418871,
    -42.94072056195705, -31.269236202100195, 821.4057008843887,
    0.05243990470568164, 124.55727284459249, 364.5234923379214,
    -163.45756179077998, -11.795872968614637, 420.36394081453113,
    -185.2787325052379, -160.65523542334824, 611.5170141180579,
    -58.65094733526877, -148.9615079883467, 771.4760818602666,
    -313.7843190924673, -174.31658542214748, 781.9110412222567,
    -59.165104705616685, 98.77140928172206, 655.9994167597096,
    -218.2868980211623, 35.48953848937569, 708.0767734339013,
    -308.82282030837337, -45.209943283184344, 891.2075606468692,
    -182.24037809357958, 139.80032513877302, 843.3374289964704,
    -6.7014282907884, -153.67532944752693, 448.20350807411774,
};
static const double radii[] = {
    58.86620426964509, 53.593588118799765, 34.657498300170886, 22.0, 22.89739520022558, 22.0,
    22.0, 34.67074359309184, 44.089475303525695, 27.297658993967875, 22.0, 22.0,
    34.79194530851326, 33.44616135233601, 24.369053273216707, 25.552333445040194, 38.048364909987406,
};
static const uint32_t parents[] = {UINT32_MAX, 0, 1, 2, 2, 4, 4, 1, 1, 8, 9, 9, 8, 8, 13, 13, 1};
enum { N_NODES = 17 };

int main(void) {
    appg_prototype_options o = appg_prototype_options_default();
    appg_mesh *mesh = NULL;
    OK(appg_prototype_from_skeleton(xyz, radii, parents, N_NODES, &o, NULL, &mesh, &err));
    chain c = chain_build(mesh);
    size_t len = 0;

    /* the warning names the curve left out */
    char text[1024];
    OK(appg_lattice_warnings(c.lattice, text, sizeof text, &len, &err));
    CHECK(strstr(text, "left without nodes") != NULL);
    unsigned dome = 0;
    CHECK(sscanf(text, "curve %u ", &dome) == 1 && dome < c.n_curves);

    /* no node stands on it: its {branch; layer} is no node's */
    uint32_t *curve_paths = malloc(2 * c.n_curves * sizeof(uint32_t));
    CHECK(curve_paths);
    OK(appg_graph_curve_paths(c.graph, curve_paths, 2 * c.n_curves, &len, &err));
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_lattice_node_paths(c.lattice, NULL, 0, &len, &err));
    uint32_t *node_paths = malloc(len * sizeof(uint32_t));
    CHECK(node_paths);
    OK(appg_lattice_node_paths(c.lattice, node_paths, len, &len, &err));
    size_t on_dome = 0;
    for (size_t i = 0; i < len; i += 4)
        on_dome += node_paths[i] == curve_paths[2 * dome] && node_paths[i + 1] == curve_paths[2 * dome + 1];
    CHECK(len > 0 && on_dome == 0);

    /* the path: printable */
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_report_json(c.path, NULL, 0, &len, &err));
    char *report = malloc(len);
    CHECK(report);
    OK(appg_path_report_json(c.path, report, len, &len, &err));
    CHECK(strstr(report, "\"n_violations\":0") != NULL);

    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`lattice`", appg_lattice_warnings(NULL, text, sizeof text, &len, &err));
    free(report);
    free(node_paths);
    free(curve_paths);
    chain_free(&c);
    printf("dome: ok (curve %u left without nodes)\n", dome);
    return 0;
}
