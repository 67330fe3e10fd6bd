// The .npy writer: header layout checked byte by byte, values checked by NumPy itself.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "PythonNumpy.h"
#include "TestPaths.h"
#include "segue/util/NpyWriter.h"

namespace segue {
namespace {

std::string readBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

TEST(NpyWriter, HeaderIsVersionOneAlignedTo64Bytes) {
  const std::string header = npyFloat32Header(3, 4);
  ASSERT_EQ(header.size() % 64, 0U);
  EXPECT_EQ(header.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const auto length = static_cast<std::size_t>(static_cast<unsigned char>(header[8])) +
                      256 * static_cast<std::size_t>(static_cast<unsigned char>(header[9]));
  EXPECT_EQ(length + 10, header.size());
  EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos);
  EXPECT_NE(header.find("'fortran_order': False"), std::string::npos);
  EXPECT_NE(header.find("'shape': (3, 4)"), std::string::npos);
  EXPECT_EQ(header.back(), '\n');
}

TEST(NpyWriter, NumpyReadsBackTheValues) {
  test::ScratchDir scratch("npy");
  const std::filesystem::path file = scratch / "matrix.npy";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> values = {
      0.0F, 1.5F, -2.25F, 1e-30F, 3.4e38F, nan, -std::numeric_limits<float>::infinity(),
      7.0F, 0.1F, 100.0F, -0.0F,  42.0F};
  ASSERT_TRUE(writeNpyFloat32(file, values, 3, 4).isOk());
  const std::string bytes = readBytes(file);
  ASSERT_EQ(bytes.size(), npyFloat32Header(3, 4).size() + 12 * 4);
  for (const auto& entry : std::filesystem::directory_iterator(scratch.path())) {
    EXPECT_EQ(entry.path().filename(), "matrix.npy") << "temporary file left behind";
  }

  const std::string python = test::pythonWithNumpy();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy";
  const std::filesystem::path script = scratch / "check.py";
  std::ofstream(script) << "import sys, numpy as np\n"
                           "a = np.load(sys.argv[1])\n"
                           "assert a.dtype == np.float32 and a.dtype.byteorder in '<=', a.dtype\n"
                           "assert a.shape == (3, 4), a.shape\n"
                           "assert a.flags['C_CONTIGUOUS']\n"
                           "expected = np.array([[0, 1.5, -2.25, 1e-30], [3.4e38, np.nan, -np.inf, "
                           "7], [0.1, 100, -0.0, 42]], dtype=np.float32)\n"
                           "assert np.array_equal(a, expected, equal_nan=True), a\n"
                           "assert a[1, 2] == -np.inf and np.isnan(a[1, 1])\n"
                           "assert a[2, 0] == np.float32(0.1)\n";
  const std::string command = python + " " + script.string() + " " + file.string();
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

TEST(NpyWriter, BadArgumentsAndUnwritablePlacesAreStatuses) {
  test::ScratchDir scratch("npy-bad");
  const std::vector<float> values(6, 1.0F);
  const Status mismatch = writeNpyFloat32(scratch / "a.npy", values, 2, 4);
  EXPECT_EQ(mismatch.code(), StatusCode::InvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(scratch / "a.npy"));
  const std::filesystem::path nowhere = scratch / "no such folder" / "a.npy";
  const Status missingFolder = writeNpyFloat32(nowhere, values, 2, 3);
  EXPECT_EQ(missingFolder.code(), StatusCode::IoError);
  EXPECT_NE(missingFolder.describe().find("no such folder"), std::string::npos)
      << missingFolder.describe();
  // An existing file is replaced whole.
  ASSERT_TRUE(writeNpyFloat32(scratch / "b.npy", values, 2, 3).isOk());
  ASSERT_TRUE(
      writeNpyFloat32(scratch / "b.npy", std::span<const float>(values).first(2), 1, 2).isOk());
  EXPECT_EQ(readBytes(scratch / "b.npy").size(), npyFloat32Header(1, 2).size() + 8);
}

}  // namespace
}  // namespace segue
