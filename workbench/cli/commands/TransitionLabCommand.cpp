// segue transition-lab <session|captures> --out <folder>: for every ordered clip pair and
// trigger times s over [0, 1], every transition method's artifacts (bounce, jerk, bone length,
// foot sliding, naturalness); writes the table, the means over pairs, where cross-fade starts
// to beat blend per metric, and one plot per metric (metric vs s, a curve per method).

#include <cmath>
#include <iostream>
#include <sstream>

#include "AnimationInputs.h"
#include "CliSupport.h"
#include "segue/animation/TransitionLab.h"
#include "segue/render/Plot.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "transition-lab";
constexpr LabMetric kPlotted[] = {LabMetric::Bounce,          LabMetric::JerkEnergy,
                                  LabMetric::BoneLengthError, LabMetric::FootSliding,
                                  LabMetric::NaturalnessMean, LabMetric::NaturalnessMax};

struct LabCommandOptions {
  ClipInputOptions clips;
  std::string out;
  int steps = 20;
  std::vector<double> fractions;
  std::vector<std::string> methods;
  TransitionParameters transition;
  bool unitySourceEnd = false;
  ArtifactParameters artifacts;
  double fps = 0.0;
  bool noPlots = false;
  std::string plotFormat = "svg";
  bool quiet = false;
};

Result<std::vector<LabVariant>> chooseVariants(const std::vector<std::string>& names) {
  const std::vector<LabVariant> all = defaultLabVariants();
  if (names.empty()) return all;
  std::vector<LabVariant> chosen;
  for (const std::string& name : names) {
    const auto found =
        std::find_if(all.begin(), all.end(), [&](const LabVariant& v) { return v.name == name; });
    if (found == all.end()) {
      std::string known;
      for (const LabVariant& v : all)
        known += (known.empty() ? "" : ", ") + v.name;
      return Status(StatusCode::InvalidArgument, "unknown method '" + name + "'; known: " + known);
    }
    chosen.push_back(*found);
  }
  return chosen;
}

Status writePlots(const TransitionLabResult& result, const TransitionLabParameters& parameters,
                  const std::filesystem::path& folder, const std::string& format) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error)
    return Status(StatusCode::IoError, "cannot create " + folder.string() + ": " + error.message());
  for (LabMetric metric : kPlotted) {
    std::vector<render::PlotSeries> series;
    for (std::size_t v = 0; v < result.variants.size(); ++v) {
      render::PlotSeries curve{.name = result.variants[v].name, .x = result.fractions, .y = {}};
      for (std::size_t f = 0; f < result.fractions.size(); ++f) {
        curve.y.push_back(result.mean(static_cast<int>(v), static_cast<int>(f), metric));
      }
      series.push_back(std::move(curve));
    }
    render::PlotStyle style;
    style.title = std::string(toString(metric)) + " vs trigger time (mean over clip pairs)";
    style.xAxisTitle = "s = source time / source length";
    style.yAxisTitle = std::string(toString(metric)) + " (" + unitOf(metric) + ")";
    style.xRange = render::PlotRange{0.0, 1.0};
    style.markersX = {parameters.transition.threshold};
    SEGUE_RETURN_IF_ERROR(render::writeLinePlot(
        series, style, folder / (std::string(toString(metric)) + "." + format)));
  }
  return Status::ok();
}

int runLab(const LabCommandOptions& o, const CLI::App& app) {
  const ProgressReporter reporter = stderrProgress(o.quiet);
  TransitionLabParameters parameters;
  parameters.transition = o.transition;
  parameters.transition.fadeSourceOverRemainder = !o.unitySourceEnd;
  parameters.artifacts = o.artifacts;
  parameters.sampleRate = o.fps;
  if (!o.fractions.empty()) {
    parameters.triggerFractions = o.fractions;
  } else {
    if (o.steps < 1)
      return reportFailure(kCommand, Status(StatusCode::InvalidArgument, "--steps must be >= 1"));
    for (int i = 0; i <= o.steps; ++i)
      parameters.triggerFractions.push_back(static_cast<double>(i) / o.steps);
  }
  auto variants = chooseVariants(o.methods);
  if (!variants) return reportFailure(kCommand, variants.status());
  parameters.variants = std::move(variants).value();
  if (Status valid = parameters.validate(); !valid.isOk()) return reportFailure(kCommand, valid);

  std::vector<std::string> notes;
  std::optional<ParameterSet> sessionParameters;
  auto library = buildClipLibrary(o.clips, reporter, notes, &sessionParameters);
  if (!library) return reportFailure(kCommand, library.status());
  applySessionPolicy(sessionParameters, app, parameters.transition);
  if (Status valid = parameters.validate(); !valid.isOk()) return reportFailure(kCommand, valid);
  for (const std::string& note : notes)
    std::cerr << "segue " << kCommand << ": " << note << "\n";
  auto similarity = ClipSimilarity::compute(**library);
  if (!similarity) return reportFailure(kCommand, similarity.status());
  auto result = runTransitionLab(
      *library, std::make_shared<const ClipSimilarity>(std::move(similarity).value()), parameters,
      reporter);
  if (!result) return reportFailure(kCommand, result.status());
  if (Status written = writeLabOutputs(*result, parameters, o.out); !written.isOk()) {
    return reportFailure(kCommand, written);
  }
  if (!o.noPlots) {
    if (Status plotted =
            writePlots(*result, parameters, std::filesystem::path(o.out) / "plots", o.plotFormat);
        !plotted.isOk()) {
      std::cerr << "segue " << kCommand << ": the tables are in " << o.out
                << "; the plots were not drawn (--no-plots skips them)\n";
      return reportFailure(kCommand, plotted);
    }
  }
  if (!o.quiet) {
    std::cout << "transition lab: " << result->clips.size() << " clips, " << result->rows.size()
              << " transitions measured; tables in " << o.out << "\n";
    for (const LabCrossover& c : result->crossovers) {
      std::ostringstream from;
      if (c.s) {
        from << "from s = " << *c.s;
      } else if (c.lastBlendWin) {
        from << "nowhere late: blend still wins at s = " << *c.lastBlendWin;
      } else {
        from << "nowhere: they tie within " << c.tolerance;
      }
      std::cout << "  " << toString(c.metric) << ": cross-fade beats blend " << from.str() << " ("
                << c.crossFadeWins << " of " << c.compared << " trigger times)\n";
    }
  }
  return kExitOk;
}

Command makeTransitionLabCommand(CLI::App& parent) {
  auto options = std::make_shared<LabCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      kCommand, "Measure transition artifacts of every method over trigger times s in [0, 1]");
  addClipInputOptions(*app, options->clips);
  app->add_option("--out", options->out, "Folder for the tables, the summary and the plots")
      ->required();
  app->add_option("--steps", options->steps, "Trigger times s = 0, 1/steps, ..., 1");
  app->add_option("--fractions", options->fractions, "Trigger times s instead of --steps")
      ->delimiter(',');
  app->add_option("--methods", options->methods,
                  "Methods to compare (default all): immediate, crossfade, blend, policy, spline, "
                  "inertialization, crossfade-positions, blend-positions, policy-positions")
      ->delimiter(',');
  addTransitionOptions(*app, options->transition, options->unitySourceEnd);
  app->add_option("--fps", options->fps, "Sample rate of the measurements; default: the clips'");
  app->add_option("--pre-window", options->artifacts.preWindow,
                  "s of the window before the trigger");
  app->add_option("--post-margin", options->artifacts.postMargin,
                  "s of the window after the transition");
  app->add_option("--foot-height", options->artifacts.footHeightTolerance,
                  "Planted: foot within this of the floor (m)");
  app->add_option("--foot-speed", options->artifacts.footSpeedTolerance,
                  "Planted: foot slower than this (m/s)");
  app->add_flag("--no-plots", options->noPlots, "Write the tables only");
  app->add_option("--plot-format", options->plotFormat, "svg, png or pdf")
      ->check(CLI::IsMember({"svg", "png", "pdf"}));
  app->add_flag("-q,--quiet", options->quiet, "No progress or summary");
  app->footer(kSessionParametersFooter);
  return {app, [options, app] { return runLab(*options, *app); }};
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeTransitionLabCommand);

}  // namespace segue::cli
