// Session files: exact round trip, relative paths, every bad file, and atomic saves.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "FileSizeLimit.h"
#include "RandomCapture.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"
#include "segue/session/Session.h"

namespace segue {
namespace {

std::string readText(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  std::stringstream text;
  text << stream.rdbuf();
  return text.str();
}

void writeText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

std::vector<std::string> entries(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

class SessionFile : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"stretching_arms", "swinging_arms"}) {
      test::RandomCaptureSpec spec;
      spec.name = name;
      spec.frames = 3;
      spec.width = 5;
      spec.height = 4;
      spec.seed = std::hash<std::string>{}(name);
      ASSERT_TRUE(
          writeNativeCapture(test::makeRandomCapture(spec), scratch_ / "captures" / name).isOk());
    }
  }

  // The schema's example, as other tools write it.
  std::string exampleText(const std::string& captures) const {
    return R"({ "format": "segue-session", "version": 1, "name": "gymnastics",
  "captures": [ )" +
           captures + R"( ],
  "parameters": { "fit.threshold_m": 0.1, "similarity.window": 5, "graph.features": ["Head","HandLeft"] },
  "results": { "sim": {"kind": "similarity", "file": "results/x.npy", "parameters": {"similarity.window": 5}} } }
)";
  }
  std::string twoCaptures() const {
    return R"({"name": "stretching_arms", "path": "captures/stretching_arms"},
               {"name": "swinging_arms", "path": "captures/swinging_arms"})";
  }

  Session loadedSession() const {
    Session session("gymnastics");
    for (const char* name : {"stretching_arms", "swinging_arms"}) {
      auto capture = readNativeCapture(scratch_ / "captures" / name);
      EXPECT_TRUE(capture.isOk());
      EXPECT_TRUE(session
                      .addCapture(std::make_shared<Capture>(std::move(capture).value()),
                                  scratch_ / "captures" / name)
                      .isOk());
    }
    session.parameters().set("fit.threshold_m", 0.1);
    session.parameters().set("blend.ratio", 1.0);
    session.parameters().set("similarity.window", std::int64_t{5});
    session.parameters().set("big", std::int64_t{-9007199254740993});
    session.parameters().set("graph.local_minima", false);
    session.parameters().set("graph.features", std::vector<std::string>{"Head", "HandLeft"});
    session.parameters().set("graph.none", std::vector<std::string>{});
    session.parameters().set("label", std::string("trial \"3\""));
    ParameterSet resultParameters;
    resultParameters.set("similarity.window", std::int64_t{5});
    session.results()["stretching_arms.similarity"] = {"similarity", scratch_ / "results" / "s.npy",
                                                       resultParameters};
    return session;
  }

  test::ScratchDir scratch_{"session-file"};
};

TEST_F(SessionFile, RoundTripKeepsEveryValueAndType) {
  Session session = loadedSession();
  const auto file = scratch_ / "session.json";
  ASSERT_TRUE(writeSession(session, file).isOk());
  EXPECT_EQ(session.filePath(), file);
  // Paths are stored relative to the session file, doubles keep a fraction.
  const std::string text = readText(file);
  EXPECT_NE(text.find("\"path\": \"captures/stretching_arms\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"file\": \"results/s.npy\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"blend.ratio\": 1.0"), std::string::npos) << text;
  EXPECT_EQ(session.captures()[0].path, "captures/stretching_arms");

  auto back = readSession(file);
  ASSERT_TRUE(back.isOk()) << back.status().describe();
  EXPECT_EQ(back->name(), "gymnastics");
  EXPECT_EQ(back->filePath(), file);
  EXPECT_EQ(back->parameters(), session.parameters());
  EXPECT_TRUE(std::holds_alternative<double>(*back->parameters().find("blend.ratio")));
  EXPECT_EQ(back->parameters().getInt("big", 0), -9007199254740993);
  EXPECT_EQ(back->results(), session.results());
  ASSERT_EQ(back->captures().size(), 2U);
  EXPECT_EQ(back->captures()[1].name, "swinging_arms");
  EXPECT_EQ(back->resolve(back->captures()[1].path), scratch_ / "captures" / "swinging_arms");
  test::expectSameCapture(*session.captures()[1].capture, *back->captures()[1].capture);
  EXPECT_EQ(back->resolve(back->results().begin()->second.file), scratch_ / "results" / "s.npy");

  Session again = std::move(back).value();
  ASSERT_TRUE(writeSession(again, scratch_ / "again.json").isOk());
  EXPECT_EQ(readText(scratch_ / "again.json"), text);
}

TEST_F(SessionFile, ReadsTheDocumentedSchema) {
  writeText(scratch_ / "gymnastics.json", exampleText(twoCaptures()));
  auto session = readSession(scratch_ / "gymnastics.json");
  ASSERT_TRUE(session.isOk()) << session.status().describe();
  EXPECT_EQ(session->captures()[0].capture->frameCount(), 3);
  EXPECT_EQ(session->captures()[0].capture->name(), "stretching_arms");
  EXPECT_DOUBLE_EQ(session->parameters().getDouble("fit.threshold_m", 0.0), 0.1);
  EXPECT_TRUE(
      std::holds_alternative<std::int64_t>(*session->parameters().find("similarity.window")));
  EXPECT_EQ(session->parameters().getStrings("graph.features", {}),
            (std::vector<std::string>{"Head", "HandLeft"}));
  const SessionResult& result = session->results().at("sim");
  EXPECT_EQ(result.kind, "similarity");
  EXPECT_EQ(result.file, "results/x.npy");
  EXPECT_EQ(result.parameters.getInt("similarity.window", 0), 5);
}

TEST_F(SessionFile, SavingElsewhereRebasesRelativePaths) {
  writeText(scratch_ / "gymnastics.json", exampleText(twoCaptures()));
  auto session = readSession(scratch_ / "gymnastics.json");
  ASSERT_TRUE(session.isOk());
  std::filesystem::create_directories(scratch_ / "copies" / "deep");
  const auto copy = scratch_ / "copies" / "deep" / "copy.json";
  ASSERT_TRUE(writeSession(*session, copy).isOk());
  EXPECT_NE(readText(copy).find("\"path\": \"../../captures/stretching_arms\""), std::string::npos);
  EXPECT_NE(readText(copy).find("\"file\": \"../../results/x.npy\""), std::string::npos);
  auto reopened = readSession(copy);
  ASSERT_TRUE(reopened.isOk()) << reopened.status().describe();
  EXPECT_EQ(reopened->captures().size(), 2U);
}

TEST_F(SessionFile, MissingCaptureNamesTheSessionAndTheCapture) {
  writeText(
      scratch_ / "s.json",
      exampleText(twoCaptures() + R"(, {"name": "deep_breathing", "path": "captures/gone"})"));
  const Status status = readSession(scratch_ / "s.json").status();
  EXPECT_EQ(status.code(), StatusCode::NotFound);
  EXPECT_EQ(status.where().file, (scratch_ / "s.json").string());
  EXPECT_EQ(status.where().field, "captures[2]");
  EXPECT_NE(status.message().find("capture 'deep_breathing' (captures/gone)"), std::string::npos)
      << status.describe();
}

TEST_F(SessionFile, BadCaptureNamesTheSessionTheCaptureAndTheFile) {
  writeText(scratch_ / "captures" / "swinging_arms" / "sensor.csv", "frame,timestamp\n");
  writeText(scratch_ / "s.json", exampleText(twoCaptures()));
  const Status status = readSession(scratch_ / "s.json").status();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().file, (scratch_ / "s.json").string());
  EXPECT_NE(status.message().find("capture 'swinging_arms'"), std::string::npos);
  EXPECT_NE(status.message().find("sensor.csv"), std::string::npos) << status.describe();
}

TEST_F(SessionFile, DuplicateCaptureNames) {
  writeText(scratch_ / "s.json", exampleText(R"({"name": "a", "path": "captures/stretching_arms"},
                           {"name": "a", "path": "captures/swinging_arms"})"));
  const Status status = readSession(scratch_ / "s.json").status();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().field, "captures[1].name");
  EXPECT_NE(status.message().find("'a' appears twice"), std::string::npos);
}

TEST_F(SessionFile, UnknownVersionAndFormat) {
  std::string text = exampleText(twoCaptures());
  writeText(scratch_ / "s.json",
            std::string(text).replace(text.find("\"version\": 1"), 12, "\"version\": 7"));
  Status status = readSession(scratch_ / "s.json").status();
  EXPECT_EQ(status.code(), StatusCode::Unsupported);
  EXPECT_NE(status.message().find("version 7"), std::string::npos);
  writeText(scratch_ / "s.json",
            std::string(text).replace(text.find("segue-session"), 13, "segue-capture"));
  EXPECT_EQ(readSession(scratch_ / "s.json").status().code(), StatusCode::Unsupported);
}

TEST_F(SessionFile, MalformedJsonNamesTheLine) {
  writeText(scratch_ / "s.json", "{\n  \"format\": \"segue-session\",\n  \"version\": 1,,\n}\n");
  const Status status = readSession(scratch_ / "s.json").status();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().line, 3);
  EXPECT_EQ(readSession(scratch_ / "none.json").status().code(), StatusCode::NotFound);
}

TEST_F(SessionFile, BadParameterValues) {
  for (const char* value : {"null", "[\"a\", 1]", "{\"x\": 1}", "18446744073709551615"}) {
    std::string text = exampleText(twoCaptures());
    text.replace(text.find("0.1"), 3, value);
    writeText(scratch_ / "s.json", text);
    const Status status = readSession(scratch_ / "s.json").status();
    EXPECT_EQ(status.code(), StatusCode::Malformed) << value;
    EXPECT_EQ(status.where().field, "parameters.fit.threshold_m") << value;
  }
}

TEST_F(SessionFile, MissingMembers) {
  writeText(scratch_ / "s.json", R"({"format": "segue-session", "version": 1, "name": "x"})");
  EXPECT_EQ(readSession(scratch_ / "s.json").status().where().field, "captures");
  writeText(
      scratch_ / "s.json",
      R"({"format": "segue-session", "version": 1, "name": "x", "captures": [{"name": "a"}]})");
  EXPECT_EQ(readSession(scratch_ / "s.json").status().where().field, "captures[0].path");
}

TEST_F(SessionFile, CancelledReadReturnsNothing) {
  writeText(scratch_ / "s.json", exampleText(twoCaptures()));
  CancellationToken token;
  token.cancel();
  EXPECT_EQ(readSession(scratch_ / "s.json", ProgressReporter({}, token)).status().code(),
            StatusCode::Cancelled);
}

TEST_F(SessionFile, NonFiniteParameterIsRefusedAndNothingIsWritten) {
  Session session = loadedSession();
  session.parameters().set("bad", std::numeric_limits<double>::infinity());
  const Status status = writeSession(session, scratch_ / "s.json");
  EXPECT_EQ(status.code(), StatusCode::InvalidArgument);
  EXPECT_EQ(status.where().field, "parameters.bad");
  EXPECT_FALSE(std::filesystem::exists(scratch_ / "s.json"));
}

using test::FileSizeLimit;

// A disk that fills up mid-save (here: a file size limit, which holds even for root).
TEST_F(SessionFile, PreviousSaveSurvivesAFailedWrite) {
  Session session = loadedSession();
  const auto file = scratch_ / "session.json";
  ASSERT_TRUE(writeSession(session, file).isOk());
  const std::string previous = readText(file);
  ASSERT_LT(previous.size(), 4096U);

  session.parameters().set("notes", std::string(64 * 1024, 'n'));
  session.setName("renamed");
  Status status;
  {
    FileSizeLimit limit(4096);
    status = writeSession(session, file);
  }

  EXPECT_EQ(status.code(), StatusCode::IoError);
  EXPECT_NE(status.describe().find("File too large"), std::string::npos) << status.describe();
  EXPECT_EQ(readText(file), previous);
  EXPECT_EQ(entries(scratch_.path()), (std::vector<std::string>{"captures", "session.json"}));
  auto reopened = readSession(file);
  ASSERT_TRUE(reopened.isOk());
  EXPECT_EQ(reopened->name(), "gymnastics");
}

TEST_F(SessionFile, FailedRenameLeavesNoTemporaryFileAndTheSessionUnchanged) {
  Session session = loadedSession();
  std::filesystem::create_directories(scratch_ / "occupied.json" / "inside");
  const Status status = writeSession(session, scratch_ / "occupied.json");
  EXPECT_EQ(status.code(), StatusCode::IoError);
  EXPECT_EQ(entries(scratch_.path()), (std::vector<std::string>{"captures", "occupied.json"}));
  EXPECT_TRUE(session.filePath().empty());
  EXPECT_EQ(session.captures()[0].path, scratch_ / "captures" / "stretching_arms");

  const Status noFolder = writeSession(session, scratch_ / "missing" / "s.json");
  EXPECT_EQ(noFolder.code(), StatusCode::IoError);
  EXPECT_NE(noFolder.message().find("cannot create a temporary file"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(scratch_ / "missing"));
}

}  // namespace
}  // namespace segue
