/* Every name the registry checks, given wrongly, from plain C99: init fails (naming the call)
 * when the host accepts one it should refuse, so a test that loads this plugin and reads the
 * host's log sees each refusal and its message. The good names register, so the duplicates of
 * them are refused as duplicates. */
#include "atoll/plugin.h"

#include <string.h>

static const atoll_core_suite_v1 *g_core;
static const atoll_registry_suite_v2 *g_registry;

static atoll_status never(void *user, const atoll_pass_context *ctx) {
    (void)user;
    (void)ctx;
    return ATOLL_ERROR;
}

static atoll_status draw(void *user, const atoll_draw_context *ctx) {
    (void)user;
    (void)ctx;
    return ATOLL_OK;
}

static void panel(void *user, const atoll_widgets *widgets) {
    (void)user;
    (void)widgets;
}

/* 0 when `status` is what the attempt `what` should have given; else logs which. */
static int expect(atoll_host *host, atoll_status status, atoll_status wanted, const char *what) {
    if (status == wanted) return 0;
    g_core->log(host, ATOLL_LOG_ERROR, what);
    return 1;
}

static int kind(atoll_host *host, const char *name, atoll_status wanted) {
    atoll_entity_kind_desc d;
    atoll_entity_kind id = 0;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.name = name;
    return expect(host, g_registry->add_entity_kind(host, &d, &id), wanted, "names: an entity kind name was misjudged");
}

static int parameter(atoll_host *host, const char *name, atoll_status wanted) {
    atoll_param_desc d;
    atoll_param_id id = 0;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.name = name;
    d.type = ATOLL_PARAM_FLOAT;
    return expect(host, g_registry->add_parameter(host, &d, &id), wanted, "names: a parameter name was misjudged");
}

static int resource(atoll_host *host, const char *name, atoll_status wanted) {
    atoll_resource_desc d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.name = name;
    d.format = ATOLL_FORMAT_RGBA8;
    return expect(host, g_registry->add_resource(host, &d), wanted, "names: a resource name was misjudged");
}

static int pass(atoll_host *host, const char *name, atoll_status wanted) {
    static const char *const writes[] = {"names.tex", NULL};
    atoll_pass_desc d;
    memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    d.name = name;
    d.writes = writes;
    d.execute = never;
    return expect(host, g_registry->add_pass(host, &d), wanted, "names: a pass name was misjudged");
}

static atoll_status init(atoll_host *host, void **user) {
    static const char long_kind[] = "k123456789012345678901234567890123456789012345678901234567890123"; /* 64 */
    static const char too_long[] = "k1234567890123456789012345678901234567890123456789012345678901234"; /* 65 */
    atoll_drawable_desc drawable;
    atoll_panel_desc p;
    int wrong = 0;
    *user = NULL;
    wrong += parameter(host, "gain", ATOLL_OK);
    wrong += parameter(host, "Gain", ATOLL_ERROR_INVALID);
    wrong += parameter(host, "gain", ATOLL_ERROR_INVALID);

    wrong += kind(host, "lamp", ATOLL_OK);
    wrong += kind(host, long_kind, ATOLL_OK);
    wrong += kind(host, "lamp", ATOLL_ERROR_INVALID);
    wrong += kind(host, NULL, ATOLL_ERROR_INVALID);
    wrong += kind(host, "", ATOLL_ERROR_INVALID);
    wrong += kind(host, "Lamp", ATOLL_ERROR_INVALID);
    wrong += kind(host, "1lamp", ATOLL_ERROR_INVALID);
    wrong += kind(host, "_lamp", ATOLL_ERROR_INVALID);
    wrong += kind(host, "spot-light", ATOLL_ERROR_INVALID);
    wrong += kind(host, "spot.light", ATOLL_ERROR_INVALID);
    wrong += kind(host, too_long, ATOLL_ERROR_INVALID);

    wrong += resource(host, "names.tex", ATOLL_OK);
    wrong += resource(host, "names.tex", ATOLL_ERROR_INVALID);
    wrong += resource(host, NULL, ATOLL_ERROR_INVALID);
    wrong += resource(host, "", ATOLL_ERROR_INVALID);
    wrong += resource(host, "scene.color", ATOLL_ERROR_INVALID);
    wrong += resource(host, "scene.depth", ATOLL_ERROR_INVALID);

    wrong += pass(host, "names.pass", ATOLL_OK);
    wrong += pass(host, "names.pass", ATOLL_ERROR_INVALID);
    wrong += pass(host, NULL, ATOLL_ERROR_INVALID);
    wrong += pass(host, "", ATOLL_ERROR_INVALID);

    memset(&drawable, 0, sizeof drawable);
    drawable.struct_size = sizeof drawable;
    drawable.name = "";
    drawable.phases = ATOLL_PHASE_COLOR;
    drawable.draw = draw;
    wrong += expect(host, g_registry->add_drawable(host, &drawable), ATOLL_ERROR_INVALID,
                    "names: a drawable without a name was accepted");
    memset(&p, 0, sizeof p);
    p.struct_size = sizeof p;
    p.title = "";
    p.draw = panel;
    wrong += expect(host, g_registry->add_panel(host, &p), ATOLL_ERROR_INVALID,
                    "names: a panel without a title was accepted");
    return wrong ? ATOLL_ERROR : ATOLL_OK;
}

static void shutdown(void *user) { (void)user; }

ATOLL_EXPORT atoll_status atoll_plugin_negotiate(atoll_negotiation *n) {
    static atoll_plugin_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.id = "org.atoll.test.names";
    info.name = "Registry names test plugin";
    info.version_major = 1;
    info.init = init;
    info.shutdown = shutdown;
    n->info = &info;
    n->abi_version = ATOLL_ABI_VERSION;
    if (ATOLL_ABI_VERSION < n->host_abi_min || ATOLL_ABI_VERSION > n->host_abi_max) return ATOLL_ERROR_ABI;
    g_core = (const atoll_core_suite_v1 *)n->get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION);
    g_registry = (const atoll_registry_suite_v2 *)n->get_suite(ATOLL_SUITE_REGISTRY, 2u);
    return g_core && g_registry ? ATOLL_OK : ATOLL_ERROR_UNSUPPORTED;
}
