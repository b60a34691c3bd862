/* STRING parameters through the raw C suite (atoll.params v2), in plain C99: the fill pass
 * clears scene.color to the grey level its `level` text names ("dark", "light", anything else
 * mid grey), and a `level` of "once" is replaced with "dark" by set_string during the frame, so
 * the host sees both calls. */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v1 *g_registry;
static const atoll_params_suite_v2 *g_params;
static atoll_host *g_host;
static atoll_param_id g_level;

static atoll_status fill(void *user, const atoll_pass_context *ctx) {
    const char *level = NULL;
    float grey = 0.5f;
    (void)user;
    (void)ctx;
    if (g_params->get_string(g_host, g_level, &level) != ATOLL_OK || !level) return ATOLL_ERROR;
    if (strcmp(level, "once") == 0) {
        if (g_params->set_string(g_host, g_level, "dark") != ATOLL_OK) return ATOLL_ERROR;
        level = "dark"; /* the old pointer is not used after set_string */
    }
    if (strcmp(level, "dark") == 0) grey = 0.0f;
    if (strcmp(level, "light") == 0) grey = 1.0f;
    glClearColor(grey, grey, grey, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    return ATOLL_OK;
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const writes[] = {"scene.color", NULL};
    atoll_param_desc level;
    atoll_pass_desc pass;
    if (!gladLoadGL((GLADloadfunc)g_core->gl_get_proc_address)) return ATOLL_ERROR;
    g_host = host;
    memset(&level, 0, sizeof level);
    level.struct_size = sizeof level;
    level.name = "level";
    level.type = ATOLL_PARAM_STRING;
    level.default_string = "light";
    level.description = "dark, light, or anything else for mid grey; once: dark, set by the plugin.";
    if (g_registry->add_parameter(host, &level, &g_level) != ATOLL_OK) return ATOLL_ERROR;
    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
    pass.name = "strings.fill";
    pass.writes = writes;
    pass.execute = fill;
    if (g_registry->add_pass(host, &pass) != ATOLL_OK) return ATOLL_ERROR;
    *user = NULL;
    return ATOLL_OK;
}

static void shutdown(void *user) { (void)user; }

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    static atoll_plugin_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.id = "org.atoll.test.strings";
    info.name = "String parameter test plugin";
    info.version_major = 1;
    info.init = init;
    info.shutdown = shutdown;
    n->info = &info;
    n->abi_version = ATOLL_ABI_VERSION;
    if (ATOLL_ABI_VERSION < n->host_abi_min || ATOLL_ABI_VERSION > n->host_abi_max) return ATOLL_ERROR_ABI;
    g_core = (const atoll_core_suite_v1 *)n->get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION);
    g_registry = (const atoll_registry_suite_v1 *)n->get_suite(ATOLL_SUITE_REGISTRY, ATOLL_SUITE_REGISTRY_VERSION);
    g_params = (const atoll_params_suite_v2 *)n->get_suite(ATOLL_SUITE_PARAMS, 2u);
    return g_core && g_registry && g_params ? ATOLL_OK : ATOLL_ERROR_UNSUPPORTED;
}
