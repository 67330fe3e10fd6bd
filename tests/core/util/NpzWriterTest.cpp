// The .npz writer: every dtype read back by NumPy itself; bad arrays and bad places refused.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "FileSizeLimit.h"
#include "PythonNumpy.h"
#include "TestPaths.h"
#include "segue/util/NpzWriter.h"

namespace segue {
namespace {

using Json = nlohmann::json;

Json loadWithNumpy(const std::filesystem::path& file, const std::filesystem::path& scratch) {
  const std::string python = test::pythonWithNumpy();
  EXPECT_FALSE(python.empty()) << "no python3 with numpy (scripts/install-deps.sh installs it)";
  if (python.empty()) return {};
  const test::PythonRun run =
      test::runPython(python, test::kNpzToJson, "'" + file.string() + "'", scratch);
  EXPECT_EQ(run.exitCode, 0) << run.err;
  if (run.exitCode != 0) return {};
  return Json::parse(run.out);
}

TEST(NpzWriter, NumpyLoadsEveryArrayWithItsTypeShapeAndValues) {
  test::ScratchDir scratch("npz");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> matrix = {0.0F, 1.5F, -2.25F, nan, 3.4e38F, -0.5F};
  const std::vector<double> times = {0.0, 1.0 / 30.0, 2.0 / 30.0, 0.1};
  const std::vector<std::int32_t> parents = {-1, 0, 1};
  const std::vector<std::int64_t> big = {0, 1LL << 40, -7, 123456789012LL};
  const std::vector<std::uint8_t> states = {0, 1, 2, 2};
  NpzWriter archive;
  archive.addFloat32("matrix", matrix, {2, 3});
  archive.addFloat64("timestamps", times, {4});
  archive.addInt32("parents", parents, {3});
  archive.addInt64("nodes", big, {2, 2});
  archive.addUint8("states", states, {2, 2});
  archive.addScalar("fps", 29.97);
  archive.addStrings("joint_names", {"HipCenter", "Spine", "Head"});
  archive.addString("capture", "P1_1_10_p06");
  archive.addFloat32("empty", {}, {0, 3});
  const auto file = scratch / "arrays.npz";
  ASSERT_TRUE(archive.write(file).isOk());
  for (const auto& entry : std::filesystem::directory_iterator(scratch.path()))
    EXPECT_EQ(entry.path().filename(), "arrays.npz") << "temporary file left behind";

  const Json loaded = loadWithNumpy(file, scratch.path());
  ASSERT_TRUE(loaded.is_object());
  EXPECT_EQ(loaded.size(), 9U);
  EXPECT_EQ(loaded["matrix"]["dtype"], "float32");
  EXPECT_EQ(loaded["matrix"]["shape"], Json::array({2, 3}));
  EXPECT_EQ(loaded["matrix"]["values"][2].get<double>(), -2.25);
  EXPECT_TRUE(loaded["matrix"]["values"][3].is_null());  // NaN stays NaN
  EXPECT_FLOAT_EQ(loaded["matrix"]["values"][4].get<float>(), 3.4e38F);
  EXPECT_EQ(loaded["timestamps"]["dtype"], "float64");
  EXPECT_EQ(loaded["timestamps"]["values"][1].get<double>(), 1.0 / 30.0);
  EXPECT_EQ(loaded["parents"]["dtype"], "int32");
  EXPECT_EQ(loaded["parents"]["values"], Json::array({-1, 0, 1}));
  EXPECT_EQ(loaded["nodes"]["dtype"], "int64");
  EXPECT_EQ(loaded["nodes"]["values"][1].get<std::int64_t>(), 1LL << 40);
  EXPECT_EQ(loaded["states"]["dtype"], "uint8");
  EXPECT_EQ(loaded["states"]["values"], Json::array({0, 1, 2, 2}));
  EXPECT_EQ(loaded["fps"]["shape"], Json::array());
  EXPECT_EQ(loaded["fps"]["values"][0].get<double>(), 29.97);
  EXPECT_EQ(loaded["joint_names"]["dtype"], "<U9");
  EXPECT_EQ(loaded["joint_names"]["values"], Json::array({"HipCenter", "Spine", "Head"}));
  EXPECT_EQ(loaded["capture"]["shape"], Json::array());
  EXPECT_EQ(loaded["capture"]["values"][0], "P1_1_10_p06");
  EXPECT_EQ(loaded["empty"]["shape"], Json::array({0, 3}));
}

TEST(NpzWriter, AShapeThatDoesNotFitItsValuesOrANameGivenTwiceIsRefusedByName) {
  test::ScratchDir scratch("npz-bad");
  const std::vector<float> six(6, 1.0F);
  NpzWriter wrongShape;
  wrongShape.addFloat32("distances", six, {2, 4});
  const Status shape = wrongShape.write(scratch / "a.npz");
  EXPECT_EQ(shape.code(), StatusCode::InvalidArgument);
  EXPECT_NE(shape.describe().find("'distances'"), std::string::npos) << shape.describe();
  EXPECT_NE(shape.describe().find("needs 8 values, got 6"), std::string::npos) << shape.describe();
  EXPECT_FALSE(std::filesystem::exists(scratch / "a.npz"));

  NpzWriter twice;
  twice.addFloat32("x", six, {6});
  twice.addScalar("x", 1.0);
  const Status duplicate = twice.write(scratch / "b.npz");
  EXPECT_NE(duplicate.describe().find("'x' is given twice"), std::string::npos)
      << duplicate.describe();
  EXPECT_FALSE(std::filesystem::exists(scratch / "b.npz"));
}

TEST(NpzWriter, AnUnwritablePlaceNamesTheFileAndKeepsTheOldArchive) {
  test::ScratchDir scratch("npz-place");
  NpzWriter archive;
  archive.addScalar("fps", 30.0);
  const auto nowhere = scratch / "no such folder" / "a.npz";
  const Status missing = archive.write(nowhere);
  EXPECT_EQ(missing.code(), StatusCode::IoError);
  EXPECT_NE(missing.describe().find("no such folder"), std::string::npos) << missing.describe();

  // On a full disk the old archive stays as it was and nothing else is left beside it.
  const auto old = scratch / "a.npz";
  ASSERT_TRUE(archive.write(old).isOk());
  const std::string before = test::readText(old);
  NpzWriter bigger;
  const std::vector<double> values(100000, 2.0);
  bigger.addFloat64("values", values, {100000});
  Status full = Status::ok();
  {
    const test::FileSizeLimit limit(64 * 1024);
    full = bigger.write(old);
  }
  EXPECT_EQ(full.code(), StatusCode::IoError);
  EXPECT_NE(full.describe().find("a.npz"), std::string::npos) << full.describe();
  EXPECT_EQ(test::readText(old), before);
  for (const auto& entry : std::filesystem::directory_iterator(scratch.path()))
    EXPECT_EQ(entry.path().filename(), "a.npz") << "temporary file left behind";
}

}  // namespace
}  // namespace segue
