#include "segue/session/Session.h"

#include <gtest/gtest.h>

#include <fstream>

#include "RandomCapture.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

TEST(ParameterSet, TypedAccessWithFallbacks) {
  ParameterSet parameters;
  parameters.set("fit.threshold_m", 0.1);
  parameters.set("similarity.window", std::int64_t{5});
  parameters.set("graph.enabled", true);
  parameters.set("name", std::string("gymnastics"));
  parameters.set("graph.features", std::vector<std::string>{"Head", "HandLeft"});
  EXPECT_DOUBLE_EQ(parameters.getDouble("fit.threshold_m", 9.0), 0.1);
  EXPECT_DOUBLE_EQ(parameters.getDouble("similarity.window", 9.0), 5.0);  // int64 reads as double
  EXPECT_EQ(parameters.getInt("similarity.window", 9), 5);
  EXPECT_EQ(parameters.getInt("fit.threshold_m", 9), 9);  // a double is not silently truncated
  EXPECT_TRUE(parameters.getBool("graph.enabled", false));
  EXPECT_FALSE(parameters.getBool("name", false));
  EXPECT_EQ(parameters.getString("name", ""), "gymnastics");
  EXPECT_EQ(parameters.getStrings("graph.features", {}),
            (std::vector<std::string>{"Head", "HandLeft"}));
  EXPECT_EQ(parameters.getStrings("missing", {"x"}), std::vector<std::string>{"x"});
  EXPECT_TRUE(parameters.contains("name"));
  EXPECT_EQ(parameters.find("missing"), nullptr);
}

TEST(Session, AddCaptureRefusesDuplicateNames) {
  Session session("s");
  auto capture = std::make_shared<Capture>("walk", 30.0);
  EXPECT_TRUE(session.addCapture(capture, "captures/walk").isOk());
  EXPECT_EQ(session.addCapture(std::make_shared<Capture>("walk", 30.0), "elsewhere/walk").code(),
            StatusCode::InvalidArgument);
  EXPECT_EQ(session.addCapture(nullptr, "x").code(), StatusCode::InvalidArgument);
  ASSERT_EQ(session.captures().size(), 1U);
  EXPECT_EQ(session.findCapture("walk")->capture, capture);
  EXPECT_EQ(session.findCapture("run"), nullptr);
}

TEST(OpenCapture, DispatchesOnWhatThePathNames) {
  test::ScratchDir scratch("open-capture");
  test::RandomCaptureSpec spec;
  spec.frames = 2;
  const Capture original = test::makeRandomCapture(spec);
  ASSERT_TRUE(writeNativeCapture(original, scratch / "native").isOk());
  auto folder = openCapture(scratch / "native");
  ASSERT_TRUE(folder.isOk()) << folder.status().describe();
  test::expectSameCapture(original, *folder);
  EXPECT_TRUE(openCapture(scratch / "native" / "capture.json").isOk());

  EXPECT_EQ(openCapture(scratch / "absent").status().code(), StatusCode::NotFound);
  std::filesystem::create_directories(scratch / "empty");
  EXPECT_EQ(openCapture(scratch / "empty").status().code(), StatusCode::Unsupported);
  std::ofstream(scratch / "notes.txt") << "hello";
  const Status text = openCapture(scratch / "notes.txt").status();
  EXPECT_EQ(text.code(), StatusCode::Unsupported);
  EXPECT_EQ(text.where().file, (scratch / "notes.txt").string());
}

TEST(OpenCapture, AsksTheImporterHookForOtherFormats) {
  test::ScratchDir scratch("open-hook");
  std::ofstream(scratch / "take.fake") << "x";
  CaptureOpenerHook saved = captureOpenerHook();
  captureOpenerHook() = [](const std::filesystem::path& path,
                           std::size_t) -> std::optional<Result<Capture>> {
    if (path.extension() != ".fake") return std::nullopt;
    return Result<Capture>(Capture("from hook", 25.0));
  };
  auto opened = openCapture(scratch / "take.fake");
  auto other = openCapture(scratch / "take.other");
  captureOpenerHook() = saved;
  ASSERT_TRUE(opened.isOk());
  EXPECT_EQ(opened->name(), "from hook");
  EXPECT_EQ(other.status().code(), StatusCode::NotFound);
}

TEST(FindSessionFile, NamesTheFileOrTheFolderSessionFile) {
  test::ScratchDir scratch("find-session");
  std::filesystem::create_directories(scratch / "a");
  std::ofstream(scratch / "a" / "session.segue.json") << "{}";
  std::ofstream(scratch / "a" / "session.json") << "{}";
  std::ofstream(scratch / "a" / "recipe.json") << "{}";
  EXPECT_EQ(findSessionFile(scratch / "a"), scratch / "a" / "session.segue.json");
  std::filesystem::remove(scratch / "a" / "session.segue.json");
  EXPECT_EQ(findSessionFile(scratch / "a"), scratch / "a" / "session.json");
  std::filesystem::create_directories(scratch / "b");
  std::ofstream(scratch / "b" / "gymnastics.segue.json") << "{}";
  std::ofstream(scratch / "b" / "recipe.json") << "{}";
  EXPECT_EQ(findSessionFile(scratch / "b"), scratch / "b" / "gymnastics.segue.json");
  std::ofstream(scratch / "b" / "greetings.segue.json") << "{}";
  EXPECT_EQ(findSessionFile(scratch / "b"), std::nullopt);  // ambiguous
  EXPECT_EQ(findSessionFile(scratch / "b" / "recipe.json"), scratch / "b" / "recipe.json");
  std::filesystem::create_directories(scratch / "c");
  std::ofstream(scratch / "c" / "capture.json") << "{}";
  EXPECT_EQ(findSessionFile(scratch / "c"), std::nullopt);
  EXPECT_EQ(findSessionFile(scratch / "c" / "capture.json"), std::nullopt);
  EXPECT_EQ(findSessionFile(scratch / "nowhere"), std::nullopt);
}

}  // namespace
}  // namespace segue
