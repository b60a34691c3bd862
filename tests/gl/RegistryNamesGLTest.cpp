// The names the registry checks (plugin.h states each rule): tests/plugins/names_plugin.c gives
// each one wrongly and fails its init when the host accepts it; here each refusal's message.
#include "gl_test_support.hpp"

using atl::host::Engine;
using namespace atl::test;

TEST(RegistryNamesGLTest, EachBadNameIsRefusedWithTheRuleItBreaks) {
    LogCapture log;
    Engine host(isolated_options({test_plugin_dir()}));
    ASSERT_NO_THROW(host.load_plugins({"org.atoll.test.names"})) << log.all();
    const std::string p = "org.atoll.test.names: ";
    const std::string kind_rule = "' must be [a-z][a-z0-9_]*, at most 64 bytes";
    const std::string too_long = "k1234567890123456789012345678901234567890123456789012345678901234";
    for (const std::string &message : {
             p + "add_parameter: test.names: parameter name \"Gain\" is invalid; names are 1 to 64 characters "
                 "of a-z, 0-9 and _, starting with a letter",
             p + "add_parameter: parameter 'test.names.gain' is declared twice",
             p + "add_entity_kind: kind 'lamp' is declared twice",
             p + "add_entity_kind: name '" + kind_rule,
             p + "add_entity_kind: name 'Lamp" + kind_rule,
             p + "add_entity_kind: name '1lamp" + kind_rule,
             p + "add_entity_kind: name '_lamp" + kind_rule,
             p + "add_entity_kind: name 'spot-light" + kind_rule,
             p + "add_entity_kind: name 'spot.light" + kind_rule,
             p + "add_entity_kind: name '" + too_long + kind_rule,
             p + "add_resource: 'names.tex' is already declared by plugin 'org.atoll.test.names'",
             p + "add_resource: name is required",
             p + "add_resource: 'scene.color' belongs to the host; use it without declaring it",
             p + "add_resource: 'scene.depth' belongs to the host; use it without declaring it",
             p + "add_pass: a pass named 'names.pass' already exists (plugin 'org.atoll.test.names'); pass names "
                 "are global, prefix them with the plugin name",
             p + "add_pass: name is required",
             p + "add_drawable: name is required",
             p + "add_panel: title is required",
         })
        EXPECT_TRUE(log.contains(message)) << message << "\n" << log.all();
    // The good names registered: the 64-byte kind name is the longest there is.
    const auto kinds = host.entity_kinds("org.atoll.test.names");
    ASSERT_EQ(kinds.size(), 2u);
    EXPECT_EQ(kinds[1]->name().size(), 64u);
}
