/* Test-only plugin: creates scene.color (a flat grey-blue) and scene.depth (far plane), so the
 * terrain plugin can be tested alone, without the sky. */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v1 *g_registry;
static atoll_get_suite_fn g_get_suite;

static atoll_status clear(void *user, const atoll_pass_context *ctx) {
    (void)user;
    (void)ctx;
    glClearColor(0.3f, 0.4f, 0.6f, 1.0f);
    glClearDepth(1.0);
    glDepthMask(GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    return ATOLL_OK;
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const writes[] = {"scene.color", "scene.depth", NULL};
    atoll_pass_desc pass;
    g_core = (const atoll_core_suite_v1 *)g_get_suite(ATOLL_SUITE_CORE, 1);
    g_registry = (const atoll_registry_suite_v1 *)g_get_suite(ATOLL_SUITE_REGISTRY, 1);
    if (!g_core || !g_registry || !gladLoadGL((GLADloadfunc)g_core->gl_get_proc_address)) return ATOLL_ERROR;
    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
    pass.name = "clear.fill";
    pass.writes = writes;
    pass.execute = clear;
    *user = NULL;
    return g_registry->add_pass(host, &pass);
}

static const atoll_plugin_info k_info = {sizeof(atoll_plugin_info),
                                         "org.atoll.test.clear",
                                         "Clear",
                                         1,
                                         0,
                                         0,
                                         NULL,
                                         NULL,
                                         "Clears the scene targets (tests).",
                                         init,
                                         NULL};

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    if (!n) return ATOLL_ERROR_INVALID;
    n->info = &k_info;
    n->abi_version = ATOLL_ABI_VERSION;
    g_get_suite = n->get_suite;
    return ATOLL_OK;
}
