// ABI stability: the frozen ABI 1 header's fields keep their offsets and sizes in today's
// header (structs grow only at their end), its values keep their meaning, and a plugin built
// against it still loads and renders in today's host.
#include "atoll/testhost.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

extern "C" {
#include "layout_fields.h"
extern const abi_entry abi_layout_v1[];
extern const abi_entry abi_layout_current[];
extern const abi_entry abi_added_current[];
extern const abi_struct abi_structs_current[];
}

namespace {

// Entries are "type.member" for fields and a bare name (size 0) for values.
bool is_field_of(const abi_entry *f, const std::string &type) {
    return f->size != 0 && std::string(f->name).rfind(type + ".", 0) == 0;
}

// Today's fields of one struct, v1's then the added ones, as layout_fields.h lists them.
std::vector<const abi_entry *> fields_of(const std::string &type) {
    std::vector<const abi_entry *> out;
    for (const abi_entry *table : {abi_layout_current, abi_added_current})
        for (const abi_entry *f = table; f->name; ++f)
            if (is_field_of(f, type)) out.push_back(f);
    return out;
}

std::string member_of(const abi_entry *f) { return std::strchr(f->name, '.') + 1; }

} // namespace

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

// Structs grow only at their end: each field added since v1 lies after every v1 field of its
// struct and after the added fields listed before it; the listed fields fill the struct up to
// its size (so a field added to plugin.h without a line in layout_fields.h is caught, unless it
// fits in the tail padding the struct had); a new
// struct begins with struct_size; and a suite's version N begins with version N-1's table, as
// the host serves both from one.
TEST(AbiV1Test, AddedFieldsAreAtStructEnds) {
    size_t structs = 0;
    for (const abi_struct *s = abi_structs_current; s->name; ++s, ++structs) {
        const std::string type = s->name;
        size_t end = 0;
        bool has_v1 = false;
        for (const abi_entry *f = abi_layout_current; f->name; ++f)
            if (is_field_of(f, type)) {
                has_v1 = true;
                end = std::max(end, f->offset + f->size);
            }
        bool first = true;
        for (const abi_entry *f = abi_added_current; f->name; ++f) {
            if (!is_field_of(f, type)) continue;
            if (first && !has_v1) {
                EXPECT_EQ(member_of(f), "struct_size") << type << " is new since v1 and must begin with struct_size";
                EXPECT_EQ(f->offset, 0u) << f->name;
            }
            EXPECT_GE(f->offset, end) << f->name << " lies inside the fields before it: new fields go at the end "
                                      << "of " << type << " (and in declaration order in layout_fields.h)";
            end = f->offset + f->size;
            first = false;
        }
        EXPECT_EQ((end + s->align - 1) / s->align * s->align, s->size)
            << type << " is " << s->size << " bytes, but its fields listed in tests/abi/layout_fields.h end at byte "
            << end << ": add the new field to ABI_ADDED_FIELDS, at the end of " << type << "'s group";

        const auto v = type.rfind("_v");
        const int version = v == std::string::npos ? 0 : std::atoi(type.c_str() + v + 2);
        if (version < 2) continue;
        const std::string previous = type.substr(0, v + 2) + std::to_string(version - 1);
        const auto now = fields_of(type), before = fields_of(previous);
        ASSERT_FALSE(before.empty()) << type << ": no fields of " << previous << " in layout_fields.h";
        for (const abi_entry *old : before) {
            const auto it = std::find_if(now.begin(), now.end(),
                                         [&](const abi_entry *f) { return member_of(f) == member_of(old); });
            ASSERT_NE(it, now.end()) << type << " lacks " << old->name << ": a suite version extends the one before it";
            EXPECT_EQ((*it)->offset, old->offset) << (*it)->name << " moved from where " << old->name << " is";
            EXPECT_EQ((*it)->size, old->size) << (*it)->name << " differs in size from " << old->name;
        }
    }
    EXPECT_GE(structs, 25u); // every struct of plugin.h is in ABI_STRUCTS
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
