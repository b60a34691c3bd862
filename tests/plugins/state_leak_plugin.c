/* Test-only plugin: its pass creates scene.color and scene.depth and changes GL state. Which
 * state it leaves changed is chosen at build time, so the host's check of the GL state contract
 * after each pass (and each drawable) can be tested:
 *   LEAK_BLEND     the pass leaves GL_BLEND enabled;
 *   LEAK_DEPTH     the pass leaves GL_DEPTH_TEST enabled;
 *   LEAK_DRAWABLE  its drawable leaves GL_CULL_FACE enabled, inside the pass that draws it;
 *   (none)         the pass and the drawable restore everything they change. */
#include "atoll/plugin.h"

#include <glad/gl.h>

#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v1 *g_registry;
static atoll_get_suite_fn g_get_suite;

static atoll_status draw(void *user, const atoll_draw_context *ctx) {
    (void)user;
    (void)ctx;
    glEnable(GL_CULL_FACE);
#ifndef LEAK_DRAWABLE
    glDisable(GL_CULL_FACE);
#endif
    return ATOLL_OK;
}

static atoll_status execute(void *user, const atoll_pass_context *ctx) {
    (void)user;
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    ctx->services->draw_drawables(ctx, ATOLL_PHASE_COLOR, NULL);
#ifndef LEAK_BLEND
    glDisable(GL_BLEND);
#endif
#ifndef LEAK_DEPTH
    glDisable(GL_DEPTH_TEST);
#endif
    return ATOLL_OK;
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const writes[] = {"scene.color", "scene.depth", NULL};
    atoll_pass_desc pass;
    atoll_drawable_desc drawable;
    g_core = (const atoll_core_suite_v1 *)g_get_suite(ATOLL_SUITE_CORE, 1);
    g_registry = (const atoll_registry_suite_v1 *)g_get_suite(ATOLL_SUITE_REGISTRY, 1);
    if (!g_core || !g_registry || !gladLoadGL((GLADloadfunc)g_core->gl_get_proc_address)) return ATOLL_ERROR;
    memset(&pass, 0, sizeof pass);
    pass.struct_size = sizeof pass;
    pass.name = "leak.draw";
    pass.writes = writes;
    pass.execute = execute;
    memset(&drawable, 0, sizeof drawable);
    drawable.struct_size = sizeof drawable;
    drawable.name = "leak.shape";
    drawable.phases = ATOLL_PHASE_COLOR;
    drawable.draw = draw;
    *user = NULL;
    if (g_registry->add_pass(host, &pass) != ATOLL_OK) return ATOLL_ERROR;
    return g_registry->add_drawable(host, &drawable);
}

static const atoll_plugin_info k_info = {sizeof(atoll_plugin_info),
                                         PLUGIN_ID,
                                         "GL state leak",
                                         1,
                                         0,
                                         0,
                                         NULL,
                                         NULL,
                                         "Changes GL state in its pass and drawable (tests).",
                                         init,
                                         NULL};

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    if (!n) return ATOLL_ERROR_INVALID;
    n->info = &k_info;
    n->abi_version = ATOLL_ABI_VERSION;
    g_get_suite = n->get_suite;
    return ATOLL_OK;
}
