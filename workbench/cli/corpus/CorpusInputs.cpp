#include "CorpusInputs.h"

#include <fnmatch.h>
#include <omp.h>

#include <algorithm>
#include <fstream>
#include <mutex>
#include <set>

#include "../commands/TrackSelection.h"
#include "segue/capture/NativeFormat.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/session/Session.h"

namespace segue::cli {
namespace {

namespace fs = std::filesystem;

bool hasWildcard(const std::string& text) {
  return text.find_first_of("*?[") != std::string::npos;
}

// A capture file or folder some reader claims: a native capture folder, or a file an importer
// reads. Folders other than native captures are searched, never read whole (a folder of depth
// images holds no skeleton).
bool isClipSource(const fs::path& path, bool isFolder) {
  if (isFolder) return isNativeCapture(path);
  return processPluginRegistry().importerFor(path) != nullptr;
}

// Adds `folder`'s clip sources, recursively; `accept` filters by path.
template <typename Accept>
void searchFolder(const fs::path& folder, CorpusSources& sources, std::set<fs::path>& seen,
                  Accept&& accept) {
  std::error_code error;
  fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, error);
  for (; !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    const fs::directory_entry& entry = *it;
    std::error_code kindError;
    const bool isFolder = entry.is_directory(kindError);
    if (!isFolder && !entry.is_regular_file(kindError)) continue;
    if (isFolder && isNativeCapture(entry.path())) {
      it.disable_recursion_pending();  // its frames are not clips of their own
      if (accept(entry.path()) && seen.insert(fs::weakly_canonical(entry.path())).second) {
        sources.files.push_back(entry.path());
      }
      continue;
    }
    if (isFolder || !accept(entry.path())) continue;
    if (!isClipSource(entry.path(), false)) {
      ++sources.ignored;
      continue;
    }
    if (seen.insert(fs::weakly_canonical(entry.path())).second)
      sources.files.push_back(entry.path());
  }
}

Status addInput(const std::string& input, const fs::path& base, CorpusSources& sources,
                std::set<fs::path>& seen) {
  fs::path path = input;
  if (path.is_relative() && !base.empty()) path = base / path;
  if (hasWildcard(path.string())) {
    // The folder before the first wildcard is searched; the rest of the path must match.
    fs::path root;
    for (const fs::path& part : path) {
      if (hasWildcard(part.string())) break;
      root /= part;
    }
    if (root.empty()) root = ".";
    const std::string pattern = path.lexically_normal().generic_string();
    const int flags = pattern.find("**") != std::string::npos ? 0 : FNM_PATHNAME;
    std::error_code error;
    if (!fs::is_directory(root, error)) {
      return Status(StatusCode::NotFound, "no folder for the pattern '" + input + "'",
                    Location{.file = root.string()});
    }
    searchFolder(root, sources, seen, [&](const fs::path& candidate) {
      return fnmatch(pattern.c_str(), candidate.lexically_normal().generic_string().c_str(),
                     flags) == 0;
    });
    return Status::ok();
  }
  std::error_code error;
  if (!fs::exists(path, error)) {
    return Status(StatusCode::NotFound, "no such file or folder", Location{.file = path.string()});
  }
  if (fs::is_directory(path, error) && !isNativeCapture(path)) {
    searchFolder(path, sources, seen, [](const fs::path&) { return true; });
    return Status::ok();
  }
  // Named one by one: taken even when no importer claims it, so that its reason is reported.
  if (seen.insert(fs::weakly_canonical(path)).second) sources.files.push_back(path);
  return Status::ok();
}

// The deepest folder holding every source: clip names are paths below it.
fs::path commonFolder(const std::vector<fs::path>& files) {
  if (files.empty()) return {};
  fs::path common = fs::absolute(files.front()).lexically_normal().parent_path();
  for (const fs::path& file : files) {
    const fs::path folder = fs::absolute(file).lexically_normal().parent_path();
    fs::path shared;
    auto a = common.begin();
    auto b = folder.begin();
    for (; a != common.end() && b != folder.end() && *a == *b; ++a, ++b)
      shared /= *a;
    common = shared;
  }
  return common;
}

}  // namespace

Result<CorpusSources> findCorpusSources(const std::vector<std::string>& inputs,
                                        const std::vector<std::string>& lists) {
  CorpusSources sources;
  std::set<fs::path> seen;
  for (const std::string& input : inputs)
    SEGUE_RETURN_IF_ERROR(addInput(input, {}, sources, seen));
  for (const std::string& list : lists) {
    std::ifstream in(list);
    if (!in) return Status(StatusCode::NotFound, "cannot open the list", Location{.file = list});
    std::string line;
    std::int64_t number = 0;
    while (std::getline(in, line)) {
      ++number;
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
        line.pop_back();
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line[first] == '#') continue;
      if (Status added = addInput(line.substr(first), fs::path(list).parent_path(), sources, seen);
          !added) {
        return added.within(Location{.file = list, .line = number});
      }
    }
  }
  std::sort(sources.files.begin(), sources.files.end());
  return sources;
}

Result<CorpusClips> loadCorpusClips(const CorpusSources& sources, const std::string& track,
                                    const FeatureSpec& features, int window,
                                    const ProgressReporter& progress) {
  const auto count = static_cast<std::int64_t>(sources.files.size());
  const fs::path root = commonFolder(sources.files);
  struct Loaded {
    std::optional<PoseFeatures> features;
    double fps = 30.0;
    std::string reason;
  };
  std::vector<Loaded> loaded(static_cast<std::size_t>(count));
  // Each file's importer is found first, on one thread: plugins load as lookups need them.
  for (const fs::path& file : sources.files)
    (void)isClipSource(file, fs::is_directory(file));
  std::mutex reporting;
  std::int64_t done = 0;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t i = 0; i < count; ++i) {
    if (progress.cancelled()) continue;
    const fs::path& file = sources.files[static_cast<std::size_t>(i)];
    Loaded& out = loaded[static_cast<std::size_t>(i)];
    auto capture = openCapture(file);
    if (!capture) {
      out.reason = capture.status().describe();
    } else if (capture->tracks().empty()) {
      out.reason = "no skeleton track (a depth-only capture: `segue fit` gives it one)";
    } else if (auto chosen = chooseTrack(*capture, track); !chosen) {
      out.reason = chosen.status().message();
    } else if ((*chosen)->frameCount() < 2 * static_cast<std::int64_t>(window) + 1) {
      out.reason = std::to_string((*chosen)->frameCount()) +
                   " frames: DistMotion with window N = " + std::to_string(window) +
                   " needs at least " + std::to_string(2 * window + 1);
    } else if (auto extracted = PoseFeatures::extract(**chosen, features); !extracted) {
      out.reason = extracted.status().message();
    } else if (extracted->validFrameCount() == 0) {
      out.reason = "no frame has every feature joint tracked";
    } else {
      out.features = std::move(extracted).value();
      out.fps = capture->fps();
    }
    const std::lock_guard lock(reporting);
    ++done;
    progress.report(static_cast<double>(done) / static_cast<double>(count),
                    "reading clip " + std::to_string(done) + " of " + std::to_string(count));
  }
  if (progress.cancelled()) return Status(StatusCode::Cancelled, "reading the corpus stopped");

  CorpusClips clips;
  std::set<std::string> names;
  for (std::int64_t i = 0; i < count; ++i) {
    const fs::path& file = sources.files[static_cast<std::size_t>(i)];
    Loaded& entry = loaded[static_cast<std::size_t>(i)];
    if (!entry.features) {
      clips.skipped.push_back({file.string(), entry.reason});
      continue;
    }
    std::string name =
        fs::absolute(file).lexically_normal().lexically_relative(root).generic_string();
    if (name.empty() || name == ".") name = file.filename().string();
    for (int k = 2; !names.insert(name).second; ++k)
      name += "#" + std::to_string(k);
    entry.features->setName(name);
    clips.clips.push_back({name, entry.features->frameCount(), entry.fps});
    clips.features.push_back(std::move(*entry.features));
    clips.files.push_back(file.string());
  }
  return clips;
}

}  // namespace segue::cli
