/* Exports of a path through the ABI: every text format into a caller buffer (size query first),
   KRL into a directory, and the error paths. argv[1] is a scratch directory. */
#include "check.h"

static char *export_text(const appg_path *path, uint32_t format) {
    size_t need = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "text", appg_path_export(path, format, NULL, 0, &need, &err));
    CHECK(need > 1);
    char *text = malloc(need);
    CHECK(text != NULL);
    size_t got = 0;
    OK(appg_path_export(path, format, text, need, &got, &err));
    CHECK(got == need && text[need - 1] == '\0' && strlen(text) == need - 1);
    return text;
}

static int file_contains(const char *name, const char *needle) {
    FILE *f = fopen(name, "rb");
    if (f == NULL) {
        return 0;
    }
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return strstr(buf, needle) != NULL;
}

/* Progress callback that cancels the run as stage 3 (slicing) starts. */
static void cancel_at_slicing(void *userdata, uint32_t stage, const char *name) {
    (void)name;
    if (stage == 3) {
        OK(appg_cancel_token_cancel((const appg_cancel_token *)userdata, &err));
    }
}

int main(int argc, char **argv) {
    CHECK(argc == 2);
    appg_prototype_options po = appg_prototype_options_default();
    appg_mesh *mesh = NULL;
    OK(appg_prototype_two_branch(&po, &mesh, &err));
    appg_path *path = NULL;
    OK(appg_pipeline_run(mesh, NULL, NULL, NULL, &path, &err));

    size_t n_xyz = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_visits_xyz(path, NULL, 0, &n_xyz, &err));
    size_t n_visits = n_xyz / 3;

    char *rapid = export_text(path, APPG_EXPORT_RAPID);
    CHECK(strstr(rapid, "MODULE") != NULL && strstr(rapid, "MoveL") != NULL);
    char *gcode = export_text(path, APPG_EXPORT_GCODE);
    CHECK(strstr(gcode, "G21") != NULL && strstr(gcode, "G1 ") != NULL);
    char *csv = export_text(path, APPG_EXPORT_CSV);
    size_t lines = 0;
    for (const char *c = csv; *c; c++) {
        lines += *c == '\n';
    }
    CHECK(lines == n_visits + 1); /* a header line, then one line per visit */
    char *obj = export_text(path, APPG_EXPORT_OBJ);
    CHECK(strstr(obj, "\nv ") != NULL && strstr(obj, "\nl ") != NULL);
    char *ply = export_text(path, APPG_EXPORT_PLY);
    CHECK(strncmp(ply, "ply\n", 4) == 0);

    char *small = malloc(8);
    CHECK(small != NULL);
    memcpy(small, "intact", 7);
    size_t need = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "text", appg_path_export(path, APPG_EXPORT_CSV, small, 8, &need, &err));
    CHECK(strcmp(small, "intact") == 0 && need == strlen(csv) + 1);
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "export format 99", appg_path_export(path, 99, NULL, 0, &need, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`path`", appg_path_export(NULL, APPG_EXPORT_CSV, NULL, 0, &need, &err));

    OK(appg_path_export_krl(path, argv[1], &err));
    char name[4096];
    snprintf(name, sizeof name, "%s/appg_print.src", argv[1]);
    CHECK(file_contains(name, "DEF appg_print"));
    snprintf(name, sizeof name, "%s/appg_print.dat", argv[1]);
    CHECK(file_contains(name, "DEFDAT appg_print"));
    EXPECT(APPG_STATUS_IO, NULL, appg_path_export_krl(path, "/nonexistent/appg-dir", &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`dir`", appg_path_export_krl(path, NULL, &err));

    /* The robot settings: the lab's tool, base, $OUT and names reach the programs. */
    const char *settings = "{\"krl\": {\"name\": \"tube\", \"tool\": 3, \"base\": 2, \"extruder_output\": 17},"
                           " \"rapid\": {\"module\": \"tube_mod\", \"tool\": \"nozzle\", \"wobj\": \"table\"}}";
    OK(appg_path_export_krl_with_settings(path, settings, argv[1], &err));
    snprintf(name, sizeof name, "%s/tube.src", argv[1]);
    CHECK(file_contains(name, "DEF tube") && file_contains(name, "$TOOL = TOOL_DATA[3]") &&
          file_contains(name, "$BASE = BASE_DATA[2]") && file_contains(name, "$OUT[17]"));
    size_t need_rapid = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "text",
           appg_path_export_with_settings(path, APPG_EXPORT_RAPID, settings, NULL, 0, &need_rapid, &err));
    char *configured = malloc(need_rapid);
    CHECK(configured != NULL);
    OK(appg_path_export_with_settings(path, APPG_EXPORT_RAPID, settings, configured, need_rapid, &need_rapid, &err));
    CHECK(strstr(configured, "MODULE tube_mod") != NULL && strstr(configured, "nozzle \\WObj:=table") != NULL);
    free(configured);
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "text", appg_path_export_with_settings(path, APPG_EXPORT_CSV, NULL, NULL, 0, &need, &err));
    CHECK(need == strlen(csv) + 1); /* NULL settings: the defaults */
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "unknown field `tool_no`",
           appg_path_export_krl_with_settings(path, "{\"krl\": {\"tool_no\": 3}}", argv[1], &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "KRL tool index must be 1..32, got 40",
           appg_path_export_krl_with_settings(path, "{\"krl\": {\"tool\": 40}}", argv[1], &err));

    /* Cancellation: CANCELLED at the next stage, `*out` untouched, nothing leaked (valgrind run). */
    appg_cancel_token *token = NULL;
    OK(appg_cancel_token_new(&token, &err));
    appg_path *cancelled = NULL;
    EXPECT(APPG_STATUS_CANCELLED, "cancelled",
           appg_pipeline_run_cancellable(mesh, NULL, cancel_at_slicing, token, token, &cancelled, &err));
    CHECK(cancelled == NULL);
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`token`", appg_cancel_token_cancel(NULL, &err));
    appg_cancel_token_free(token);
    appg_cancel_token_free(NULL);
    OK(appg_pipeline_run_cancellable(mesh, "{\"layer_interval\": 25}", NULL, NULL, NULL, &cancelled, &err));
    CHECK(cancelled != NULL);
    appg_path_free(cancelled);
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "unknown field", appg_pipeline_run(mesh, "{\"layer_intervl\": 25}", NULL, NULL, &cancelled, &err));

    free(small);
    free(rapid);
    free(gcode);
    free(csv);
    free(obj);
    free(ply);
    appg_path_free(path);
    appg_mesh_free(mesh);
    return 0;
}
