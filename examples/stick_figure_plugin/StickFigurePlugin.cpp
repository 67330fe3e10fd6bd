// An importer of stick-figure text files (.stick), the smallest useful Segue plugin:
//
//   stick-figure 1                        first line: the format and its version
//   fps 30
//   joint pelvis - Pelvis                 name, parent ('-' for the root), anatomical landmark
//   joint chest pelvis SpineShoulder      (Segue's names: Head, HandLeft, ..., or Other)
//   frame 0.000  0.0 0.1 2.5  0.0 -0.4 2.5 ...   seconds, then x y z per joint in metres
//                                                 (camera frame: +x right, +y down, +z forward;
//                                                 "nan nan nan" for a joint not tracked)
//
// Lines starting with '#' are comments. Every mistake is a Status naming the file and line.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "segue/plugin/PluginApi.h"

namespace {

using segue::Status;
using segue::StatusCode;

constexpr const char* kMagic = "stick-figure";

Status problem(const std::filesystem::path& path, std::int64_t line, const std::string& what) {
  return Status(StatusCode::InvalidArgument, what,
                segue::Location{.file = path.string(), .line = line});
}

Status inFile(Status status, const std::filesystem::path& path) {
  status.within(segue::Location{.file = path.string()});
  return status;
}

class StickFigureImporter final : public segue::CaptureImporter {
 public:
  std::string name() const override { return "stick_figure"; }
  std::string description() const override {
    return "Stick-figure text skeletons (.stick), the SDK's example plugin";
  }
  std::vector<std::string> extensions() const override { return {".stick"}; }

  bool canOpen(const std::filesystem::path& path) const override {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".stick") return false;
    std::ifstream in(path);
    std::string first;
    return std::getline(in, first) && first.rfind(kMagic, 0) == 0;
  }

  segue::Result<segue::Capture> open(const std::filesystem::path& path,
                                     const segue::PluginOptions& options) const override {
    (void)options;
    std::ifstream in(path);
    if (!in) {
      return Status(StatusCode::IoError, "cannot open", segue::Location{.file = path.string()});
    }
    std::string text;
    std::int64_t lineNumber = 0;
    double fps = 0.0;
    std::vector<segue::Joint> joints;
    std::optional<segue::SkeletonTrack> track;
    std::shared_ptr<const segue::JointSet> jointSet;
    while (std::getline(in, text)) {
      ++lineNumber;
      std::istringstream line(text);
      std::string keyword;
      if (!(line >> keyword) || keyword[0] == '#') continue;
      if (lineNumber == 1) {
        int version = 0;
        if (keyword != kMagic || !(line >> version) || version != 1)
          return problem(path, lineNumber, "expected 'stick-figure 1' on the first line");
        continue;
      }
      if (keyword == "fps") {
        if (!(line >> fps) || !segue::plausibleFrameRate(fps))
          return problem(path, lineNumber, "fps must be a frame rate, e.g. 'fps 30'");
      } else if (keyword == "joint") {
        if (track) return problem(path, lineNumber, "joints must come before the first frame");
        segue::Joint joint;
        std::string parent;
        std::string landmark;
        if (!(line >> joint.name >> parent >> landmark))
          return problem(path, lineNumber, "expected 'joint <name> <parent or -> <landmark>'");
        if (parent != "-") {
          const auto found = std::find_if(joints.begin(), joints.end(),
                                          [&](const segue::Joint& j) { return j.name == parent; });
          if (found == joints.end())
            return problem(path, lineNumber, "parent '" + parent + "' is not a joint above");
          joint.parent = static_cast<int>(found - joints.begin());
        }
        const auto anatomy = segue::anatomyFromString(landmark);
        if (!anatomy) return problem(path, lineNumber, "unknown landmark '" + landmark + "'");
        joint.anatomy = *anatomy;
        joints.push_back(joint);
      } else if (keyword == "frame") {
        if (!track) {
          if (fps <= 0.0) return problem(path, lineNumber, "'fps' must come before the frames");
          auto created = segue::JointSet::create("stick_figure", joints);
          if (!created) return inFile(created.status(), path);
          jointSet = std::make_shared<const segue::JointSet>(std::move(created).value());
          track.emplace("sensor", segue::TrackRole::Sensor, jointSet);
        }
        double time = 0.0;
        if (!(line >> time)) return problem(path, lineNumber, "expected the frame's time");
        std::vector<Eigen::Vector3f> positions(joints.size(), Eigen::Vector3f::Zero());
        std::vector<segue::TrackingState> states(joints.size(), segue::TrackingState::Tracked);
        std::vector<float> confidences(joints.size(), 1.0F);
        for (std::size_t j = 0; j < joints.size(); ++j) {
          std::string x, y, z;
          if (!(line >> x >> y >> z)) {
            return problem(path, lineNumber,
                           "expected x y z for each of the " + std::to_string(joints.size()) +
                               " joints; joint '" + joints[j].name + "' is short");
          }
          Eigen::Vector3f p;
          for (int axis = 0; axis < 3; ++axis) {
            const std::string& word = axis == 0 ? x : axis == 1 ? y : z;
            char* end = nullptr;
            p[axis] = std::strtof(word.c_str(), &end);
            if (end != word.c_str() + word.size()) {
              return problem(path, lineNumber,
                             "joint '" + joints[j].name + "': '" + word + "' is not a number");
            }
          }
          if (p.array().isNaN().any()) {
            states[j] = segue::TrackingState::NotTracked;
            confidences[j] = 0.0F;
          } else {
            positions[j] = p;
          }
        }
        if (track->frameCount() > 0 && time <= track->timestamps().back())
          return problem(path, lineNumber, "frame times must increase");
        track->appendFrame(time, positions, states, confidences);
      } else {
        return problem(path, lineNumber, "unknown line '" + keyword + "'");
      }
    }
    if (lineNumber == 0) return problem(path, 1, "the file is empty");
    if (!track) return problem(path, lineNumber, "no frames");
    if (Status valid = track->validate(); !valid) return inFile(valid, path);
    segue::Capture capture(path.stem().string(), fps);
    capture.addTrack(std::move(*track));
    return capture;
  }
};

void registerStickFigure(segue::PluginRegistrar* registrar) {
  registrar->addImporter(std::make_shared<StickFigureImporter>());
}

}  // namespace

SEGUE_PLUGIN("stick_figure", "1.0", "Stick-figure text skeletons (the SDK's example)",
             &registerStickFigure)
