/* One source, many deliberately broken (or unusual) plugins, like Corrade's OldBread and
 * RottenTomato: each build defines exactly one VARIANT_* and PLUGIN_ID. */
#include "atoll/plugin.h"

#include <signal.h>
#include <stddef.h>
#include <string.h>

static const atoll_core_suite_v1 *g_core;

static atoll_status init(atoll_host *host, void **user) {
    (void)user;
#ifdef VARIANT_INIT_FAIL
    g_core->log(host, ATOLL_LOG_ERROR, "the frobnicator is missing; install it and retry");
    return ATOLL_ERROR;
#else
    (void)host;
    return ATOLL_OK;
#endif
}

static void shutdown(void *user) { (void)user; }

/* A plugin built against a future header whose info struct has grown. */
typedef struct grown_info {
    atoll_plugin_info base;
    uint64_t future_field[4];
} grown_info;

#ifdef VARIANT_NO_ENTRY
#define ENTRY_NAME atoll_plugin_negotiate_misspelt
#else
#define ENTRY_NAME atoll_plugin_negotiate
#endif

ATOLL_EXPORT atoll_status ENTRY_NAME(atoll_negotiation *n) {
#if defined(VARIANT_DEPENDS_MISSING)
    static const char *const depends[] = {"org.atoll.test.nonexistent", NULL};
#elif defined(VARIANT_CYCLE_A)
    static const char *const depends[] = {"org.atoll.test.cycle_b", NULL};
#elif defined(VARIANT_CYCLE_B)
    static const char *const depends[] = {"org.atoll.test.cycle_a", NULL};
#elif defined(VARIANT_DEPENDS_OK)
    static const char *const depends[] = {"org.atoll.test.cplugin", NULL};
#elif defined(VARIANT_DEPENDS_ESCAPE)
    /* A depends entry that is a path: the host must refuse it before looking for a file. */
    static const char *const depends[] = {"org.atoll.test.cplugin", "../untrusted/evil", NULL};
#else
    static const char *const *depends = NULL;
#endif
    static grown_info grown;
    atoll_plugin_info *info = &grown.base;
    uint32_t abi = ATOLL_ABI_VERSION;

#ifdef VARIANT_CRASH
    raise(SIGSEGV);
#endif
    memset(&grown, 0, sizeof grown);
    info->struct_size = sizeof(atoll_plugin_info);
    info->id = PLUGIN_ID;
    info->name = "variant test plugin";
    info->version_major = 0;
    info->version_minor = 1;
    info->depends = depends;
    info->init = init;
    info->shutdown = shutdown;
#if defined(VARIANT_ABI_OLD)
    abi = ATOLL_ABI_VERSION_MIN - 1;
#elif defined(VARIANT_ABI_NEW)
    abi = ATOLL_ABI_VERSION + 1;
#elif defined(VARIANT_INFO_TOO_SMALL)
    info->struct_size = offsetof(atoll_plugin_info, init);
#elif defined(VARIANT_INFO_NO_OPTIONAL)
    info->struct_size = offsetof(atoll_plugin_info, shutdown); /* an older header: no shutdown */
#elif defined(VARIANT_INFO_LARGER)
    info->struct_size = sizeof grown;
    grown.future_field[0] = 0xdeadbeef;
#elif defined(VARIANT_NULL_INIT)
    info->init = NULL;
#endif
    n->info = info;
    n->abi_version = abi;
    if (abi < n->host_abi_min || abi > n->host_abi_max) return ATOLL_ERROR_ABI;
    g_core = (const atoll_core_suite_v1 *)n->get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION);
    return ATOLL_OK;
}
