/* Exports of a path through the ABI: every format into an export handle, each file's text into
   a caller buffer (size query first), the files written into a directory (KRL's stale parts gone),
   and the error paths. argv[1] is a scratch directory. */
#include "check.h"

/* File `index` of `export` as a new NUL-terminated string (size query, then the copy). */
static char *file_text(const appg_export *export, size_t index) {
    size_t need = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "text", appg_export_file_text(export, index, NULL, 0, &need, &err));
    CHECK(need > 1);
    char *text = malloc(need);
    CHECK(text != NULL);
    size_t got = 0;
    OK(appg_export_file_text(export, index, text, need, &got, &err));
    CHECK(got == need && text[need - 1] == '\0' && strlen(text) == need - 1);
    return text;
}

/* The one file of `format` with `settings` (may be NULL). */
static char *export_text(const appg_path *path, uint32_t format, const char *settings) {
    appg_export *export = NULL;
    OK(appg_path_export(path, format, settings, &export, &err));
    size_t n = 0;
    OK(appg_export_n_files(export, &n, &err));
    CHECK(n == 1);
    char *text = file_text(export, 0);
    appg_export_free(export);
    return text;
}

/* The whole content of a file, or NULL. */
static char *read_file(const char *name) {
    FILE *f = fopen(name, "rb");
    if (f == NULL) {
        return NULL;
    }
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)size + 1);
    CHECK(buf != NULL && fread(buf, 1, (size_t)size, f) == (size_t)size);
    buf[size] = '\0';
    fclose(f);
    return buf;
}

/* Progress callback that cancels the run as stage 3 (slicing) starts. */
static void cancel_at_slicing(void *userdata, uint32_t stage, const char *name, double fraction) {
    (void)name;
    if (stage == 3 && fraction == 0.0) {
        OK(appg_cancel_token_cancel((const appg_cancel_token *)userdata, &err));
    }
}

int main(int argc, char **argv) {
    CHECK(argc == 2);
    appg_prototype_options po = appg_prototype_options_default();
    appg_mesh *mesh = NULL;
    OK(appg_prototype_build(APPG_PROTOTYPE_TWO_BRANCH, &po, NULL, &mesh, &err));
    appg_path *path = NULL;
    OK(appg_pipeline_run(mesh, NULL, NULL, &path, &err));

    size_t n_xyz = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, NULL, appg_path_visits_xyz(path, NULL, 0, &n_xyz, &err));
    size_t n_visits = n_xyz / 3;

    char *rapid = export_text(path, APPG_EXPORT_RAPID, NULL);
    CHECK(strstr(rapid, "MODULE") != NULL && strstr(rapid, "MoveL") != NULL);
    char *gcode = export_text(path, APPG_EXPORT_GCODE, NULL);
    CHECK(strstr(gcode, "G21") != NULL && strstr(gcode, "G1 ") != NULL && strstr(gcode, "(2 mm strut") != NULL);
    char *csv = export_text(path, APPG_EXPORT_CSV, NULL);
    size_t lines = 0;
    for (const char *c = csv; *c; c++) {
        lines += *c == '\n';
    }
    CHECK(lines == n_visits + 1); /* a header line, then one line per visit */
    char *obj = export_text(path, APPG_EXPORT_OBJ, NULL);
    CHECK(strstr(obj, "\nv ") != NULL && strstr(obj, "\nl ") != NULL);
    char *ply = export_text(path, APPG_EXPORT_PLY, NULL);
    CHECK(strncmp(ply, "ply\n", 4) == 0);

    appg_export *export = NULL;
    OK(appg_path_export(path, APPG_EXPORT_CSV, NULL, &export, &err));
    char *small = malloc(8);
    CHECK(small != NULL);
    memcpy(small, "intact", 7);
    size_t need = 0;
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "text", appg_export_file_text(export, 0, small, 8, &need, &err));
    CHECK(strcmp(small, "intact") == 0 && need == strlen(csv) + 1);
    EXPECT(APPG_STATUS_BUFFER_TOO_SMALL, "name", appg_export_file_name(export, 0, NULL, 0, &need, &err));
    CHECK(need == strlen("path.csv") + 1);
    appg_export_free(export);
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "format 99 is not an export format", appg_path_export(path, 99, NULL, &export, &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`path`", appg_path_export(NULL, APPG_EXPORT_CSV, NULL, &export, &err));
    export = NULL;

    /* KRL: the files in memory are the files written, and a shorter re-export leaves no stale parts. */
    const char *split = "{\"krl\": {\"max_moves_per_file\": 1000}}";
    OK(appg_path_export(path, APPG_EXPORT_KRL, split, &export, &err));
    size_t n_long = 0;
    OK(appg_export_n_files(export, &n_long, &err));
    CHECK(n_long > 4); /* main + at least two parts, .src and .dat each */
    OK(appg_export_write_dir(export, argv[1], &err));
    char name[4096];
    for (size_t i = 0; i < n_long; i++) {
        char file[256];
        OK(appg_export_file_name(export, i, file, sizeof file, &need, &err));
        snprintf(name, sizeof name, "%s/%s", argv[1], file);
        char *on_disk = read_file(name), *in_memory = file_text(export, i);
        CHECK(on_disk != NULL && strcmp(on_disk, in_memory) == 0);
        free(on_disk);
        free(in_memory);
    }
    EXPECT(APPG_STATUS_IO, NULL, appg_export_write_dir(export, "/nonexistent/appg-dir", &err));
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`dir`", appg_export_write_dir(export, NULL, &err));
    appg_export_free(export);
    OK(appg_path_export(path, APPG_EXPORT_KRL, NULL, &export, &err));
    size_t n_short = 0;
    OK(appg_export_n_files(export, &n_short, &err));
    CHECK(n_short < n_long);
    OK(appg_export_write_dir(export, argv[1], &err));
    appg_export_free(export);
    snprintf(name, sizeof name, "%s/appg_print.src", argv[1]);
    char *main_src = read_file(name);
    CHECK(main_src != NULL && strstr(main_src, "DEF appg_print") != NULL);
    free(main_src);
    for (size_t part = (n_short - 2) / 2 + 1; part <= (n_long - 2) / 2; part++) {
        snprintf(name, sizeof name, "%s/appg_print_%03zu.src", argv[1], part);
        FILE *stale = fopen(name, "rb");
        CHECK(stale == NULL); /* the shorter program removed the longer one's extra parts */
    }

    /* The robot settings: the lab's tool, base, $OUT and names reach the programs. */
    const char *settings = "{\"krl\": {\"name\": \"tube\", \"tool\": 3, \"base\": 2, \"extruder_output\": 17},"
                           " \"rapid\": {\"module\": \"tube_mod\", \"tool\": \"nozzle\", \"wobj\": \"table\"}}";
    OK(appg_path_export(path, APPG_EXPORT_KRL, settings, &export, &err));
    char *tube = file_text(export, 0);
    CHECK(strstr(tube, "DEF tube") != NULL && strstr(tube, "$TOOL = TOOL_DATA[3]") != NULL &&
          strstr(tube, "$BASE = BASE_DATA[2]") != NULL && strstr(tube, "$OUT[17]") != NULL);
    free(tube);
    appg_export_free(export);
    char *configured = export_text(path, APPG_EXPORT_RAPID, settings);
    CHECK(strstr(configured, "MODULE tube_mod") != NULL && strstr(configured, "nozzle \\WObj:=table") != NULL);
    free(configured);
    export = NULL;
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "unknown field `tool_no`",
           appg_path_export(path, APPG_EXPORT_KRL, "{\"krl\": {\"tool_no\": 3}}", &export, &err));
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "KRL tool index must be 1..32, got 40",
           appg_path_export(path, APPG_EXPORT_KRL, "{\"krl\": {\"tool\": 40}}", &export, &err));
    CHECK(export == NULL);

    /* Cancellation: CANCELLED at the next stage, `*out` NULL, nothing leaked (valgrind run). */
    appg_cancel_token *token = NULL;
    OK(appg_cancel_token_new(&token, &err));
    appg_path *cancelled = NULL;
    appg_monitor monitor = {cancel_at_slicing, token, token};
    EXPECT(APPG_STATUS_CANCELLED, "cancelled", appg_pipeline_run(mesh, NULL, &monitor, &cancelled, &err));
    CHECK(cancelled == NULL);
    EXPECT(APPG_STATUS_NULL_ARGUMENT, "`token`", appg_cancel_token_cancel(NULL, &err));
    appg_cancel_token_free(token);
    appg_cancel_token_free(NULL);
    OK(appg_pipeline_run(mesh, "{\"field\": {\"spacing\": {\"interval\": 25}}}", NULL, &cancelled, &err));
    CHECK(cancelled != NULL);
    appg_path_free(cancelled);
    EXPECT(APPG_STATUS_INVALID_ARGUMENT, "unknown field", appg_pipeline_run(mesh, "{\"field\": {\"spacng\": 25}}", NULL, &cancelled, &err));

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
