/* The files suite (atoll.files v1) from plain C99: the fill pass reads the file its `path`
 * parameter names and clears scene.color to the grey level written in it ("0.25"), so a test
 * sees which file a path resolved to. The state is per instance (behind `user`): hosts in one
 * process share this library's globals. */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <stdlib.h>
#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v1 *g_registry;
static const atoll_params_suite_v2 *g_params;
static const atoll_files_suite_v1 *g_files;

typedef struct Instance {
    atoll_host *host;
    atoll_param_id path;
} Instance;

static atoll_status fill(void *user, const atoll_pass_context *ctx) {
    const Instance *self = (const Instance *)user;
    const char *path = NULL;
    atoll_file file;
    char text[32];
    size_t n;
    atoll_status status;
    (void)ctx;
    if (g_params->get_string(self->host, self->path, &path) != ATOLL_OK || !path) return ATOLL_ERROR;
    memset(&file, 0, sizeof file);
    file.struct_size = sizeof file;
    status = g_files->read(self->host, path, sizeof text - 1, &file);
    if (status != ATOLL_OK) {
        g_core->log(self->host, ATOLL_LOG_ERROR, file.error ? file.error : "the file could not be read");
        g_files->release(self->host, &file);
        return status;
    }
    n = (size_t)file.size;
    memcpy(text, file.data, n);
    text[n] = '\0';
    g_files->release(self->host, &file);
    glClearColor((float)atof(text), 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    return ATOLL_OK;
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const writes[] = {"scene.color", NULL};
    atoll_param_desc path;
    atoll_pass_desc pass;
    Instance *self;
    if (!gladLoadGL((GLADloadfunc)g_core->gl_get_proc_address)) return ATOLL_ERROR;
    self = (Instance *)calloc(1, sizeof *self);
    if (!self) return ATOLL_ERROR;
    self->host = host;
    memset(&path, 0, sizeof path);
    path.struct_size = sizeof path;
    path.name = "path";
    path.type = ATOLL_PARAM_STRING;
    path.default_string = "scene:level.txt";
    path.description = "File holding the grey level the fill pass clears to.";
    if (g_registry->add_parameter(host, &path, &self->path) != ATOLL_OK) {
        free(self); /* shutdown is not called after a failed init */
        return ATOLL_ERROR;
    }
    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
    pass.name = "files.fill";
    pass.writes = writes;
    pass.execute = fill;
    pass.user = self;
    if (g_registry->add_pass(host, &pass) != ATOLL_OK) {
        free(self);
        return ATOLL_ERROR;
    }
    *user = self;
    return ATOLL_OK;
}

static void shutdown(void *user) { free(user); }

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    static atoll_plugin_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.id = "org.atoll.test.files";
    info.name = "Files suite test plugin";
    info.version_major = 1;
    info.init = init;
    info.shutdown = shutdown;
    n->info = &info;
    n->abi_version = ATOLL_ABI_VERSION;
    if (ATOLL_ABI_VERSION < n->host_abi_min || ATOLL_ABI_VERSION > n->host_abi_max) return ATOLL_ERROR_ABI;
    g_core = (const atoll_core_suite_v1 *)n->get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION);
    g_registry = (const atoll_registry_suite_v1 *)n->get_suite(ATOLL_SUITE_REGISTRY, ATOLL_SUITE_REGISTRY_VERSION);
    g_params = (const atoll_params_suite_v2 *)n->get_suite(ATOLL_SUITE_PARAMS, 2u);
    g_files = (const atoll_files_suite_v1 *)n->get_suite(ATOLL_SUITE_FILES, ATOLL_SUITE_FILES_VERSION);
    return g_core && g_registry && g_params && g_files ? ATOLL_OK : ATOLL_ERROR_UNSUPPORTED;
}
