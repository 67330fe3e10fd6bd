// Recipes: parsing with located errors, generation with a stamp that makes reruns free, and
// captures that read back as what was synthesised.

#include <gtest/gtest.h>

#include <fstream>

#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"
#include "segue/synth/SynthRecipe.h"

namespace segue {
namespace {

namespace fs = std::filesystem;

const char* kTinyRecipe = R"({
  "format": "segue-synth-recipe", "version": 1,
  "defaults": {"duration": 1.0, "width": 80, "height": 60, "severity": 1.5},
  "captures": [
    {"name": "wave", "motion": "greeting", "seed": 3},
    {"motion": "hurray", "seed": 4, "duration": 0.5, "noise": false}
  ]
})";

SynthRecipe tiny(const std::string& text = kTinyRecipe) {
  auto recipe = parseSynthRecipe(text, "tiny.json");
  EXPECT_TRUE(recipe.isOk()) << recipe.status().describe();
  return std::move(recipe).value();
}

TEST(SynthRecipe, ParsesEntriesOverDefaults) {
  const SynthRecipe recipe = tiny();
  ASSERT_EQ(recipe.captures.size(), 2U);
  const SynthSpec& wave = recipe.captures[0];
  EXPECT_EQ(wave.captureName(), "wave");
  EXPECT_EQ(wave.motion, "greeting");
  EXPECT_EQ(wave.seed, 3U);
  EXPECT_DOUBLE_EQ(wave.durationSeconds, 1.0);
  EXPECT_DOUBLE_EQ(wave.sensorErrors.severity, 1.5);
  EXPECT_EQ(wave.camera.intrinsics.width, 80);
  EXPECT_DOUBLE_EQ(wave.camera.intrinsics.fx, 525.0 / 8.0);
  EXPECT_DOUBLE_EQ(wave.camera.intrinsics.cy, 29.5);
  const SynthSpec& hurray = recipe.captures[1];
  EXPECT_EQ(hurray.captureName(), "hurray");  // named after its motion
  EXPECT_DOUBLE_EQ(hurray.durationSeconds, 0.5);
  EXPECT_FALSE(hurray.depthNoise.enabled);
}

TEST(SynthRecipe, ErrorsNameTheFileLineAndKey) {
  auto broken =
      parseSynthRecipe("{\n  \"format\": \"segue-synth-recipe\",\n  \"version\": 1,,\n}", "r.json");
  ASSERT_FALSE(broken.isOk());
  EXPECT_EQ(broken.status().code(), StatusCode::Malformed);
  EXPECT_EQ(broken.status().where().file, "r.json");
  EXPECT_EQ(broken.status().where().line, 3);

  auto future = parseSynthRecipe(
      R"({"format": "segue-synth-recipe", "version": 7, "captures": []})", "r.json");
  EXPECT_EQ(future.status().code(), StatusCode::Unsupported);

  auto typo = parseSynthRecipe(
      R"({"format": "segue-synth-recipe", "version": 1, "captures": [{"motion": "ready", "sede": 1}]})",
      "r.json");
  ASSERT_FALSE(typo.isOk());
  EXPECT_EQ(typo.status().where().field, "captures[0].sede");

  auto motion = parseSynthRecipe(
      R"({"format": "segue-synth-recipe", "version": 1, "captures": [{"motion": "ready"}, {"motion": "jog"}]})",
      "r.json");
  ASSERT_FALSE(motion.isOk());
  EXPECT_EQ(motion.status().where().field, "captures[1].motion");

  auto twice = parseSynthRecipe(
      R"({"format": "segue-synth-recipe", "version": 1, "captures": [{"motion": "ready"}, {"motion": "ready"}]})",
      "r.json");
  ASSERT_FALSE(twice.isOk());
  EXPECT_NE(twice.status().message().find("twice"), std::string::npos);

  auto badName = parseSynthRecipe(
      R"({"format": "segue-synth-recipe", "version": 1, "captures": [{"motion": "ready", "name": "../x"}]})",
      "r.json");
  EXPECT_FALSE(badName.isOk());
  auto wrongType = parseSynthRecipe(
      R"({"format": "segue-synth-recipe", "version": 1, "captures": [{"motion": "ready", "duration": "long"}]})",
      "r.json");
  EXPECT_FALSE(wrongType.isOk());
  EXPECT_EQ(readSynthRecipe("/nonexistent/recipe.json").status().code(), StatusCode::NotFound);
}

TEST(SynthRecipe, OccludersParseAndBadOnesNameTheirEntryAndKey) {
  const SynthRecipe recipe = tiny(R"({
    "format": "segue-synth-recipe", "version": 1,
    "defaults": {"duration": 1.0, "width": 80, "height": 60,
                 "occluders": [{"shape": "box", "distance": 2.1, "height": 0.6, "width": 1.2}]},
    "captures": [
      {"name": "table", "motion": "ready"},
      {"name": "pillar", "motion": "ready", "occluders": [
        {"shape": "cylinder", "distance": 2.2, "lateral": -0.2, "radius": 0.1, "height": 2.4},
        {"shape": "box", "distance": 1.5, "bottom": 0.45, "height": 0.45, "depth": 0.05}]},
      {"name": "open", "motion": "ready", "occluders": []}
    ]
  })");
  ASSERT_EQ(recipe.captures.size(), 3U);
  ASSERT_EQ(recipe.captures[0].occluders.size(), 1U);
  const Occluder& table = recipe.captures[0].occluders[0];
  EXPECT_EQ(table.shape, Occluder::Shape::Box);
  EXPECT_DOUBLE_EQ(table.distanceMetres, 2.1);
  EXPECT_DOUBLE_EQ(table.heightMetres, 0.6);
  EXPECT_DOUBLE_EQ(table.widthMetres, 1.2);
  EXPECT_DOUBLE_EQ(table.depthMetres, Occluder{}.depthMetres);  // unset keys keep defaults
  ASSERT_EQ(recipe.captures[1].occluders.size(), 2U);  // an entry's list replaces the default
  const Occluder& pillar = recipe.captures[1].occluders[0];
  EXPECT_EQ(pillar.shape, Occluder::Shape::Cylinder);
  EXPECT_DOUBLE_EQ(pillar.lateralMetres, -0.2);
  EXPECT_DOUBLE_EQ(pillar.radiusMetres, 0.1);
  EXPECT_DOUBLE_EQ(recipe.captures[1].occluders[1].bottomMetres, 0.45);
  EXPECT_TRUE(recipe.captures[2].occluders.empty());
  EXPECT_TRUE(SynthSpec{}.occluders.empty());  // none unless a recipe asks

  auto fieldOf = [](const std::string& occluders) {
    auto parsed = parseSynthRecipe(
        R"({"format": "segue-synth-recipe", "version": 1, "captures": [{"motion": "ready"}, )"
        R"({"motion": "hurray", "occluders": )" +
            occluders + "}]}",
        "r.json");
    EXPECT_FALSE(parsed.isOk()) << occluders;
    if (parsed.isOk()) return std::string();
    EXPECT_EQ(parsed.status().where().file, "r.json");
    return parsed.status().where().field;
  };
  EXPECT_EQ(fieldOf(R"({"shape": "box"})"), "captures[1].occluders");
  EXPECT_EQ(fieldOf(R"([7])"), "captures[1].occluders[0]");
  EXPECT_EQ(fieldOf(R"([{"distance": 2}])"), "captures[1].occluders[0].shape");
  EXPECT_EQ(fieldOf(R"([{"shape": "sphere"}])"), "captures[1].occluders[0].shape");
  EXPECT_EQ(fieldOf(R"([{"shape": "box", "radius": 0.1}])"), "captures[1].occluders[0].radius");
  EXPECT_EQ(fieldOf(R"([{"shape": "cylinder", "width": 1}])"), "captures[1].occluders[0].width");
  EXPECT_EQ(fieldOf(R"([{"shape": "box", "colour": 1}])"), "captures[1].occluders[0].colour");
  EXPECT_EQ(fieldOf(R"([{"shape": "box", "height": "tall"}])"), "captures[1].occluders[0].height");
  EXPECT_EQ(fieldOf(R"([{"shape": "box"}, {"shape": "box", "height": -1}])"),
            "captures[1].occluders[1].height");
  EXPECT_EQ(fieldOf(R"([{"shape": "cylinder", "radius": 0}])"), "captures[1].occluders[0].radius");
  // In front of the lens: the camera would stand inside it.
  EXPECT_EQ(fieldOf(R"([{"shape": "box", "distance": 0.6, "depth": 1.0}])"),
            "captures[1].occluders[0].distance");
}

TEST(SynthRecipe, GeneratesOnceThenIsUpToDate) {
  test::ScratchDir scratch("synth-recipe");
  const fs::path out = scratch / "captures";
  const SynthRecipe recipe = tiny();
  EXPECT_FALSE(recipeIsUpToDate(recipe, out));
  auto first = generateRecipe(recipe, out);
  ASSERT_TRUE(first.isOk()) << first.status().describe();
  EXPECT_FALSE(first->upToDate);
  EXPECT_EQ(first->written, (std::vector<std::string>{"wave", "hurray"}));
  EXPECT_TRUE(fs::exists(out / kSynthStampFile));
  EXPECT_TRUE(recipeIsUpToDate(recipe, out));

  auto second = generateRecipe(recipe, out);
  ASSERT_TRUE(second.isOk());
  EXPECT_TRUE(second->upToDate);
  EXPECT_TRUE(second->written.empty());

  // Another recipe content (one seed changed) regenerates; a missing capture too.
  std::string changed = kTinyRecipe;
  changed.replace(changed.find("\"seed\": 3"), 9, "\"seed\": 5");
  EXPECT_FALSE(recipeIsUpToDate(tiny(changed), out));
  fs::remove_all(out / "hurray");
  EXPECT_FALSE(recipeIsUpToDate(recipe, out));
  auto third = generateRecipe(recipe, out);
  ASSERT_TRUE(third.isOk());
  EXPECT_EQ(third->written.size(), 2U);

  // Dropping a capture from the recipe removes its folder on the next run.
  const std::string one = R"({"format": "segue-synth-recipe", "version": 1,
    "defaults": {"duration": 1.0, "width": 80, "height": 60},
    "captures": [{"name": "wave", "motion": "greeting", "seed": 3}]})";
  ASSERT_TRUE(generateRecipe(tiny(one), out).isOk());
  EXPECT_FALSE(fs::exists(out / "hurray"));
  EXPECT_TRUE(isNativeCapture(out / "wave"));
}

TEST(SynthRecipe, WrittenCapturesReadBackAsSynthesised) {
  test::ScratchDir scratch("synth-readback");
  const SynthRecipe recipe = tiny();
  ASSERT_TRUE(generateRecipe(recipe, scratch.path()).isOk());
  auto read = readNativeCapture(scratch / "wave");
  ASSERT_TRUE(read.isOk()) << read.status().describe();
  auto made = makeSyntheticCapture(recipe.captures[0]);
  ASSERT_TRUE(made.isOk());
  const Capture& original = made->capture;
  EXPECT_EQ(read->frameCount(), 30);
  EXPECT_EQ(read->markers(), original.markers());
  for (TrackRole role : {TrackRole::GroundTruth, TrackRole::Sensor}) {
    const SkeletonTrack* a = read->track(role);
    const SkeletonTrack* b = original.track(role);
    ASSERT_NE(a, nullptr) << toString(role);
    EXPECT_EQ(a->name(), b->name());
    ASSERT_EQ(a->frameCount(), b->frameCount());
    for (std::int64_t f = 0; f < a->frameCount(); ++f) {
      for (int j = 0; j < a->jointCount(); ++j) {
        EXPECT_NEAR((a->position(f, j) - b->position(f, j)).norm(), 0.0, 1e-5);
        EXPECT_EQ(a->states(f)[static_cast<std::size_t>(j)],
                  b->states(f)[static_cast<std::size_t>(j)]);
      }
    }
  }
  for (std::int64_t f : {0, 17, 29}) {
    auto stored = read->depthFrame(f);
    auto rendered = original.depthFrame(f);
    ASSERT_TRUE(stored.isOk() && rendered.isOk());
    EXPECT_TRUE((*stored)->millimetres().size() == (*rendered)->millimetres().size());
    EXPECT_TRUE(std::equal((*stored)->millimetres().begin(), (*stored)->millimetres().end(),
                           (*rendered)->millimetres().begin()))
        << f;
  }
}

TEST(SynthRecipe, CancelledGenerationLeavesNothingHalfDone) {
  test::ScratchDir scratch("synth-cancel");
  CancellationToken token;
  int reports = 0;
  ProgressReporter progress(
      [&](double, std::string_view) {
        if (++reports == 5) token.cancel();
      },
      token);
  auto outcome = generateRecipe(tiny(), scratch.path(), {}, progress);
  ASSERT_FALSE(outcome.isOk());
  EXPECT_EQ(outcome.status().code(), StatusCode::Cancelled);
  EXPECT_FALSE(fs::exists(scratch / kSynthStampFile));
  EXPECT_FALSE(fs::exists(scratch / "wave"));
  for (const auto& entry : fs::directory_iterator(scratch.path())) {
    ADD_FAILURE() << "left behind: " << entry.path();
  }
}

TEST(SynthRecipe, ANumberBeyondTheDoubleRangeIsMalformedWithItsLine) {
  auto recipe = parseSynthRecipe(
      "{\n  \"format\": \"segue-synth-recipe\",\n  \"version\": 1e400\n}", "r.json");
  ASSERT_FALSE(recipe.isOk());
  EXPECT_EQ(recipe.status().code(), StatusCode::Malformed);
  EXPECT_NE(recipe.status().describe().find("r.json, line 3"), std::string::npos)
      << recipe.status().describe();
}

}  // namespace
}  // namespace segue
