/* Test-only plugin: its pass creates scene.color and scene.depth, then makes a deliberate GL
 * error (a texture target that does not exist), so the host's check of GL errors after each
 * pass can be tested. */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v1 *g_registry;
static atoll_get_suite_fn g_get_suite;

static atoll_status bind_bad_target(void *user, const atoll_pass_context *ctx) {
    (void)user;
    (void)ctx;
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindTexture(0x1234, 0); /* GL_INVALID_ENUM */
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
    pass.name = "glerror.bind";
    pass.writes = writes;
    pass.execute = bind_bad_target;
    *user = NULL;
    return g_registry->add_pass(host, &pass);
}

static const atoll_plugin_info k_info = {sizeof(atoll_plugin_info),
                                         "org.atoll.test.glerror",
                                         "GL error",
                                         1,
                                         0,
                                         0,
                                         NULL,
                                         NULL,
                                         "Raises a GL error in its pass (tests).",
                                         init,
                                         NULL};

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    if (!n) return ATOLL_ERROR_INVALID;
    n->info = &k_info;
    n->abi_version = ATOLL_ABI_VERSION;
    g_get_suite = n->get_suite;
    return ATOLL_OK;
}
