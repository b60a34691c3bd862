#include "params/param_store.hpp"
#include "params/parameter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

using namespace atl::params;
using Json = nlohmann::ordered_json;

namespace {

ParamDecl decl_of(atoll_param_type type, double min = 0, double max = 0, const char *name = "p") {
    ParamDecl d;
    d.plugin = "sky";
    d.name = name;
    d.type = type;
    d.min = min;
    d.max = max;
    d.label = name;
    return d;
}

ParamDecl exposure() { return decl_of(ATOLL_PARAM_FLOAT, 0, 8, "exposure"); }

ParamDecl tonemap() {
    ParamDecl d = decl_of(ATOLL_PARAM_ENUM, 0, 0, "tonemap");
    d.enum_names = {"linear", "srgb", "aces"};
    return d;
}

// The ParamError message, or a test failure when `f` does not throw one.
template <typename F>
std::string error_of(F &&f) {
    try {
        f();
    } catch (const ParamError &e) {
        return e.what();
    }
    ADD_FAILURE() << "no ParamError";
    return {};
}

std::string json_error(const ParamDecl &d, const Json &j) {
    return error_of([&] { from_json(d, j); });
}
std::string string_error(const ParamDecl &d, std::string_view s) {
    return error_of([&] { from_string(d, s); });
}
std::string decl_error(const atoll_param_desc &desc) {
    return error_of([&] { copy_declaration("sky", &desc); });
}

atoll_param_desc float_desc(const char *name = "exposure") {
    atoll_param_desc d{};
    d.struct_size = sizeof d;
    d.name = name;
    d.type = ATOLL_PARAM_FLOAT;
    d.default_value.f = 1;
    d.min = 0;
    d.max = 8;
    return d;
}

constexpr std::size_t kRequired = offsetof(atoll_param_desc, default_value) + sizeof(atoll_value);
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

} // namespace

TEST(ParameterTest, TypeNames) {
    EXPECT_STREQ(type_name(ATOLL_PARAM_FLOAT), "float");
    EXPECT_STREQ(type_name(ATOLL_PARAM_INT), "int");
    EXPECT_STREQ(type_name(ATOLL_PARAM_BOOL), "bool");
    EXPECT_STREQ(type_name(ATOLL_PARAM_ENUM), "enum");
    EXPECT_STREQ(type_name(ATOLL_PARAM_VEC3), "vec3");
    EXPECT_STREQ(type_name(ATOLL_PARAM_COLOR), "color");
    EXPECT_STREQ(type_name(ATOLL_PARAM_DIRECTION), "direction");
    EXPECT_STREQ(type_name(ATOLL_PARAM_STRING), "string");
    EXPECT_STREQ(type_name(ATOLL_PARAM_TYPE_COUNT), "unknown");
}

TEST(ParameterTest, FloatFromJson) {
    const ParamDecl d = exposure();
    EXPECT_EQ(from_json(d, 1.5).f, 1.5);
    EXPECT_EQ(from_json(d, 2).f, 2.0);
    EXPECT_EQ(from_json(d, 0u).f, 0.0);
    EXPECT_EQ(from_json(d, 8.0).f, 8.0); // bounds are inclusive
    EXPECT_EQ(json_error(d, "1.5"), "sky.exposure: expected a number, got \"1.5\"");
    EXPECT_EQ(json_error(d, true), "sky.exposure: expected a number, got true");
    EXPECT_EQ(json_error(d, nullptr), "sky.exposure: expected a number, got null");
    EXPECT_EQ(json_error(d, Json::array({1})), "sky.exposure: expected a number, got [1]");
}

TEST(ParameterTest, FloatRangeErrors) {
    const ParamDecl d = exposure();
    EXPECT_EQ(json_error(d, 12), "sky.exposure: 12 is outside the range [0, 8]");
    EXPECT_EQ(json_error(d, -0.25), "sky.exposure: -0.25 is outside the range [0, 8]");
    EXPECT_EQ(string_error(d, "8.5"), "sky.exposure: 8.5 is outside the range [0, 8]");
    EXPECT_EQ(error_of([&] { check_range(d, atoll_value{9, 0, {}}); }), "sky.exposure: 9 is outside the range [0, 8]");
    EXPECT_NO_THROW(check_range(d, atoll_value{8, 0, {}}));

    ParamDecl unbounded = d;
    unbounded.flags = ATOLL_PARAM_NO_RANGE;
    EXPECT_EQ(from_json(unbounded, 1e9).f, 1e9);
    const ParamDecl zero_range = decl_of(ATOLL_PARAM_FLOAT); // min == max == 0: no range
    EXPECT_FALSE(zero_range.has_range());
    EXPECT_EQ(from_json(zero_range, -1e9).f, -1e9);
}

TEST(ParameterTest, FloatFromString) {
    const ParamDecl d = exposure();
    EXPECT_EQ(from_string(d, "1.5").f, 1.5);
    EXPECT_EQ(from_string(d, " 3 ").f, 3.0);
    EXPECT_EQ(from_string(d, "+2").f, 2.0);
    EXPECT_EQ(from_string(d, "5e-1").f, 0.5);
    EXPECT_EQ(string_error(d, "abc"), "sky.exposure: \"abc\" is not a number");
    EXPECT_EQ(string_error(d, ""), "sky.exposure: \"\" is not a number");
    EXPECT_EQ(string_error(d, "1.5x"), "sky.exposure: \"1.5x\" is not a number");
    EXPECT_EQ(string_error(d, "1,5"), "sky.exposure: \"1,5\" is not a number");
    EXPECT_EQ(string_error(d, "+-1"), "sky.exposure: \"+-1\" is not a number");
}

TEST(ParameterTest, NonFiniteValuesAreRefused) {
    ParamDecl d = exposure();
    d.flags = ATOLL_PARAM_NO_RANGE; // finiteness holds even without a range
    EXPECT_EQ(json_error(d, kInf), "sky.exposure: inf is not a finite number");
    EXPECT_EQ(json_error(d, kNaN), "sky.exposure: nan is not a finite number");
    EXPECT_EQ(string_error(d, "inf"), "sky.exposure: inf is not a finite number");
    EXPECT_EQ(string_error(d, "-infinity"), "sky.exposure: -inf is not a finite number");
    EXPECT_EQ(string_error(d, "nan"), "sky.exposure: nan is not a finite number");
    EXPECT_EQ(string_error(d, "1e400"), "sky.exposure: \"1e400\" is outside the range of a double");

    const ParamDecl color = decl_of(ATOLL_PARAM_COLOR, 0, 0, "tint");
    EXPECT_EQ(json_error(color, Json::array({0, kInf, 0})), "sky.tint: inf is not a finite 32-bit number");
    EXPECT_EQ(json_error(color, Json::array({0, 0, 1e39})), "sky.tint: 1e+39 is not a finite 32-bit number");
    EXPECT_EQ(string_error(color, "0,nan,0"), "sky.tint: nan is not a finite 32-bit number");
    EXPECT_EQ(error_of([&] {
                  check_range(color, atoll_value{0, 0, {0, 0, std::numeric_limits<float>::infinity()}});
              }),
              "sky.tint: component b = inf is not a finite number");
}

TEST(ParameterTest, IntFromJson) {
    const ParamDecl d = decl_of(ATOLL_PARAM_INT, 1, 64, "samples");
    EXPECT_EQ(from_json(d, 3).i, 3);
    EXPECT_EQ(from_json(d, 64u).i, 64);
    EXPECT_EQ(from_json(d, 3.0).i, 3); // integral floats are integers
    EXPECT_EQ(json_error(d, 2.5), "sky.samples: 2.5 is not an integer");
    EXPECT_EQ(json_error(d, "3"), "sky.samples: expected an integer, got \"3\"");
    EXPECT_EQ(json_error(d, false), "sky.samples: expected an integer, got false");
    EXPECT_EQ(json_error(d, 0), "sky.samples: 0 is outside the range [1, 64]");
    EXPECT_EQ(json_error(d, 65), "sky.samples: 65 is outside the range [1, 64]");
    EXPECT_EQ(json_error(d, 18446744073709551615u),
              "sky.samples: 18446744073709551615 is outside the 64-bit integer range");
    EXPECT_EQ(json_error(d, 1e19), "sky.samples: 1e+19 is outside the 64-bit integer range");
    EXPECT_EQ(json_error(d, kInf), "sky.samples: inf is not an integer");
}

TEST(ParameterTest, IntFromString) {
    const ParamDecl d = decl_of(ATOLL_PARAM_INT, -10, 64, "samples");
    EXPECT_EQ(from_string(d, "3").i, 3);
    EXPECT_EQ(from_string(d, "-2").i, -2);
    EXPECT_EQ(from_string(d, "+4").i, 4);
    EXPECT_EQ(from_string(d, "5.0").i, 5);
    EXPECT_EQ(string_error(d, "2.5"), "sky.samples: \"2.5\" is not an integer");
    EXPECT_EQ(string_error(d, "three"), "sky.samples: \"three\" is not an integer");
    EXPECT_EQ(string_error(d, ""), "sky.samples: \"\" is not an integer");
    EXPECT_EQ(string_error(d, "0x10"), "sky.samples: \"0x10\" is not an integer");
    EXPECT_EQ(string_error(d, "65"), "sky.samples: 65 is outside the range [-10, 64]");
    EXPECT_EQ(string_error(d, "+-4"), "sky.samples: \"+-4\" is not an integer");
    EXPECT_EQ(string_error(d, "99999999999999999999"),
              "sky.samples: \"99999999999999999999\" is outside the range of a 64-bit integer");
}

TEST(ParameterTest, BoolFromJsonAndString) {
    const ParamDecl d = decl_of(ATOLL_PARAM_BOOL, 0, 0, "shadows");
    EXPECT_EQ(from_json(d, true).i, 1);
    EXPECT_EQ(from_json(d, false).i, 0);
    EXPECT_EQ(json_error(d, 1), "sky.shadows: expected true or false, got 1");
    EXPECT_EQ(json_error(d, "true"), "sky.shadows: expected true or false, got \"true\"");
    for (const char *yes : {"true", "on", "1", "TRUE", "On"}) EXPECT_EQ(from_string(d, yes).i, 1) << yes;
    for (const char *no : {"false", "off", "0", " False "}) EXPECT_EQ(from_string(d, no).i, 0) << no;
    EXPECT_EQ(string_error(d, "yes"), "sky.shadows: \"yes\" is not a boolean; use true/false, on/off or 1/0");
    EXPECT_EQ(string_error(d, "2"), "sky.shadows: \"2\" is not a boolean; use true/false, on/off or 1/0");
}

TEST(ParameterTest, EnumByNameAndIndex) {
    const ParamDecl d = tonemap();
    EXPECT_EQ(from_json(d, "linear").i, 0);
    EXPECT_EQ(from_json(d, "aces").i, 2);
    EXPECT_EQ(from_json(d, 1).i, 1);
    EXPECT_EQ(from_string(d, "srgb").i, 1);
    EXPECT_EQ(from_string(d, "2").i, 2);
    EXPECT_EQ(json_error(d, "ACES"), "sky.tonemap: \"ACES\" is not one of: linear, srgb, aces (or an index 0..2)");
    EXPECT_EQ(string_error(d, "filmic"),
              "sky.tonemap: \"filmic\" is not one of: linear, srgb, aces (or an index 0..2)");
    EXPECT_EQ(json_error(d, 3), "sky.tonemap: index 3 is outside 0..2 (linear, srgb, aces)");
    EXPECT_EQ(json_error(d, -1), "sky.tonemap: index -1 is outside 0..2 (linear, srgb, aces)");
    EXPECT_EQ(string_error(d, "7"), "sky.tonemap: index 7 is outside 0..2 (linear, srgb, aces)");
    EXPECT_EQ(json_error(d, true), "sky.tonemap: expected one of linear, srgb, aces (or its index), got true");
    EXPECT_EQ(json_error(d, 1.5), "sky.tonemap: 1.5 is not an integer");
}

TEST(ParameterTest, VectorsFromJson) {
    const ParamDecl d = decl_of(ATOLL_PARAM_VEC3, 0, 0, "offset");
    const atoll_value v = from_json(d, Json::array({0.1, -2, 3u}));
    EXPECT_EQ(v.v[0], 0.1f);
    EXPECT_EQ(v.v[1], -2.0f);
    EXPECT_EQ(v.v[2], 3.0f);
    EXPECT_EQ(json_error(d, Json::array({1, 2})), "sky.offset: expected an array of 3 numbers [x, y, z], got [1,2]");
    EXPECT_EQ(json_error(d, Json::array({1, 2, 3, 4})),
              "sky.offset: expected an array of 3 numbers [x, y, z], got [1,2,3,4]");
    EXPECT_EQ(json_error(d, Json::array({1, "a", 3})),
              "sky.offset: expected an array of 3 numbers [x, y, z], got [1,\"a\",3]");
    EXPECT_EQ(json_error(d, "1,2,3"), "sky.offset: expected an array of 3 numbers [x, y, z], got \"1,2,3\"");
    EXPECT_EQ(json_error(d, Json::object({{"x", 1}})),
              "sky.offset: expected an array of 3 numbers [x, y, z], got {\"x\":1}");

    const ParamDecl color = decl_of(ATOLL_PARAM_COLOR, 0, 1, "top_color");
    EXPECT_EQ(from_json(color, Json::array({0, 0.5, 1})).v[1], 0.5f);
    EXPECT_EQ(json_error(color, Json::array({0.1, 1.5, 0.3})),
              "sky.top_color: component g = 1.5 is outside the range [0, 1]");
    const ParamDecl dir = decl_of(ATOLL_PARAM_DIRECTION, -1, 1, "sun");
    EXPECT_EQ(json_error(dir, Json::array({0, 0, -2})), "sky.sun: component z = -2 is outside the range [-1, 1]");
    EXPECT_EQ(from_json(dir, Json::array({0, 0, 0})).v[2], 0.0f); // a zero direction is allowed
}

TEST(ParameterTest, VectorsFromString) {
    const ParamDecl d = decl_of(ATOLL_PARAM_COLOR, 0, 1, "top_color");
    for (const char *text : {"0.1,0.2,0.3", "[0.1,0.2,0.3]", " [ 0.1 , 0.2 , 0.3 ] ", "0.1, 0.2, 0.3"}) {
        const atoll_value v = from_string(d, text);
        EXPECT_EQ(v.v[0], 0.1f) << text;
        EXPECT_EQ(v.v[1], 0.2f) << text;
        EXPECT_EQ(v.v[2], 0.3f) << text;
    }
    for (const char *bad :
         {"0.1,0.2", "0.1,0.2,0.3,0.4", "a,b,c", "[0.1,0.2,0.3", "0.1,,0.3", "0.1,0.2,", "", "0.1 0.2 0.3"})
        EXPECT_EQ(string_error(d, bad),
                  "sky.top_color: " + Json(bad).dump() + " is not a vector; expected x,y,z such as 0.1,0.2,0.3");
    EXPECT_EQ(string_error(d, "0,0,2"), "sky.top_color: component b = 2 is outside the range [0, 1]");
}

TEST(ParameterTest, ToJsonAndToStringRoundTrip) {
    const ParamDecl f = exposure();
    EXPECT_EQ(to_json(f, from_json(f, 0.1)).dump(), "0.1");
    EXPECT_EQ(to_string(f, atoll_value{0.1, 0, {}}), "0.1");
    EXPECT_EQ(to_string(f, atoll_value{2, 0, {}}), "2");
    EXPECT_EQ(to_string(f, atoll_value{1.0 / 3, 0, {}}), "0.3333333333333333");
    EXPECT_EQ(from_string(f, to_string(f, atoll_value{1.0 / 3, 0, {}})).f, 1.0 / 3);

    const ParamDecl i = decl_of(ATOLL_PARAM_INT, 0, 0, "n");
    EXPECT_EQ(to_json(i, atoll_value{0, -7, {}}).dump(), "-7");
    EXPECT_EQ(to_string(i, atoll_value{0, -7, {}}), "-7");

    const ParamDecl b = decl_of(ATOLL_PARAM_BOOL, 0, 0, "on");
    EXPECT_EQ(to_json(b, atoll_value{0, 1, {}}).dump(), "true");
    EXPECT_EQ(to_string(b, atoll_value{0, 0, {}}), "false");

    const ParamDecl e = tonemap();
    EXPECT_EQ(to_json(e, atoll_value{0, 2, {}}).dump(), "\"aces\"");
    EXPECT_EQ(to_string(e, atoll_value{0, 1, {}}), "srgb");

    const ParamDecl c = decl_of(ATOLL_PARAM_COLOR, 0, 1, "top_color");
    const atoll_value color = from_string(c, "0.1,0.2,0.3");
    EXPECT_EQ(to_json(c, color).dump(), "[0.1,0.2,0.3]"); // floats written as their shortest form
    EXPECT_EQ(to_string(c, color), "0.1,0.2,0.3");
    const atoll_value back = from_json(c, to_json(c, color));
    EXPECT_EQ(std::memcmp(back.v, color.v, sizeof color.v), 0);
}

TEST(ParameterTest, CopyDeclarationFull) {
    const char *const names[] = {"low", "high", nullptr};
    const double sweep[] = {1, 2, 4};
    atoll_param_desc desc{};
    desc.struct_size = sizeof desc;
    desc.name = "quality";
    desc.type = ATOLL_PARAM_ENUM;
    desc.default_value.i = 1;
    desc.step = 1;
    desc.flags = ATOLL_PARAM_QUALITY_KNOB;
    desc.enum_names = names;
    desc.label = "Quality";
    desc.description = "How hard to try.";
    desc.reference_value.i = 1;
    desc.sweep_values = sweep;
    desc.sweep_count = 3;
    const ParamDecl d = copy_declaration("org.example.hello", &desc);
    EXPECT_EQ(d.full_name(), "org.example.hello.quality");
    EXPECT_EQ(d.type, ATOLL_PARAM_ENUM);
    EXPECT_EQ(d.default_value.i, 1);
    EXPECT_EQ(d.step, 1.0);
    EXPECT_EQ(d.flags, uint32_t(ATOLL_PARAM_QUALITY_KNOB));
    EXPECT_EQ(d.enum_names, (std::vector<std::string>{"low", "high"}));
    EXPECT_EQ(d.label, "Quality");
    EXPECT_EQ(d.description, "How hard to try.");
    EXPECT_EQ(d.reference_value.i, 1);
    EXPECT_EQ(d.sweep_values, (std::vector<double>{1, 2, 4}));

    const ParamDecl f = copy_declaration("sky", &(desc = float_desc()));
    EXPECT_EQ(f.label, "exposure"); // label defaults to the name
    EXPECT_EQ(f.min, 0.0);
    EXPECT_EQ(f.max, 8.0);
    EXPECT_TRUE(f.has_range());
    EXPECT_TRUE(f.sweep_values.empty());
}

TEST(ParameterTest, CopyDeclarationRefusesSmallOrNullDescriptors) {
    EXPECT_EQ(error_of([] { copy_declaration("sky", nullptr); }), "sky: parameter descriptor is NULL");
    atoll_param_desc desc = float_desc();
    for (const std::size_t size : {std::size_t(0), std::size_t(4), kRequired - 1}) {
        desc.struct_size = static_cast<uint32_t>(size);
        EXPECT_EQ(decl_error(desc), "sky: atoll_param_desc.struct_size is " + std::to_string(size) +
                                        ", smaller than the " + std::to_string(kRequired) +
                                        " bytes of its required fields (struct_size, name, type, default_value)");
    }
}

TEST(ParameterTest, CopyDeclarationWithOnlyRequiredFields) {
    // Fields past struct_size are garbage here; an old plugin would not have them at all.
    atoll_param_desc desc = float_desc();
    desc.struct_size = kRequired;
    desc.default_value.f = 100;
    desc.min = 5;
    desc.max = 1;
    desc.step = -1;
    desc.flags = ATOLL_PARAM_LOG_SCALE | ATOLL_PARAM_QUALITY_KNOB;
    desc.label = "not this";
    desc.description = "nor this";
    const ParamDecl d = copy_declaration("sky", &desc);
    EXPECT_EQ(d.default_value.f, 100.0);
    EXPECT_EQ(d.min, 0.0);
    EXPECT_EQ(d.max, 0.0);
    EXPECT_FALSE(d.has_range());
    EXPECT_EQ(d.step, 0.0);
    EXPECT_EQ(d.flags, 0u);
    EXPECT_EQ(d.label, "exposure");
    EXPECT_EQ(d.description, "");
    EXPECT_TRUE(d.sweep_values.empty());

    // Cut just after max: the range is honoured, everything later is zero.
    desc.struct_size = offsetof(atoll_param_desc, step);
    desc.min = 0;
    desc.max = 200;
    const ParamDecl partial = copy_declaration("sky", &desc);
    EXPECT_EQ(partial.max, 200.0);
    EXPECT_EQ(partial.step, 0.0);
    EXPECT_EQ(partial.flags, 0u);
}

TEST(ParameterTest, CopyDeclarationFromALargerNewerStruct) {
    struct Newer {
        atoll_param_desc desc;
        double added_later[4];
        const char *also_added;
    } newer;
    std::memset(&newer, 0xAB, sizeof newer); // the extra fields hold anything
    newer.desc = float_desc();
    newer.desc.struct_size = sizeof newer;
    const ParamDecl d = copy_declaration("sky", &newer.desc);
    EXPECT_EQ(d.name, "exposure");
    EXPECT_EQ(d.default_value.f, 1.0);
    EXPECT_EQ(d.max, 8.0);
    EXPECT_TRUE(d.has_range());
}

TEST(ParameterTest, CopyDeclarationRefusesBadNames) {
    const std::string rule = " is invalid; names are 1 to 64 characters of a-z, 0-9 and _, starting with a letter";
    const std::string long_ok(64, 'a'), too_long(65, 'a');
    for (const std::string bad :
         {"", "Exposure", "1abc", "_x", "a-b", "a b", "a.b", "\xc3\xa9t\xc3\xa9", too_long.c_str()}) {
        const atoll_param_desc desc = float_desc(bad.c_str());
        EXPECT_EQ(decl_error(desc), "sky: parameter name " + Json(bad).dump(-1, ' ', true) + rule) << bad;
    }
    for (const std::string good : {"a", "x1", "top_color", "a_1_b", long_ok.c_str()}) {
        const atoll_param_desc desc = float_desc(good.c_str());
        EXPECT_EQ(copy_declaration("sky", &desc).name, good);
    }
    EXPECT_EQ(decl_error(float_desc(nullptr)), "sky: a parameter descriptor has a NULL name");
}

// A renamed enum value keeps loading: scene files go through from_json, --set through
// from_string; what is shown and saved is the new name.
TEST(ParameterTest, EnumAliasesLoadOldNamesAndSaveNewOnes) {
    const char *const names[] = {"cross_products", "central", nullptr};
    const char *const aliases[] = {"seed", "cross_products", nullptr};
    atoll_param_desc desc = float_desc("normal_method");
    desc.type = ATOLL_PARAM_ENUM;
    desc.default_value.i = 1;
    desc.enum_names = names;
    desc.enum_aliases = aliases;
    const ParamDecl d = copy_declaration("terrain", &desc);
    EXPECT_EQ(d.enum_names, (std::vector<std::string>{"cross_products", "central"}));
    EXPECT_EQ(from_json(d, "seed").i, 0);
    EXPECT_EQ(from_string(d, "seed").i, 0);
    EXPECT_EQ(from_json(d, "cross_products").i, 0);
    EXPECT_EQ(to_json(d, from_string(d, "seed")).dump(), "\"cross_products\"");
    EXPECT_EQ(to_string(d, from_json(d, "seed")), "cross_products");
    // Errors list the names, not the aliases.
    EXPECT_EQ(string_error(d, "sed"),
              "terrain.normal_method: \"sed\" is not one of: cross_products, central (or an index 0..1)");

    // A descriptor from before enum_aliases existed: the field is not read.
    desc.struct_size = offsetof(atoll_param_desc, enum_aliases);
    EXPECT_EQ(string_error(copy_declaration("terrain", &desc), "seed"),
              "terrain.normal_method: \"seed\" is not one of: cross_products, central (or an index 0..1)");
    desc.struct_size = sizeof desc;

    const char *const to_nothing[] = {"seed", "forward", nullptr};
    desc.enum_aliases = to_nothing;
    EXPECT_EQ(decl_error(desc), "sky.normal_method: enum_aliases maps \"seed\" to \"forward\", which is not one "
                                "of: cross_products, central");
    const char *const a_name[] = {"central", "cross_products", nullptr};
    desc.enum_aliases = a_name;
    EXPECT_EQ(decl_error(desc),
              "sky.normal_method: enum_aliases names \"central\", which is already a name or an alias");
    const char *const twice[] = {"seed", "central", "seed", "cross_products", nullptr};
    desc.enum_aliases = twice;
    EXPECT_EQ(decl_error(desc), "sky.normal_method: enum_aliases names \"seed\", which is already a name or an alias");
    const char *const odd[] = {"seed", nullptr};
    desc.enum_aliases = odd;
    EXPECT_EQ(decl_error(desc), "sky.normal_method: enum_aliases ends after \"seed\"; it holds {old name, name} pairs");
}

// A renamed parameter answers to its former names wherever a name is looked up (scene files,
// presets and --set all go through Schema::index_of); its declaration keeps the new name.
TEST(ParameterTest, ParameterAliasesFindTheRenamedParameter) {
    const char *const former[] = {"seed_scale", nullptr};
    atoll_param_desc desc = float_desc("blend_scale");
    desc.aliases = former;
    Schema schema("dof");
    const atoll_param_desc sigma = float_desc("sigma");
    schema.add(&sigma);
    schema.add(&desc);
    EXPECT_EQ(schema.index_of("seed_scale"), 1u);
    EXPECT_EQ(schema.index_of("blend_scale"), 1u);
    ASSERT_NE(schema.find("seed_scale"), nullptr);
    EXPECT_EQ(schema.find("seed_scale")->name, "blend_scale");
    EXPECT_EQ(error_of([&] { schema.index_of("seed"); }),
              "'dof' has no parameter 'seed'; its parameters: sigma (float), blend_scale (float)");

    // Another parameter may not take the alias, nor the alias another's name.
    const char *const taken[] = {"sigma", nullptr};
    atoll_param_desc clash = float_desc("radius");
    clash.aliases = taken;
    EXPECT_EQ(error_of([&] { schema.add(&clash); }),
              "parameter 'dof.radius' has the alias 'sigma', which another parameter already answers to");
    const atoll_param_desc former_name = float_desc("seed_scale");
    EXPECT_EQ(error_of([&] { schema.add(&former_name); }), "parameter 'dof.seed_scale' is declared twice");

    const char *const bad[] = {"Seed Scale", nullptr};
    desc.aliases = bad;
    EXPECT_EQ(decl_error(desc), "sky.blend_scale: aliases holds \"Seed Scale\", which is not a valid parameter name "
                                "or is already the name or an alias");
    const char *const own[] = {"blend_scale", nullptr};
    desc.aliases = own;
    EXPECT_EQ(decl_error(desc), "sky.blend_scale: aliases holds \"blend_scale\", which is not a valid parameter "
                                "name or is already the name or an alias");
    // A descriptor from before the field existed: not read.
    desc.aliases = bad;
    desc.struct_size = offsetof(atoll_param_desc, aliases);
    EXPECT_TRUE(copy_declaration("dof", &desc).aliases.empty());
}

TEST(ParameterTest, CopyDeclarationRefusesBadTypesAndEnums) {
    atoll_param_desc desc = float_desc("mode");
    desc.type = static_cast<atoll_param_type>(ATOLL_PARAM_TYPE_COUNT);
    EXPECT_EQ(decl_error(desc), "sky.mode: unknown type 8 (this host knows 0..7)");
    desc.type = static_cast<atoll_param_type>(99);
    EXPECT_EQ(decl_error(desc), "sky.mode: unknown type 99 (this host knows 0..7)");

    desc = float_desc("mode");
    desc.type = ATOLL_PARAM_ENUM;
    desc.min = desc.max = 0;
    desc.default_value.i = 0;
    EXPECT_EQ(decl_error(desc), "sky.mode: an enum parameter needs at least one name in enum_names "
                                "(a NULL-terminated array)");
    const char *const none[] = {nullptr};
    desc.enum_names = none;
    EXPECT_EQ(decl_error(desc), "sky.mode: an enum parameter needs at least one name in enum_names "
                                "(a NULL-terminated array)");
    const char *const two[] = {"a", "b", nullptr};
    desc.enum_names = two;
    desc.default_value.i = 2;
    EXPECT_EQ(decl_error(desc), "sky.mode: the declared default is invalid: index 2 is outside 0..1 (a, b)");
    desc.default_value.i = -1;
    EXPECT_EQ(decl_error(desc), "sky.mode: the declared default is invalid: index -1 is outside 0..1 (a, b)");
    desc.default_value.i = 1;
    EXPECT_EQ(copy_declaration("sky", &desc).enum_names.size(), 2u);
    const char *const twice[] = {"a", "a", nullptr};
    desc.enum_names = twice;
    EXPECT_EQ(decl_error(desc), "sky.mode: enum_names contains \"a\" twice");
    const char *const empty[] = {"a", "", nullptr};
    desc.enum_names = empty;
    EXPECT_EQ(decl_error(desc), "sky.mode: enum_names contains an empty name");

    desc = float_desc("on");
    desc.type = ATOLL_PARAM_BOOL;
    desc.default_value.i = 2;
    EXPECT_EQ(decl_error(desc), "sky.on: the declared default is invalid: 2 is not 0 (false) or 1 (true)");
}

TEST(ParameterTest, CopyDeclarationRefusesBadDefaultsAndRanges) {
    atoll_param_desc desc = float_desc();
    desc.default_value.f = 12;
    EXPECT_EQ(decl_error(desc), "sky.exposure: the declared default is invalid: 12 is outside the range [0, 8]");
    desc.default_value.f = kNaN;
    EXPECT_EQ(decl_error(desc), "sky.exposure: the declared default is invalid: nan is not a finite number");
    desc.flags = ATOLL_PARAM_NO_RANGE;
    desc.default_value.f = 12; // no range: fine
    EXPECT_EQ(copy_declaration("sky", &desc).default_value.f, 12.0);

    desc = float_desc();
    desc.max = kInf;
    EXPECT_EQ(decl_error(desc), "sky.exposure: min and max must be finite, got [0, inf]");
    desc.max = 8;
    desc.min = -kInf;
    EXPECT_EQ(decl_error(desc), "sky.exposure: min and max must be finite, got [-inf, 8]");
    desc.min = 9;
    EXPECT_EQ(decl_error(desc), "sky.exposure: min is greater than max in [9, 8]");
    desc.min = 0;
    desc.step = kNaN;
    EXPECT_EQ(decl_error(desc), "sky.exposure: step must be a finite number >= 0, got nan");

    desc = float_desc();
    desc.flags = ATOLL_PARAM_LOG_SCALE;
    EXPECT_EQ(decl_error(desc), "sky.exposure: ATOLL_PARAM_LOG_SCALE needs min > 0, got min 0");
    desc.min = 0.01;
    EXPECT_EQ(copy_declaration("sky", &desc).flags, uint32_t(ATOLL_PARAM_LOG_SCALE));

    desc = float_desc("tint");
    desc.type = ATOLL_PARAM_COLOR;
    desc.min = 0;
    desc.max = 1;
    desc.default_value.v[0] = 2;
    EXPECT_EQ(decl_error(desc),
              "sky.tint: the declared default is invalid: component r = 2 is outside the range [0, 1]");
}

TEST(ParameterTest, CopyDeclarationQualityKnob) {
    atoll_param_desc desc = float_desc("samples");
    desc.flags = ATOLL_PARAM_QUALITY_KNOB;
    desc.reference_value.f = 8;
    desc.sweep_count = 2;
    EXPECT_EQ(decl_error(desc), "sky.samples: sweep_count is 2 but sweep_values is NULL");
    std::vector<double> sweep = {1, 2};
    desc.sweep_values = sweep.data();
    const ParamDecl d = copy_declaration("sky", &desc);
    sweep[0] = 100; // the host keeps its own copy
    EXPECT_EQ(d.sweep_values, (std::vector<double>{1, 2}));
    EXPECT_EQ(d.reference_value.f, 8.0);
    sweep[1] = kInf;
    EXPECT_EQ(decl_error(desc), "sky.samples: sweep_values contains inf");
    desc.reference_value.f = 9;
    EXPECT_EQ(decl_error(desc), "sky.samples: the declared reference_value is invalid: 9 is outside the range [0, 8]");
}

TEST(ParameterTest, ParseAssignment) {
    Assignment a = parse_assignment("sky.top_color=0.1,0.2,0.3");
    EXPECT_EQ(a.plugin, "sky");
    EXPECT_EQ(a.param, "top_color");
    EXPECT_EQ(a.value, "0.1,0.2,0.3");
    a = parse_assignment("org.example.hello.gain=2");
    EXPECT_EQ(a.plugin, "org.example.hello");
    EXPECT_EQ(a.param, "gain");
    EXPECT_EQ(a.value, "2");
    a = parse_assignment("sky.label=a=b.c"); // only the first '=' splits
    EXPECT_EQ(a.plugin, "sky");
    EXPECT_EQ(a.param, "label");
    EXPECT_EQ(a.value, "a=b.c");

    a = parse_assignment(" lighting.spot_light[beach hut].color = 1,0.5,0");
    EXPECT_EQ(a.plugin, "lighting");
    EXPECT_EQ(a.kind, "spot_light");
    EXPECT_EQ(a.entity, "beach hut");
    EXPECT_EQ(a.param, "color");
    EXPECT_EQ(a.value, "1,0.5,0");
    a = parse_assignment("org.atoll.lighting.point_light[a.b].intensity=2");
    EXPECT_EQ(a.plugin, "org.atoll.lighting");
    EXPECT_EQ(a.kind, "point_light");
    EXPECT_EQ(a.entity, "a.b");
    EXPECT_EQ(a.param, "intensity");
    a = parse_assignment("sky.exposure=2");
    EXPECT_TRUE(a.kind.empty() && a.entity.empty());

    const std::string form = "; expected plugin.param=value or plugin.kind[entity].param=value, e.g. "
                             "sky.exposure=1.5 or lighting.spot_light[beach].color=1,0.5,0";
    auto error = [](const char *text) { return error_of([&] { parse_assignment(text); }); };
    EXPECT_EQ(error("sky.exposure"), "invalid assignment \"sky.exposure\": no '='" + form);
    EXPECT_EQ(error("exposure=2"),
              "invalid assignment \"exposure=2\": no '.' between plugin and parameter name" + form);
    EXPECT_EQ(error(".exposure=2"), "invalid assignment \".exposure=2\": the plugin name is empty" + form);
    EXPECT_EQ(error("sky.=2"), "invalid assignment \"sky.=2\": the parameter name is empty" + form);
    EXPECT_EQ(error("sky.exposure="), "invalid assignment \"sky.exposure=\": the value is empty" + form);
    EXPECT_EQ(error(""), "invalid assignment \"\": no '='" + form);
    EXPECT_EQ(error("=1"), "invalid assignment \"=1\": no '.' between plugin and parameter name" + form);
    EXPECT_EQ(error("lighting.spot_light[beach.color=1"),
              "invalid assignment \"lighting.spot_light[beach.color=1\": '[' without ']'" + form);
    EXPECT_EQ(error("lighting.spot_light[].color=1"),
              "invalid assignment \"lighting.spot_light[].color=1\": the entity name between [ and ] is empty" + form);
    EXPECT_EQ(error("lighting[beach].color=1"),
              "invalid assignment \"lighting[beach].color=1\": no '.' between plugin and entity kind" + form);
    EXPECT_EQ(error("lighting.spot_light[beach]color=1"),
              "invalid assignment \"lighting.spot_light[beach]color=1\": expected .param after ]" + form);
}

TEST(ParameterTest, ParseEntityReference) {
    const auto r = parse_entity_reference("lighting.spot_light[beach]");
    EXPECT_EQ(r.plugin, "lighting");
    EXPECT_EQ(r.kind, "spot_light");
    EXPECT_EQ(r.entity, "beach");
    auto error = [](const char *text) { return error_of([&] { parse_entity_reference(text); }); };
    const std::string form = "; expected plugin.kind[entity], e.g. lighting.spot_light[beach]";
    EXPECT_EQ(error("lighting.spot_light"),
              "invalid entity \"lighting.spot_light\": expected plugin.kind[entity]" + form);
    EXPECT_EQ(error("lighting.spot_light[a].x"), "invalid entity \"lighting.spot_light[a].x\": text after ]" + form);
}

TEST(ParameterTest, StringDeclarationCopiesItsDefaultOnlyWhenTheDescriptorHasIt) {
    atoll_param_desc desc{};
    desc.struct_size = sizeof desc;
    desc.name = "heightmap";
    desc.type = ATOLL_PARAM_STRING;
    desc.default_string = "island";
    EXPECT_EQ(copy_declaration("terrain", &desc).default_string, "island");
    // A descriptor that ends before default_string (a v1-sized one) gets "", whatever follows.
    desc.struct_size = offsetof(atoll_param_desc, default_string);
    EXPECT_EQ(copy_declaration("terrain", &desc).default_string, "");
    desc.struct_size = sizeof desc;
    desc.default_string = nullptr;
    EXPECT_EQ(copy_declaration("terrain", &desc).default_string, "");
    desc.default_string = "bad\tname";
    EXPECT_NE(error_of([&] { copy_declaration("terrain", &desc); }).find("default_string is invalid"),
              std::string::npos);
    desc.default_string = "ok";
    desc.flags = ATOLL_PARAM_QUALITY_KNOB;
    EXPECT_NE(error_of([&] { copy_declaration("terrain", &desc); }).find("cannot be a quality knob"),
              std::string::npos);
}

TEST(ParameterTest, StringValuesAreOneLineOfBoundedText) {
    const ParamDecl d = decl_of(ATOLL_PARAM_STRING, 0, 0, "heightmap");
    EXPECT_EQ(string_from_json(d, Json("maps/hill 2.png")), "maps/hill 2.png");
    EXPECT_EQ(string_from_json(d, Json("")), "");
    EXPECT_EQ(check_string(d, "h\xc3\xb6he.png"), "h\xc3\xb6he.png"); // UTF-8 is text
    const std::string json_error = error_of([&] { string_from_json(d, Json(3)); });
    EXPECT_NE(json_error.find("sky.heightmap: expected a string, got 3"), std::string::npos) << json_error;
    const std::string control = error_of([&] { check_string(d, "a\nb"); });
    EXPECT_NE(control.find("control character (code 10) at byte 1"), std::string::npos) << control;
    EXPECT_FALSE(error_of([&] { check_string(d, std::string("a\0b", 3)); }).empty());
    EXPECT_NO_THROW(check_string(d, std::string(kMaxStringLength, 'x')));
    EXPECT_NE(error_of([&] { check_string(d, std::string(kMaxStringLength + 1, 'x')); }).find("more than the 4096"),
              std::string::npos);
    // The atoll_value conversions never take a string: a host bug, said so.
    EXPECT_NE(error_of([&] { from_json(d, Json("x")); }).find("host bug"), std::string::npos);
    EXPECT_NE(error_of([&] { from_string(d, "x"); }).find("host bug"), std::string::npos);
    EXPECT_NE(error_of([&] { string_from_json(exposure(), Json("x")); }).find("not a string parameter"),
              std::string::npos);
}
