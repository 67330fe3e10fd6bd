#include "segue/corpus/CorpusOutput.h"

#include <cstring>
#include <nlohmann/json.hpp>

#include "ByteIo.h"
#include "segue/util/NpyWriter.h"

namespace segue {

Result<CorpusOutput> readCorpusOutput(const std::filesystem::path& folder) {
  const std::filesystem::path reportFile = folder / "corpus.json";
  auto text = detail::readFileBytes(reportFile, "the corpus report (not a segue corpus output?)");
  if (!text) return text.status();
  const Location where{.file = reportFile.string()};
  CorpusOutput output;
  output.folder = folder;
  try {
    const auto json = nlohmann::json::parse(*text);
    if (json.value("format", std::string()) != kCorpusFormatName) {
      return Status(StatusCode::Malformed, "not a segue corpus report", where);
    }
    if (json.value("version", 0) != kCorpusFormatVersion) {
      return Status(StatusCode::Unsupported,
                    "corpus report version " + std::to_string(json.value("version", 0)) +
                        " (this Segue reads " + std::to_string(kCorpusFormatVersion) + ")",
                    where);
    }
    for (const auto& entry : json.at("clips")) {
      CorpusOutputClip clip;
      clip.name = entry.at("name").get<std::string>();
      clip.file = entry.value("file", std::string());
      clip.frames = entry.at("frames").get<std::int64_t>();
      clip.fps = entry.at("fps").get<double>();
      clip.firstCorpusFrame = entry.at("first_corpus_frame").get<std::int64_t>();
      clip.sccFrames = entry.value("scc_frames", std::int64_t{0});
      if (const auto& loop = entry.at("self_loop"); !loop.is_null()) {
        clip.loop = CorpusOutputClip::Loop{
            loop.at("from").get<std::int64_t>(), loop.at("to").get<std::int64_t>(),
            loop.at("length_s").get<double>(), loop.at("distmotion").get<double>()};
      } else {
        clip.noLoopReason = entry.value("no_loop_reason", std::string());
      }
      output.clips.push_back(std::move(clip));
    }
    output.skipped = static_cast<std::int64_t>(json.at("skipped").size());
    output.frames = json.at("frames").get<std::int64_t>();
    output.candidates = json.at("transition_candidates").get<std::int64_t>();
    output.sccFrames = json.at("connectivity").at("scc_frames").get<std::int64_t>();
    output.sccClips = json.at("connectivity").at("scc_clips").get<int>();
    output.threshold = json.at("parameters").value("threshold", 0.0);
    output.window = static_cast<int>(json.at("parameters").value("window", std::int64_t{0}));
    output.overviewCells = json.at("overview").at("cells").get<std::int64_t>();
    output.overviewCellFrames = json.at("overview").at("cell_frames").get<std::int64_t>();
  } catch (const nlohmann::json::exception& error) {
    return Status(StatusCode::Malformed, std::string("corpus report: ") + error.what(), where);
  }
  if (output.overviewCells <= 0 || output.overviewCells > 8192 || output.overviewCellFrames <= 0) {
    return Status(StatusCode::Malformed, "corpus report: impossible overview size", where);
  }

  // The overview is Segue's own .npy: exactly the header it writes for its size, then floats.
  const std::filesystem::path overviewFile = folder / "overview.npy";
  auto npy = detail::readFileBytes(overviewFile, "the corpus overview");
  if (!npy) return npy.status();
  const std::string header = npyFloat32Header(output.overviewCells, output.overviewCells);
  const auto cells = static_cast<std::size_t>(output.overviewCells * output.overviewCells);
  if (npy->size() != header.size() + cells * sizeof(float) ||
      npy->compare(0, header.size(), header) != 0) {
    return Status(StatusCode::Malformed,
                  "not the " + std::to_string(output.overviewCells) + " x " +
                      std::to_string(output.overviewCells) + " overview corpus.json describes",
                  Location{.file = overviewFile.string()});
  }
  output.overview.resize(cells);
  std::memcpy(output.overview.data(), npy->data() + header.size(), cells * sizeof(float));
  return output;
}

}  // namespace segue
