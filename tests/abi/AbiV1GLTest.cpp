// ABI stability: the frozen ABI 1 header's fields keep their offsets and sizes in today's
// header (structs grow only at their end), its values keep their meaning, and a plugin built
// against it still loads and renders in today's host.
#include "atoll/testhost.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

extern "C" {
#include "layout_fields.h"
extern const abi_entry abi_layout_v1[];
extern const abi_entry abi_layout_current[];
}

TEST(AbiV1Test, FieldsAndValuesUnchanged) {
    size_t checked = 0;
    for (const abi_entry *old = abi_layout_v1; old->name; ++old, ++checked) {
        const abi_entry *now = abi_layout_current;
        while (now->name && std::strcmp(now->name, old->name) != 0) ++now;
        ASSERT_NE(now->name, nullptr) << old->name << " is gone from sdk/include/atoll/plugin.h";
        if (old->size == 0) {
            EXPECT_EQ(now->offset, old->offset)
                << old->name << " changed value: a v1 plugin compiled in " << old->offset
                << "; old values never change meaning (add a new one instead)";
        } else {
            EXPECT_EQ(now->offset, old->offset)
                << old->name << " moved: fields are only ever added at the end of a struct";
            EXPECT_EQ(now->size, old->size) << old->name << " changed size: a new ABI version is needed";
        }
    }
    EXPECT_GT(checked, 150u);
}

TEST(AbiV1GLTest, V1PluginLoadsAndRenders) {
    atl::testhost::Options o;
    o.width = o.height = 8;
    atl::testhost::TestHost host(ATOLL_ABI_V1_PLUGIN, o);
    EXPECT_EQ(host.id(), "org.atoll.test.abi_v1");
    EXPECT_EQ(host.parameters(), (std::vector<std::string>{"color", "gain"}));
    host.set("gain=2");
    host.set("color=0.1,0.2,0.3");
    host.render();
    const auto image = host.read();
    ASSERT_EQ(image.width, 8u);
    EXPECT_NEAR(image.at(3, 3)[0], 0.2f, 1e-3);
    EXPECT_NEAR(image.at(3, 3)[1], 0.4f, 1e-3);
    EXPECT_NEAR(image.at(3, 3)[2], 0.6f, 1e-3);
    EXPECT_THROW(host.set("gain=5"), std::runtime_error); // v1 ranges still enforced
    EXPECT_EQ(host.panels(), (std::vector<std::string>{"ABI v1"}));
    EXPECT_EQ(host.draw_panel(0), (std::vector<std::string>{"text A v1 panel", "slider_float gain 1"}));
}
