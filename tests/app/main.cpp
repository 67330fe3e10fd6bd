// The GUI tests' main: one QApplication for the whole program, then GoogleTest.
#include <gtest/gtest.h>

#include "AppTestSupport.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new segue::test::QtApplicationEnvironment);
  return RUN_ALL_TESTS();
}
