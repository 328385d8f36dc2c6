/* Versions, status names, the error object and the panic boundary. */
#include "check.h"

static const char *const NAMES[] = {
    "APPG_STATUS_OK",          "APPG_STATUS_NULL_ARGUMENT", "APPG_STATUS_INVALID_ARGUMENT",
    "APPG_STATUS_INVALID_MESH", "APPG_STATUS_IO",           "APPG_STATUS_PARSE",
    "APPG_STATUS_TOPOLOGY",    "APPG_STATUS_SOLVER_FAILED", "APPG_STATUS_CANCELLED",
    "APPG_STATUS_BUFFER_TOO_SMALL", "APPG_STATUS_PANIC",    "APPG_STATUS_EMPTY_RESULT",
};

int main(void) {
    CHECK(strcmp(appg_version(), APPG_EXPECTED_VERSION) == 0);
    CHECK(appg_abi_version() == APPG_ABI_VERSION);

    /* The numbers are the ABI: they must never move. */
    CHECK(APPG_STATUS_OK == 0 && APPG_STATUS_NULL_ARGUMENT == 1 && APPG_STATUS_BUFFER_TOO_SMALL == 9 &&
          APPG_STATUS_PANIC == 10 && APPG_STATUS_EMPTY_RESULT == 11);
    for (int32_t s = 0; s < (int32_t)(sizeof NAMES / sizeof NAMES[0]); s++) {
        CHECK(strcmp(appg_status_str(s), NAMES[s]) == 0);
    }
    CHECK(strcmp(appg_status_str(-1), "APPG_STATUS_UNKNOWN") == 0);
    CHECK(strcmp(appg_status_str(12), "APPG_STATUS_UNKNOWN") == 0);
    CHECK(strcmp(appg_status_str(INT32_MAX), "APPG_STATUS_UNKNOWN") == 0);

    /* NULL is "no error". */
    CHECK(appg_error_status(NULL) == APPG_STATUS_OK);
    CHECK(strcmp(appg_error_message(NULL), "") == 0);
    appg_error_free(NULL);

    /* A panic inside the library comes back as a status; the process goes on. */
    EXPECT(APPG_STATUS_PANIC, "appg_test_panic was called", appg_test_panic(&err));
    CHECK(appg_test_panic(NULL) == APPG_STATUS_PANIC);
    appg_error *stale = (appg_error *)&stale; /* *err is written, never read */
    size_t n = 0;
    CHECK(appg_mesh_n_vertices(NULL, &n, &stale) == APPG_STATUS_NULL_ARGUMENT);
    CHECK(appg_error_status(stale) == APPG_STATUS_NULL_ARGUMENT);
    CHECK(strstr(appg_error_message(stale), "`mesh` is NULL") != NULL);
    appg_error_free(stale);
    for (int i = 0; i < 3; i++) {
        EXPECT(APPG_STATUS_PANIC, "panic", appg_test_panic(&err));
    }
    puts("core: ok");
    return 0;
}
