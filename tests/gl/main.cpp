#include "gl_test_support.hpp"

int main(int argc, char **argv) {
    ::testing::InitGoogleTest(&argc, argv);
    ::testing::AddGlobalTestEnvironment(new atl::test::GLEnvironment);
    return RUN_ALL_TESTS();
}
