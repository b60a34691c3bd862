/* Test-only plugin: a depth-phase drawable that declares no bounds (all zero, no get_bounds),
 * so a shadow volume fitted to the casters must fall back and say which drawable is to blame.
 * It draws nothing: only its missing box matters. */
#include "atoll/plugin.h"

#include <string.h>

static const atoll_registry_suite_v1 *g_registry;
static atoll_get_suite_fn g_get_suite;

static atoll_status draw(void *user, const atoll_draw_context *ctx) {
    (void)user;
    (void)ctx;
    return ATOLL_OK;
}

static atoll_status init(atoll_host *host, void **user) {
    atoll_drawable_desc d;
    g_registry = (const atoll_registry_suite_v1 *)g_get_suite(ATOLL_SUITE_REGISTRY, 1);
    if (!g_registry) return ATOLL_ERROR;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.name = "boundless.caster";
    d.phases = ATOLL_PHASE_DEPTH;
    d.draw = draw;
    *user = NULL;
    return g_registry->add_drawable(host, &d);
}

static const atoll_plugin_info k_info = {sizeof(atoll_plugin_info),
                                         "org.atoll.test.boundless",
                                         "Boundless",
                                         1,
                                         0,
                                         0,
                                         NULL,
                                         NULL,
                                         "A depth drawable without bounds (tests).",
                                         init,
                                         NULL};

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    if (!n) return ATOLL_ERROR_INVALID;
    n->info = &k_info;
    n->abi_version = ATOLL_ABI_VERSION;
    g_get_suite = n->get_suite;
    return ATOLL_OK;
}
