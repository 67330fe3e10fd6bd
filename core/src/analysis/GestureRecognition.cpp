#include "segue/analysis/GestureRecognition.h"

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "segue/util/AtomicFile.h"

namespace segue {
namespace {

using nlohmann::json;

constexpr const char* kFormatName = "segue.gesture_vocabulary";
constexpr int kFormatVersion = 1;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// Torsos shorter than this (metres) are a collapsed skeleton, not a person.
constexpr float kMinTorsoMetres = 0.1F;
// The most examples a score may average (GestureFeatureSpec::nearest).
constexpr std::size_t kMaxNearest = 16;

bool usable(TrackingState state) {
  return state != TrackingState::NotTracked;
}

Status invalid(const std::string& what) {
  return Status(StatusCode::InvalidArgument, what);
}

std::string nearMissName(const std::string& gesture, int offset) {
  return gesture + (offset < 0 ? " early " : " late ") + std::to_string(std::abs(offset));
}

const char* metricName(GestureMetric metric) {
  if (metric == GestureMetric::Dtw) return "dtw";
  return metric == GestureMetric::Discriminant ? "discriminant" : "landmark";
}

std::optional<GestureMetric> metricFromName(const std::string& name) {
  if (name == "discriminant") return GestureMetric::Discriminant;
  if (name == "landmark") return GestureMetric::Landmark;
  if (name == "dtw") return GestureMetric::Dtw;
  return std::nullopt;
}

// Keeps the k smallest of the values offered, sorted; the k-th bounds an early abandon.
template <std::size_t N>
class NearestValues {
 public:
  explicit NearestValues(std::size_t k) : k_(std::min(k, N)) {
    values_.fill(std::numeric_limits<float>::infinity());
  }
  float bound() const { return values_[k_ - 1]; }
  void offer(float value) {
    if (!(value < bound())) return;
    std::size_t slot = k_ - 1;
    values_[slot] = value;
    for (; slot > 0 && values_[slot] < values_[slot - 1]; --slot)
      std::swap(values_[slot], values_[slot - 1]);
  }
  float mean() const {
    float sum = 0.0F;
    for (std::size_t i = 0; i < k_; ++i)
      sum += values_[i];
    return sum / static_cast<float>(k_);
  }

 private:
  std::size_t k_;
  std::array<float, N> values_;
};

}  // namespace

Status GestureFeatureSpec::validate() const {
  if (joints.empty()) return invalid("a gesture vocabulary needs at least one landmark");
  if (windowSamples < 2 || windowSamples > 64) return invalid("window samples must be 2 .. 64");
  if (sampleStride < 1 || sampleStride > 30) return invalid("sample stride must be 1 .. 30");
  if (detectionOffset < -windowFrames() || detectionOffset > 60) {
    return invalid("detection offset must lie within the window and at most 60 frames after");
  }
  if (backgroundStride < 1) return invalid("background stride must be at least 1");
  if (backgroundGap < 0) return invalid("background gap must not be negative");
  for (const int offset : nearMissOffsets) {
    if (offset < 1 || offset > 120) return invalid("near-miss offsets must be 1 .. 120 frames");
  }
  if (nearest < 1 || nearest > static_cast<int>(kMaxNearest)) {
    return invalid("the nearest examples a score averages must be 1 .. 16");
  }
  if (!(ridge > 0.0 && ridge <= 10.0)) return invalid("the discriminant ridge must be in (0, 10]");
  return Status::ok();
}

Result<GesturePoseNormaliser> GesturePoseNormaliser::create(const JointSet& joints,
                                                            const GestureFeatureSpec& spec) {
  SEGUE_RETURN_IF_ERROR(spec.validate());
  GesturePoseNormaliser normaliser;
  auto need = [&joints](Anatomy anatomy, int& index) -> Status {
    const std::optional<int> found = joints.indexOf(anatomy);
    if (!found) {
      return Status(StatusCode::NotFound, std::string("joint set '") + joints.name() + "' has no " +
                                              toString(anatomy) +
                                              ", which gesture recognition needs");
    }
    index = *found;
    return Status::ok();
  };
  for (const Anatomy anatomy : spec.joints) {
    int index = -1;
    SEGUE_RETURN_IF_ERROR(need(anatomy, index));
    normaliser.featureJoints_.push_back(index);
  }
  SEGUE_RETURN_IF_ERROR(need(Anatomy::HipLeft, normaliser.hipLeft_));
  SEGUE_RETURN_IF_ERROR(need(Anatomy::HipRight, normaliser.hipRight_));
  SEGUE_RETURN_IF_ERROR(need(Anatomy::ShoulderLeft, normaliser.shoulderLeft_));
  SEGUE_RETURN_IF_ERROR(need(Anatomy::ShoulderRight, normaliser.shoulderRight_));
  normaliser.pelvis_ = joints.indexOf(Anatomy::Pelvis).value_or(-1);
  normaliser.shoulderCentre_ = joints.indexOf(Anatomy::SpineShoulder).value_or(-1);
  return normaliser;
}

bool GesturePoseNormaliser::normalise(std::span<const Eigen::Vector3f> positions,
                                      std::span<const TrackingState> states, float* out) const {
  const auto at = [&](int joint) { return positions[static_cast<std::size_t>(joint)]; };
  const auto ok = [&](int joint) { return usable(states[static_cast<std::size_t>(joint)]); };
  for (const int joint : {hipLeft_, hipRight_, shoulderLeft_, shoulderRight_}) {
    if (!ok(joint)) return false;
  }
  for (const int joint : featureJoints_) {
    if (!ok(joint)) return false;
  }
  const Eigen::Vector3f hipCentre =
      pelvis_ >= 0 && ok(pelvis_) ? at(pelvis_) : 0.5F * (at(hipLeft_) + at(hipRight_));
  const Eigen::Vector3f shoulderCentre = shoulderCentre_ >= 0 && ok(shoulderCentre_)
                                             ? at(shoulderCentre_)
                                             : 0.5F * (at(shoulderLeft_) + at(shoulderRight_));
  const float torso = (shoulderCentre - hipCentre).norm();
  if (!(torso >= kMinTorsoMetres)) return false;
  // Heading: the person's right-to-left axis (shoulders and hips together) in the horizontal
  // plane of the optical frame (x right, y down, z forward) is turned onto +x.
  const Eigen::Vector3f across =
      (at(shoulderLeft_) - at(shoulderRight_)) + (at(hipLeft_) - at(hipRight_));
  const float length = std::hypot(across.x(), across.z());
  if (!(length > 1e-4F)) return false;
  const float c = across.x() / length;
  const float s = across.z() / length;
  const float scale = 1.0F / torso;
  for (std::size_t k = 0; k < featureJoints_.size(); ++k) {
    const Eigen::Vector3f v = at(featureJoints_[k]) - hipCentre;
    out[3 * k + 0] = (c * v.x() + s * v.z()) * scale;
    out[3 * k + 1] = v.y() * scale;
    out[3 * k + 2] = (-s * v.x() + c * v.z()) * scale;
  }
  return true;
}

std::size_t GestureVocabulary::exampleCount() const {
  std::size_t count = 0;
  for (const GestureClass& gesture : gestures_)
    count += gesture.examples.size();
  return count;
}

Result<GestureVocabulary> GestureVocabulary::fromTagged(std::span<const TaggedTrack> tracks,
                                                        const GestureFeatureSpec& spec,
                                                        int* skipped) {
  SEGUE_RETURN_IF_ERROR(spec.validate());
  if (tracks.empty()) return invalid("no tagged tracks to build a gesture vocabulary from");
  GestureVocabulary vocabulary;
  vocabulary.spec_ = spec;
  vocabulary.jointSetName_ = tracks.front().track->jointSet().name();
  if (JointSet::builtIn(vocabulary.jointSetName_) == nullptr) {
    return invalid("'" + tracks.front().name + "' has joint set '" + vocabulary.jointSetName_ +
                   "': gesture vocabularies are of the built-in skeletons");
  }
  Result<GesturePoseNormaliser> normaliser =
      GesturePoseNormaliser::create(tracks.front().track->jointSet(), spec);
  if (!normaliser) return normaliser.status();
  vocabulary.featureSize_ = normaliser->featureSize();
  const auto size = static_cast<std::size_t>(vocabulary.featureSize_);
  std::map<std::string, std::vector<GestureExample>> byName;
  std::map<std::string, std::vector<GestureExample>> nearMisses;
  int dropped = 0;
  for (const TaggedTrack& tagged : tracks) {
    const SkeletonTrack& track = *tagged.track;
    if (track.jointSet().name() != vocabulary.jointSetName_) {
      return invalid("'" + tagged.name + "' has joint set '" + track.jointSet().name() +
                     "', the vocabulary's is '" + vocabulary.jointSetName_ + "'");
    }
    // The window whose newest frame is `last`, or nothing when a sampled frame lacks a skeleton.
    auto windowEndingAt = [&](std::int64_t last, std::int64_t actionFrame) {
      const std::int64_t first = last - (spec.windowFrames() - 1);
      std::optional<GestureExample> example(
          GestureExample{tagged.name, actionFrame,
                         std::vector<float>(static_cast<std::size_t>(spec.windowSamples) * size)});
      if (first < 0 || last >= track.frameCount()) return std::optional<GestureExample>();
      for (int k = 0; k < spec.windowSamples; ++k) {
        const std::int64_t frame = first + static_cast<std::int64_t>(k) * spec.sampleStride;
        if (!track.hasSkeleton(frame) ||
            !normaliser->normalise(track.positions(frame), track.states(frame),
                                   example->window.data() + static_cast<std::size_t>(k) * size)) {
          return std::optional<GestureExample>();
        }
      }
      return example;
    };
    for (const auto& [actionFrame, gestureName] : tagged.actions) {
      std::optional<GestureExample> example =
          windowEndingAt(actionFrame + spec.detectionOffset, actionFrame);
      if (!example) {
        ++dropped;
        continue;
      }
      byName[gestureName].push_back(std::move(*example));
      for (const int offset : spec.nearMissOffsets) {
        for (const int side : {-1, 1}) {
          std::optional<GestureExample> nearMiss = windowEndingAt(
              actionFrame + spec.detectionOffset + static_cast<std::int64_t>(side) * offset,
              actionFrame);
          if (nearMiss) {
            nearMisses[nearMissName(gestureName, side * offset)].push_back(std::move(*nearMiss));
          }
        }
      }
    }
    for (std::int64_t last = spec.windowFrames() - 1; last < track.frameCount();
         last += spec.backgroundStride) {
      const bool nearAction =
          std::any_of(tagged.actions.begin(), tagged.actions.end(), [&](const auto& action) {
            return std::abs(last - action.first - spec.detectionOffset) < spec.backgroundGap;
          });
      if (nearAction) continue;
      if (std::optional<GestureExample> example = windowEndingAt(last, -1))
        vocabulary.background_.push_back(std::move(*example));
    }
  }
  if (skipped != nullptr) *skipped = dropped;
  if (byName.empty()) return invalid("no tagged action has a full window with a skeleton");
  for (auto& [name, examples] : byName)
    vocabulary.gestures_.push_back({name, std::move(examples)});
  for (auto& [name, examples] : nearMisses)
    vocabulary.nearMisses_.push_back({name, std::move(examples)});
  SEGUE_RETURN_IF_ERROR(vocabulary.prepareMetric());
  return vocabulary;
}

Status GestureVocabulary::prepareMetric() {
  projection_.resize(0, 0);
  projected_.clear();
  dtwTemplates_ = DtwTemplateSet();
  if (spec_.metric == GestureMetric::Dtw) {
    // Every example of every gesture is a template: at 12 poses each, one frame costs about
    // 12,000 pose distances for MSRC-12, cheap enough that no medoids are needed.
    std::vector<const float*> windows;
    std::vector<int> classes;
    for (std::size_t g = 0; g < gestures_.size(); ++g) {
      for (const GestureExample& example : gestures_[g].examples) {
        windows.push_back(example.window.data());
        classes.push_back(static_cast<int>(g));
      }
    }
    dtwTemplates_ = DtwTemplateSet::build(windows, classes, static_cast<int>(gestures_.size()),
                                          spec_.windowSamples, featureSize_ / 3);
    return Status::ok();
  }
  if (spec_.metric != GestureMetric::Discriminant) return Status::ok();
  std::vector<const std::vector<GestureExample>*> classes;
  for (const GestureClass& gesture : gestures_)
    classes.push_back(&gesture.examples);
  if (!background_.empty()) classes.push_back(&background_);
  for (const GestureClass& nearMiss : nearMisses_)
    classes.push_back(&nearMiss.examples);
  if (classes.size() < 2) {
    return invalid(
        "the discriminant metric needs two classes: two gestures, or one and background");
  }
  const auto entries = static_cast<Eigen::Index>(classes.front()->front().window.size());
  // Within: the mean of the classes' covariances (a class of many background windows does not
  // outweigh the gestures). Between: the scatter of the class means, equally weighted.
  Eigen::MatrixXd within = Eigen::MatrixXd::Zero(entries, entries);
  Eigen::MatrixXd means(entries, static_cast<Eigen::Index>(classes.size()));
  for (std::size_t c = 0; c < classes.size(); ++c) {
    const std::vector<GestureExample>& examples = *classes[c];
    Eigen::MatrixXd centred(entries, static_cast<Eigen::Index>(examples.size()));
    for (std::size_t e = 0; e < examples.size(); ++e) {
      centred.col(static_cast<Eigen::Index>(e)) =
          Eigen::Map<const Eigen::VectorXf>(examples[e].window.data(), entries).cast<double>();
    }
    means.col(static_cast<Eigen::Index>(c)) = centred.rowwise().mean();
    centred.colwise() -= means.col(static_cast<Eigen::Index>(c));
    within += centred * centred.transpose() / static_cast<double>(examples.size());
  }
  within /= static_cast<double>(classes.size());
  within.diagonal().array() += spec_.ridge * within.trace() / static_cast<double>(entries);
  const Eigen::MatrixXd spread = means.colwise() - means.rowwise().mean();
  const Eigen::MatrixXd between = spread * spread.transpose() / static_cast<double>(classes.size());
  // between v = lambda within v, v normalised to unit within-class variance; the classes - 1
  // largest are every direction the class means differ in.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(between, within);
  if (solver.info() != Eigen::Success) {
    return invalid("the discriminant projection of the examples could not be computed");
  }
  const auto axes = std::min<Eigen::Index>(static_cast<Eigen::Index>(classes.size()) - 1, entries);
  projection_ = solver.eigenvectors().rightCols(axes).transpose().cast<float>();
  const float perAxis = 1.0F / std::sqrt(static_cast<float>(axes));  // scores: RMS per axis
  projection_ *= perAxis;
  for (const std::vector<GestureExample>* examples : classes) {
    Eigen::MatrixXf projected(axes, static_cast<Eigen::Index>(examples->size()));
    for (std::size_t e = 0; e < examples->size(); ++e) {
      projected.col(static_cast<Eigen::Index>(e)) =
          projection_ * Eigen::Map<const Eigen::VectorXf>((*examples)[e].window.data(), entries);
    }
    projected_.push_back(std::move(projected));
  }
  return Status::ok();
}

Status GestureVocabulary::setGestureMargins(std::vector<double> margins) {
  if (!margins.empty() && margins.size() != gestures_.size()) {
    return invalid(std::to_string(margins.size()) + " gesture margins for " +
                   std::to_string(gestures_.size()) + " gestures");
  }
  for (std::size_t g = 0; g < margins.size(); ++g) {
    if (!(margins[g] > 0.0 && margins[g] <= 1.0)) {
      return invalid("gesture '" + gestures_[g].name + "': its margin must be in (0, 1]");
    }
  }
  gestureMargins_ = std::move(margins);
  return Status::ok();
}

std::string GestureVocabulary::toJson() const {
  json gestures = json::array();
  for (std::size_t g = 0; g < gestures_.size(); ++g) {
    const GestureClass& gesture = gestures_[g];
    json examples = json::array();
    for (const GestureExample& example : gesture.examples) {
      examples.push_back({{"source", example.source},
                          {"action_frame", example.actionFrame},
                          {"window", example.window}});
    }
    json entry = {{"name", gesture.name}};
    if (!gestureMargins_.empty()) entry["margin"] = gestureMargins_[g];
    entry["examples"] = std::move(examples);
    gestures.push_back(std::move(entry));
  }
  json background = json::array();
  for (const GestureExample& example : background_)
    background.push_back(example.window);
  json nearMisses = json::array();
  for (const GestureClass& nearMiss : nearMisses_) {
    json windows = json::array();
    for (const GestureExample& example : nearMiss.examples)
      windows.push_back(example.window);
    nearMisses.push_back({{"name", nearMiss.name}, {"windows", windows}});
  }
  json joints = json::array();
  for (const Anatomy anatomy : spec_.joints)
    joints.push_back(toString(anatomy));
  const json root = {{"format", kFormatName},
                     {"version", kFormatVersion},
                     {"joint_set", jointSetName_},
                     {"landmarks", joints},
                     {"window_samples", spec_.windowSamples},
                     {"sample_stride", spec_.sampleStride},
                     {"detection_offset", spec_.detectionOffset},
                     {"background_stride", spec_.backgroundStride},
                     {"background_gap", spec_.backgroundGap},
                     {"metric", metricName(spec_.metric)},
                     {"ridge", spec_.ridge},
                     {"nearest", spec_.nearest},
                     {"near_miss_offsets", spec_.nearMissOffsets},
                     {"gestures", gestures},
                     {"background", background},
                     {"near_misses", nearMisses}};
  return root.dump() + "\n";
}

Result<GestureVocabulary> GestureVocabulary::fromJson(std::string_view text,
                                                      const std::string& where) {
  const Location location{.file = where};
  auto bad = [&location](const std::string& what) {
    return Status(StatusCode::InvalidArgument, what, location);
  };
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& error) {  // parse errors and out-of-range numbers alike
    return bad(std::string("not a gesture vocabulary: ") + error.what());
  }
  try {
    if (!root.is_object() || root.value("format", std::string()) != kFormatName) {
      return bad(std::string("not a gesture vocabulary (\"format\" is not \"") + kFormatName +
                 "\")");
    }
    if (root.at("version").get<int>() != kFormatVersion) {
      return bad("gesture vocabulary version " + root.at("version").dump() + " is not supported");
    }
    GestureVocabulary vocabulary;
    vocabulary.jointSetName_ = root.at("joint_set").get<std::string>();
    if (JointSet::builtIn(vocabulary.jointSetName_) == nullptr) {
      return bad("unknown joint set '" + vocabulary.jointSetName_ +
                 "' (vocabularies are of the built-in skeletons: kinect_v1, kinect_v2, openni)");
    }
    GestureFeatureSpec& spec = vocabulary.spec_;
    spec.joints.clear();
    for (const json& name : root.at("landmarks")) {
      const std::optional<Anatomy> anatomy = anatomyFromString(name.get<std::string>());
      if (!anatomy || *anatomy == Anatomy::Other) return bad("unknown landmark " + name.dump());
      spec.joints.push_back(*anatomy);
    }
    spec.windowSamples = root.at("window_samples").get<int>();
    spec.sampleStride = root.at("sample_stride").get<int>();
    spec.detectionOffset = root.at("detection_offset").get<int>();
    spec.backgroundStride = root.value("background_stride", spec.backgroundStride);
    spec.backgroundGap = root.value("background_gap", spec.backgroundGap);
    // Vocabularies written before the discriminant metric compared landmarks.
    const std::string metric = root.value("metric", std::string("landmark"));
    const std::optional<GestureMetric> parsed = metricFromName(metric);
    if (!parsed) return bad("unknown metric '" + metric + "' (landmark, discriminant or dtw)");
    spec.metric = *parsed;
    spec.ridge = root.value("ridge", spec.ridge);
    spec.nearest = root.value("nearest", spec.nearest);
    // Vocabularies written before near misses had none.
    spec.nearMissOffsets = root.value("near_miss_offsets", std::vector<int>());
    if (Status valid = spec.validate(); !valid) return bad(valid.message());
    vocabulary.featureSize_ = static_cast<int>(spec.joints.size()) * 3;
    const std::size_t windowSize = static_cast<std::size_t>(spec.windowSamples) *
                                   static_cast<std::size_t>(vocabulary.featureSize_);
    for (const json& gesture : root.at("gestures")) {
      GestureClass entry{gesture.at("name").get<std::string>(), {}};
      for (const json& example : gesture.at("examples")) {
        GestureExample loaded{example.value("source", std::string()),
                              example.at("action_frame").get<std::int64_t>(),
                              example.at("window").get<std::vector<float>>()};
        if (loaded.window.size() != windowSize) {
          return bad("gesture '" + entry.name + "': an example holds " +
                     std::to_string(loaded.window.size()) + " numbers, the window " +
                     std::to_string(windowSize));
        }
        if (!std::all_of(loaded.window.begin(), loaded.window.end(),
                         [](float v) { return std::isfinite(v); })) {
          return bad("gesture '" + entry.name + "': an example holds a number that is not finite");
        }
        entry.examples.push_back(std::move(loaded));
      }
      if (entry.examples.empty()) return bad("gesture '" + entry.name + "' has no examples");
      vocabulary.gestures_.push_back(std::move(entry));
    }
    if (vocabulary.gestures_.empty()) return bad("the vocabulary has no gestures");
    // Per-gesture margins came later: a file has one for every gesture or none.
    std::vector<double> margins;
    for (const json& gesture : root.at("gestures")) {
      if (gesture.contains("margin")) margins.push_back(gesture.at("margin").get<double>());
    }
    if (!margins.empty() && margins.size() != vocabulary.gestures_.size()) {
      return bad("some gestures have a margin and others not: give one for every gesture or none");
    }
    if (Status set = vocabulary.setGestureMargins(std::move(margins)); !set) {
      return bad(set.message());
    }
    // Windows of the classes that never trigger.
    auto readWindows = [&](const json& windows, const std::string& what,
                           std::vector<GestureExample>& into) -> Status {
      for (const json& window : windows) {
        GestureExample example{"", -1, window.get<std::vector<float>>()};
        if (example.window.size() != windowSize ||
            !std::all_of(example.window.begin(), example.window.end(),
                         [](float v) { return std::isfinite(v); })) {
          return bad("a " + what + " window is not " + std::to_string(windowSize) +
                     " finite numbers");
        }
        into.push_back(std::move(example));
      }
      return Status::ok();
    };
    SEGUE_RETURN_IF_ERROR(
        readWindows(root.value("background", json::array()), "background", vocabulary.background_));
    for (const json& nearMiss : root.value("near_misses", json::array())) {
      GestureClass entry{nearMiss.at("name").get<std::string>(), {}};
      SEGUE_RETURN_IF_ERROR(
          readWindows(nearMiss.at("windows"), "near-miss '" + entry.name + "'", entry.examples));
      if (!entry.examples.empty()) vocabulary.nearMisses_.push_back(std::move(entry));
    }
    if (Status prepared = vocabulary.prepareMetric(); !prepared) return bad(prepared.message());
    return vocabulary;
  } catch (const json::exception& error) {
    return bad(std::string("malformed gesture vocabulary: ") + error.what());
  }
}

Result<GestureVocabulary> GestureVocabulary::read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    return Status(std::filesystem::exists(file) ? StatusCode::IoError : StatusCode::NotFound,
                  "cannot read the gesture vocabulary", Location{.file = file.string()});
  }
  std::ostringstream text;
  text << in.rdbuf();
  return fromJson(text.str(), file.string());
}

Status GestureVocabulary::write(const std::filesystem::path& file) const {
  return writeFileAtomically(file, toJson());
}

GestureScorer::GestureScorer(const GestureVocabulary& vocabulary, GesturePoseNormaliser normaliser)
    : vocabulary_(&vocabulary), normaliser_(std::move(normaliser)) {
  const GestureFeatureSpec& spec = vocabulary.spec();
  const auto frames = static_cast<std::size_t>(spec.windowFrames());
  history_.assign(frames * static_cast<std::size_t>(vocabulary.featureSize()), 0.0F);
  historyValid_.assign(frames, 0);
  window_.resize(static_cast<std::size_t>(spec.windowSamples) *
                 static_cast<std::size_t>(vocabulary.featureSize()));
  scores_.assign(vocabulary.gestures().size() + 1, kNaN);
  if (spec.metric == GestureMetric::Dtw)
    dtw_ = SubsequenceDtw(vocabulary.dtwTemplates(), spec.sampleStride, spec.nearest);
}

Result<GestureScorer> GestureScorer::create(const GestureVocabulary& vocabulary,
                                            const JointSet& joints) {
  if (joints.name() != vocabulary.jointSetName()) {
    return invalid("the skeleton's joint set is '" + joints.name() + "', the vocabulary's '" +
                   vocabulary.jointSetName() + "'");
  }
  Result<GesturePoseNormaliser> normaliser =
      GesturePoseNormaliser::create(joints, vocabulary.spec());
  if (!normaliser) return normaliser.status();
  return GestureScorer(vocabulary, std::move(*normaliser));
}

std::span<const float> GestureScorer::push(std::span<const Eigen::Vector3f> positions,
                                           std::span<const TrackingState> states) {
  const auto frames = historyValid_.size();
  const auto slot = static_cast<std::size_t>(pushed_ % static_cast<std::int64_t>(frames));
  const auto size = static_cast<std::size_t>(vocabulary_->featureSize());
  historyValid_[slot] =
      normaliser_.normalise(positions, states, history_.data() + slot * size) ? 1 : 0;
  ++pushed_;
  if (vocabulary_->spec().metric == GestureMetric::Dtw) {
    dtw_.push(historyValid_[slot] != 0 ? history_.data() + slot * size : nullptr,
              std::span<float>(scores_.data(), scores_.size() - 1));
    scores_.back() = kNaN;
    return scores_;
  }
  return score();
}

std::span<const float> GestureScorer::pushMissing() {
  const auto frames = historyValid_.size();
  historyValid_[static_cast<std::size_t>(pushed_ % static_cast<std::int64_t>(frames))] = 0;
  ++pushed_;
  if (vocabulary_->spec().metric == GestureMetric::Dtw) {
    dtw_.push(nullptr, std::span<float>(scores_.data(), scores_.size() - 1));
    scores_.back() = kNaN;
    return scores_;
  }
  return score();
}

std::span<const float> GestureScorer::score() {
  const GestureFeatureSpec& spec = vocabulary_->spec();
  const auto frames = static_cast<std::int64_t>(historyValid_.size());
  const auto size = static_cast<std::size_t>(vocabulary_->featureSize());
  std::fill(scores_.begin(), scores_.end(), kNaN);
  if (pushed_ < frames) return scores_;
  // Sample k of the window is the frame (samples - 1 - k) * stride before the newest.
  for (int k = 0; k < spec.windowSamples; ++k) {
    const std::int64_t back =
        static_cast<std::int64_t>(spec.windowSamples - 1 - k) * spec.sampleStride;
    const auto slot = static_cast<std::size_t>((pushed_ - 1 - back) % frames);
    if (historyValid_[slot] == 0) return scores_;
    std::copy_n(history_.begin() + static_cast<std::ptrdiff_t>(slot * size), size,
                window_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(k) * size));
  }
  const std::size_t gestures = vocabulary_->gestures().size();
  if (vocabulary_->spec().metric == GestureMetric::Discriminant) {
    projectedWindow_.noalias() =
        vocabulary_->projection() * Eigen::Map<const Eigen::VectorXf>(
                                        window_.data(), static_cast<Eigen::Index>(window_.size()));
    const std::vector<Eigen::MatrixXf>& projected = vocabulary_->projectedExamples();
    for (std::size_t c = 0; c < projected.size(); ++c) {
      const Eigen::MatrixXf& examples = projected[c];
      NearestValues<kMaxNearest> nearest(
          static_cast<std::size_t>(std::min<Eigen::Index>(examples.cols(), spec.nearest)));
      for (Eigen::Index e = 0; e < examples.cols(); ++e)
        nearest.offer((examples.col(e) - projectedWindow_).squaredNorm());
      const float score = std::sqrt(nearest.mean());
      // After the gestures: the background and the near misses, which never trigger; the
      // entry after the gestures is the nearest of them.
      if (c < gestures) {
        scores_[c] = score;
      } else if (!(scores_[gestures] <= score)) {
        scores_[gestures] = score;
      }
    }
    return scores_;
  }
  const std::size_t points = window_.size() / 3;
  const std::size_t competitors = 1 + vocabulary_->nearMisses().size();
  for (std::size_t c = 0; c < gestures + competitors; ++c) {
    const std::vector<GestureExample>& examples =
        c < gestures    ? vocabulary_->gestures()[c].examples
        : c == gestures ? vocabulary_->background()
                        : vocabulary_->nearMisses()[c - gestures - 1].examples;
    if (examples.empty()) continue;
    NearestValues<kMaxNearest> nearest(
        std::min<std::size_t>(examples.size(), static_cast<std::size_t>(spec.nearest)));
    for (const GestureExample& example : examples) {
      const float bound = nearest.bound() * static_cast<float>(points);
      float sum = 0.0F;
      const float* a = window_.data();
      const float* b = example.window.data();
      for (std::size_t p = 0; p < points && sum < bound; ++p) {
        const float dx = a[3 * p] - b[3 * p];
        const float dy = a[3 * p + 1] - b[3 * p + 1];
        const float dz = a[3 * p + 2] - b[3 * p + 2];
        sum += std::sqrt(dx * dx + dy * dy + dz * dz);
      }
      if (sum < bound) nearest.offer(sum / static_cast<float>(points));
    }
    const float score = nearest.mean();
    if (c < gestures) {
      scores_[c] = score;
    } else if (!(scores_[gestures] <= score)) {
      scores_[gestures] = score;
    }
  }
  return scores_;
}

GestureDetectorOptions defaultDetectorOptions(GestureMetric metric) {
  GestureDetectorOptions options;
  if (metric == GestureMetric::Landmark) {  // torso lengths
    options.threshold = 0.5;
    options.margin = 0.9;
  }
  if (metric == GestureMetric::Dtw) {  // torso lengths per template pose
    // The inner leave-one-person-out's choice for F1 (precision 0.8 keeps 3 % of the recall).
    options.threshold = 0.5;
    options.margin = 0.75;
    // One sampling stride: the costs of the frames between two template samples are of other
    // phases of the stream's warping, and the dip's lowest point is judged over all of them.
    options.peakFrames = 4;
  }
  return options;
}

GestureDetectorOptions detectorOptionsFor(const GestureVocabulary& vocabulary,
                                          GestureDetectorOptions options) {
  if (options.gestureMargins.empty()) options.gestureMargins = vocabulary.gestureMargins();
  return options;
}

std::optional<GestureEvent> GestureDetector::push(std::int64_t frame,
                                                  std::span<const float> scores) {
  // A candidate: the best gesture, below the threshold and clearly below the runner-up.
  std::optional<GestureEvent> candidate;
  int best = -1;
  float bestScore = std::numeric_limits<float>::infinity();
  float second = std::numeric_limits<float>::infinity();
  const std::size_t gestures = scores.empty() ? 0 : scores.size() - 1;
  const float background = scores.empty() ? kNaN : scores.back();
  for (std::size_t g = 0; g < gestures; ++g) {
    const float s = scores[g];
    if (std::isnan(s)) continue;
    if (s < bestScore) {
      second = bestScore;
      bestScore = s;
      best = static_cast<int>(g);
    } else if (s < second) {
      second = s;
    }
  }
  if (!std::isnan(background)) second = std::min(second, background);
  if (best >= 0 && frame >= quietUntil_ && bestScore < options_.threshold &&
      (!std::isfinite(second) || bestScore <= options_.marginOf(best) * second)) {
    const double confidence = std::isfinite(second) && second > 0.0F
                                  ? 1.0 - static_cast<double>(bestScore) / second
                                  : 1.0;
    candidate = GestureEvent{best, frame, frame, bestScore, confidence};
  }
  if (candidate && (!pending_ || candidate->distance < pending_->distance)) pending_ = candidate;
  if (pending_ && frame - pending_->matchedFrame >= options_.peakFrames) {
    GestureEvent event = *pending_;
    event.frame = frame;
    pending_.reset();
    quietUntil_ = event.matchedFrame + options_.refractoryFrames;
    return event;
  }
  return std::nullopt;
}

Result<GestureTrace> scoreTrack(const GestureVocabulary& vocabulary, const SkeletonTrack& track) {
  Result<GestureScorer> scorer = GestureScorer::create(vocabulary, track.jointSet());
  if (!scorer) return scorer.status();
  GestureTrace trace;
  trace.gestures = scorer->gestureCount();
  trace.scores.reserve(static_cast<std::size_t>(track.frameCount()) *
                       static_cast<std::size_t>(trace.gestures + 1));
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    const std::span<const float> scores = track.hasSkeleton(f)
                                              ? scorer->push(track.positions(f), track.states(f))
                                              : scorer->pushMissing();
    trace.scores.insert(trace.scores.end(), scores.begin(), scores.end());
  }
  return trace;
}

std::vector<GestureEvent> detectEvents(const GestureTrace& trace,
                                       const GestureDetectorOptions& options) {
  GestureDetector detector(options);
  std::vector<GestureEvent> events;
  const auto width = static_cast<std::size_t>(trace.gestures) + 1;
  const std::size_t frames = trace.scores.size() / width;
  for (std::size_t f = 0; f < frames; ++f) {
    const std::span<const float> row(trace.scores.data() + f * width, width);
    if (auto event = detector.push(static_cast<std::int64_t>(f), row)) events.push_back(*event);
  }
  // The stream's end settles a dip still waiting for its look-ahead.
  const std::vector<float> silent(width, kNaN);
  for (int k = 0; k < options.peakFrames; ++k) {
    if (auto event = detector.push(static_cast<std::int64_t>(frames) + k, silent))
      events.push_back(*event);
  }
  return events;
}

void scoreEvents(const GestureVocabulary& vocabulary, std::span<const GestureEvent> events,
                 std::span<const std::pair<std::int64_t, std::string>> actions, int tolerance,
                 std::vector<GestureScore>& scores) {
  const auto& gestures = vocabulary.gestures();
  if (scores.size() != gestures.size()) {
    scores.assign(gestures.size(), {});
    for (std::size_t g = 0; g < gestures.size(); ++g)
      scores[g].name = gestures[g].name;
  }
  std::vector<std::pair<std::int64_t, int>> tagged;  // frame, gesture index
  for (const auto& [frame, name] : actions) {
    for (std::size_t g = 0; g < gestures.size(); ++g) {
      if (gestures[g].name == name) {
        tagged.emplace_back(frame, static_cast<int>(g));
        ++scores[g].actions;
      }
    }
  }
  std::vector<char> matched(tagged.size(), 0);
  for (const GestureEvent& event : events) {
    GestureScore& score = scores[static_cast<std::size_t>(event.gesture)];
    ++score.detections;
    std::optional<std::size_t> nearest;
    for (std::size_t a = 0; a < tagged.size(); ++a) {
      if (matched[a] != 0 || tagged[a].second != event.gesture) continue;
      const std::int64_t gap = event.frame - tagged[a].first;
      if (std::abs(gap) > tolerance) continue;
      if (!nearest || std::abs(gap) < std::abs(event.frame - tagged[*nearest].first)) nearest = a;
    }
    if (nearest) {
      matched[*nearest] = 1;
      ++score.truePositives;
      score.latencies.push_back(event.frame - tagged[*nearest].first);
    }
  }
}

GestureScore totalScore(std::span<const GestureScore> scores) {
  GestureScore total;
  total.name = "all";
  for (const GestureScore& score : scores) {
    total.actions += score.actions;
    total.detections += score.detections;
    total.truePositives += score.truePositives;
    total.latencies.insert(total.latencies.end(), score.latencies.begin(), score.latencies.end());
  }
  return total;
}

}  // namespace segue
