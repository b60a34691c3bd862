/* PASS_COUNT passes that do nothing, chained on scene.color: the host's per-pass cost alone.
 * Built twice: as a test module (always loaded), and by atoll_add_plugin for the benchmarks,
 * where ATOLL_STATIC_PLUGINS=ON links it into the host under ATOLL_PLUGIN_ENTRY_NAME, so one
 * benchmark compares loaded and linked plugins. */
#include "atoll/plugin.h"

#include <stdio.h>
#include <string.h>

static const atoll_registry_suite_v1 *g_registry;

static atoll_status nothing(void *user, const atoll_pass_context *ctx) {
    (void)user;
    (void)ctx;
    return ATOLL_OK;
}

static atoll_status init(atoll_host *host, void **user) {
    static const char *const color[] = {"scene.color", NULL};
    static char names[PASS_COUNT][32];
    int k;
    for (k = 0; k < PASS_COUNT; ++k) {
        atoll_pass_desc pass;
        memset(&pass, 0, sizeof pass);
        pass.struct_size = sizeof pass;
        snprintf(names[k], sizeof names[k], "empty.%d", k);
        pass.name = names[k];
        pass.reads = k == 0 ? NULL : color; /* the first creates scene.color, the rest modify it */
        pass.writes = color;
        pass.order = k;
        pass.execute = nothing;
        if (g_registry->add_pass(host, &pass) != ATOLL_OK) return ATOLL_ERROR;
    }
    *user = NULL;
    return ATOLL_OK;
}

#ifndef ATOLL_PLUGIN_ENTRY_NAME
#define ATOLL_PLUGIN_ENTRY_NAME atoll_plugin_negotiate
#endif
atoll_status ATOLL_PLUGIN_ENTRY_NAME(atoll_negotiation *n);
ATOLL_EXPORT atoll_status ATOLL_PLUGIN_ENTRY_NAME(atoll_negotiation *n) {
    static atoll_plugin_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    info.id = PLUGIN_ID;
    info.name = "empty passes";
    info.init = init;
    n->info = &info;
    n->abi_version = ATOLL_ABI_VERSION;
    if (ATOLL_ABI_VERSION < n->host_abi_min || ATOLL_ABI_VERSION > n->host_abi_max) return ATOLL_ERROR_ABI;
    g_registry = (const atoll_registry_suite_v1 *)n->get_suite(ATOLL_SUITE_REGISTRY, ATOLL_SUITE_REGISTRY_VERSION);
    return ATOLL_OK;
}
