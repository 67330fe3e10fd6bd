#include "CorpusOutputs.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <variant>

#include "segue/analysis/MotionGraphExport.h"
#include "segue/corpus/MotionSearch.h"
#include "segue/render/Heatmap.h"
#include "segue/util/AtomicFile.h"
#include "segue/util/NpyWriter.h"

namespace segue::cli {
namespace {

using Json = nlohmann::ordered_json;

std::string csvField(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string number(double value, int decimals) {
  if (!std::isfinite(value)) return "";
  char text[48];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

Status writeTransitions(const std::filesystem::path& file, const CorpusPlan& plan,
                        const CorpusResult& result) {
  AtomicFileWriter out(file);
  std::string text = "clip_a,frame_a,clip_b,frame_b,distmotion\n";
  for (const TransitionEdge& edge : result.candidates) {
    if (edge.sourceClip > edge.targetClip) continue;  // each candidate once
    text += csvField(plan.clips()[static_cast<std::size_t>(edge.sourceClip)].name) + "," +
            std::to_string(edge.sourceFrame) + "," +
            csvField(plan.clips()[static_cast<std::size_t>(edge.targetClip)].name) + "," +
            std::to_string(edge.targetFrame) + "," + number(edge.cost, 5) + "\n";
    if (text.size() > (1U << 20U)) {
      SEGUE_RETURN_IF_ERROR(out.append(text));
      text.clear();
    }
  }
  SEGUE_RETURN_IF_ERROR(out.append(text));
  return out.commit();
}

Status writeLoops(const std::filesystem::path& file, const CorpusPlan& plan,
                  const CorpusResult& result) {
  std::string text =
      "clip,frames,fps,from,to,length_frames,length_s,distmotion,period_frames,note\n";
  for (std::size_t c = 0; c < plan.clips().size(); ++c) {
    const CorpusClip& clip = plan.clips()[c];
    text += csvField(clip.name) + "," + std::to_string(clip.frames) + "," + number(clip.fps, 3);
    if (const auto& loop = result.build.loops[c]) {
      text += "," + std::to_string(loop->from) + "," + std::to_string(loop->to) + "," +
              std::to_string(loop->length) + "," + number(loop->lengthSeconds, 3) + "," +
              number(loop->cost, 5) + "," + number(loop->periodFrames, 1) + "," +
              csvField(loop->note) + "\n";
    } else {
      text += ",,,,,,," + csvField(result.build.loopStatus[c].message()) + "\n";
    }
  }
  return writeFileAtomically(file, text);
}

Status writeOverview(const std::filesystem::path& folder, const CorpusPlan& plan,
                     const CorpusResult& result) {
  const std::int64_t cells = result.overviewCells;
  SEGUE_RETURN_IF_ERROR(writeNpyFloat32(folder / "overview.npy", result.overview, cells, cells));
  render::HeatmapStyle style;
  style.width = 1100;
  style.height = 1000;
  style.title = "DistMotion of " + std::to_string(plan.clips().size()) + " clips (" +
                std::to_string(plan.totalFrames()) +
                " frames), N = " + std::to_string(plan.options().transitions.window);
  style.rowAxisTitle = "corpus frame / " + std::to_string(result.overviewCellFrames);
  style.colAxisTitle = style.rowAxisTitle;
  style.legendTitle = "block minimum of DistMotion (m)";
  // Up to twice the threshold: what lies below it (transitions) stands out.
  style.range = render::ValueRange{
      .low = 0.0, .high = 2.0 * plan.options().transitions.threshold, .hasValues = true};
  // Boundaries only while clips span a few cells each; denser lines would hide the field.
  const double cellsPerClip = static_cast<double>(cells) / static_cast<double>(plan.clips().size());
  if (cellsPerClip >= 6.0) {
    for (std::size_t c = 1; c < plan.clips().size(); ++c) {
      style.boundaries.push_back(static_cast<double>(plan.frameOffset(static_cast<int>(c))) /
                                 static_cast<double>(result.overviewCellFrames));
    }
  }
  return render::writeHeatmap(result.overview, cells, cells, style, folder / "overview.png");
}

Json connectivityJson(const GraphConnectivity& c) {
  return {{"frames", c.frames},
          {"scc_frames", c.sccFrames},
          {"scc_frame_share", c.frameShare()},
          {"clips", c.clips},
          {"scc_clips", c.sccClips},
          {"nodes", c.nodes},
          {"scc_nodes", c.sccNodes},
          {"scc_self_loops", c.sccSelfLoops},
          {"scc_transitions", c.sccTransitions}};
}

Json parametersJson(const MotionGraph& graph) {
  Json parameters = Json::object();
  for (const auto& [name, value] : graph.parameters())
    std::visit([&parameters, &name](const auto& v) { parameters[name] = v; }, value);
  return parameters;
}

}  // namespace

Status writeCorpusOutputs(const std::filesystem::path& folder, const CorpusPlan& plan,
                          const CorpusClips& clips, const CorpusResult& result,
                          const CorpusRunReport& report) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) {
    return Status(StatusCode::IoError, "cannot make the output folder: " + error.message(),
                  Location{.file = folder.string()});
  }
  const MotionGraph& built = result.build.graph;
  PruneReport pruning;
  const MotionGraph largest = built.largestStronglyConnectedComponent(&pruning);
  const GraphConnectivity connectivity = connectivityOf(built, largest);
  const MotionGraph& graph = report.prune ? largest : built;
  SEGUE_RETURN_IF_ERROR(writeMotionGraphJson(graph, folder / "graph.json",
                                             report.prune ? &pruning : nullptr, &connectivity));
  SEGUE_RETURN_IF_ERROR(writeMotionGraphGraphML(graph, folder / "graph.graphml"));
  SEGUE_RETURN_IF_ERROR(writeMotionGraphDot(graph, folder / "graph.dot"));
  SEGUE_RETURN_IF_ERROR(writeTransitions(folder / "transitions.csv", plan, result));
  SEGUE_RETURN_IF_ERROR(writeLoops(folder / "loops.csv", plan, result));
  SEGUE_RETURN_IF_ERROR(writeOverview(folder, plan, result));
  std::vector<double> fps;
  for (const CorpusClip& clip : plan.clips())
    fps.push_back(clip.fps);
  SEGUE_RETURN_IF_ERROR(
      writeMotionSearchIndex(folder / kMotionSearchIndexFile, clips.features, fps));

  // Frames of each clip in the largest strongly connected component (pruned nodes keep their
  // clip index).
  std::vector<std::int64_t> sccFrames(plan.clips().size(), 0);
  for (const GraphNode& node : largest.nodes())
    sccFrames[static_cast<std::size_t>(node.clip)] += node.frameCount();
  Json clipList = Json::array();
  for (std::size_t c = 0; c < plan.clips().size(); ++c) {
    const CorpusClip& clip = plan.clips()[c];
    Json entry = {{"name", clip.name},
                  {"file", clips.files[c]},
                  {"frames", clip.frames},
                  {"fps", clip.fps},
                  {"first_corpus_frame", plan.frameOffset(static_cast<int>(c))},
                  {"scc_frames", sccFrames[c]}};
    if (const auto& loop = result.build.loops[c]) {
      entry["self_loop"] = {{"from", loop->from},
                            {"to", loop->to},
                            {"length_s", loop->lengthSeconds},
                            {"distmotion", loop->cost}};
    } else {
      entry["self_loop"] = nullptr;
      entry["no_loop_reason"] = result.build.loopStatus[c].message();
    }
    clipList.push_back(std::move(entry));
  }
  Json skipped = Json::array();
  for (const SkippedClip& s : clips.skipped)
    skipped.push_back({{"file", s.file}, {"reason", s.reason}});
  std::int64_t candidates = 0;
  for (const TransitionEdge& edge : result.candidates)
    candidates += edge.sourceClip < edge.targetClip ? 1 : 0;
  int loops = 0;
  for (const auto& loop : result.build.loops)
    loops += loop ? 1 : 0;
  const CorpusRunStats& s = report.stats;
  const Json json = {{"format", kCorpusFormatName},
                     {"version", kCorpusFormatVersion},
                     {"clips", clipList},
                     {"skipped", skipped},
                     {"ignored_files", report.ignoredFiles},
                     {"frames", plan.totalFrames()},
                     {"frame_pairs", plan.totalFramePairs()},
                     {"self_loops", loops},
                     {"transition_candidates", candidates},
                     {"graph",
                      {{"pruned", report.prune},
                       {"nodes", graph.nodeCount()},
                       {"edges", graph.edgeCount()},
                       {"self_loops", built.edgeCount(EdgeKind::SelfLoop)},
                       {"transitions", built.edgeCount(EdgeKind::Transition)},
                       {"coverage_reached", result.build.coverageReached}}},
                     {"connectivity", connectivityJson(connectivity)},
                     {"overview",
                      {{"cells", result.overviewCells},
                       {"cell_frames", result.overviewCellFrames},
                       {"boundaries_drawn", static_cast<double>(result.overviewCells) /
                                                    static_cast<double>(plan.clips().size()) >=
                                                6.0}}},
                     {"blocks",
                      {{"total", s.blocks},
                       {"resumed", s.resumed},
                       {"computed", s.computed},
                       {"damaged_recomputed", s.damaged},
                       {"other_run_replaced", s.otherRun},
                       {"compute_s", s.seconds}}},
                     {"ranks", report.ranks},
                     {"seconds",
                      {{"read", report.loadSeconds},
                       {"assemble", report.assembleSeconds},
                       {"total", report.totalSeconds}}},
                     {"parameters", parametersJson(built)},
                     {"track", report.track.empty() ? std::string("default") : report.track}};
  return writeFileAtomically(folder / "corpus.json", json.dump(2) + "\n");
}

void printCorpusSummary(const CorpusPlan& plan, const CorpusClips& clips,
                        const CorpusResult& result, const CorpusRunReport& report) {
  const MotionGraph& built = result.build.graph;
  const GraphConnectivity c = connectivityOf(built);
  int loops = 0;
  for (const auto& loop : result.build.loops)
    loops += loop ? 1 : 0;
  std::printf(
      "%zu clips (%zu skipped): %d self-loops, %lld transition candidates; graph of %d "
      "nodes, %d edges (%d transitions)\n",
      plan.clips().size(), clips.skipped.size(), loops,
      static_cast<long long>(result.candidates.size() / 2), built.nodeCount(), built.edgeCount(),
      built.edgeCount(EdgeKind::Transition));
  std::printf(
      "largest strongly connected component: %lld of %lld frames (%.1f %%), %d of %d "
      "clips\n",
      static_cast<long long>(c.sccFrames), static_cast<long long>(c.frames), 100.0 * c.frameShare(),
      c.sccClips, c.clips);
  std::printf("blocks: %lld computed in %.1f s, %lld resumed from checkpoints; %.1f s in all\n",
              static_cast<long long>(report.stats.computed), report.stats.seconds,
              static_cast<long long>(report.stats.resumed), report.totalSeconds);
}

}  // namespace segue::cli
