// Figures are drawn without OpenGL: every test of this program runs with no X display, as on a
// server or a CI runner without Xvfb.
#include <gtest/gtest.h>

#include <cstdlib>

namespace {

class WithoutDisplay : public ::testing::Environment {
 public:
  void SetUp() override { ::unsetenv("DISPLAY"); }
};

[[maybe_unused]] ::testing::Environment* const kWithoutDisplay =
    ::testing::AddGlobalTestEnvironment(new WithoutDisplay);

}  // namespace
