// The kinect_skeletons plugin: skeleton-only captures from Kinect-era datasets and tables.

#include <algorithm>
#include <cctype>
#include <fstream>

#include "ColumnCsvReader.h"
#include "FlagOption.h"
#include "MsrAction3dReader.h"
#include "NtuSkeletonReader.h"
#include "TextScanner.h"
#include "UtKinectReader.h"
#include "segue/plugin/PluginApi.h"
#if __has_include("segue/capture/Msrc12Reader.h")
#include "segue/capture/Msrc12Reader.h"
#define SEGUE_HAVE_MSRC12_READER 1
#endif

namespace segue::plugins {
namespace {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

// The first line of a text file (at most 64 KiB), for sniffing.
std::string firstLine(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line(65536, '\0');
  in.read(line.data(), static_cast<std::streamsize>(line.size()));
  line.resize(static_cast<std::size_t>(in.gcount()));
  return line.substr(0, line.find('\n'));
}

std::size_t numberCount(std::string_view line) {
  TextScanner scanner(line, {});
  std::size_t count = 0;
  double value = 0.0;
  while (!scanner.atEnd()) {
    if (!parseDouble(scanner.token(), value)) return 0;
    ++count;
  }
  return count;
}

bool isRegularFile(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}

class UtKinectImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "utkinect"; }
  std::string description() const override {
    return "UTKinect-Action3D joints_sXX_eYY.txt + actionLabel.txt (Kinect v1, labels become "
           "segments)";
  }
  std::vector<std::string> extensions() const override { return {".txt"}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"labels", "action label file (default: actionLabel.txt beside the joints file)"}};
  }
  bool canOpen(const std::filesystem::path& path) const override {
    return lowerExtension(path) == ".txt" && isRegularFile(path) &&
           numberCount(firstLine(path)) == 61;
  }
  Result<Capture> open(const std::filesystem::path& path,
                       const PluginOptions& options) const override {
    UtKinectOptions read;
    if (auto labels = options.text("labels")) read.labels = *labels;
    return readUtKinect(path, read);
  }
};

// Claims only files named *_skeleton3D.txt whose first line is "x y z c": the data set's
// other files (_skeleton.txt, screen coordinates) and UTKinect's 61-number rows are not its.
class MsrAction3dImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "msr_action3d"; }
  std::string description() const override {
    return "MSR Action3D aAA_sSS_eEE_skeleton3D.txt (Kinect v1, 20 lines of x y z c a frame)";
  }
  std::vector<std::string> extensions() const override { return {".txt"}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"fps", "frame rate (default 15, the recording's)"},
            {"inferred",
             "1 (default): joints of confidence 0 are Inferred; 0: every joint with "
             "a position is Tracked (for a BVH export's rig)"}};
  }
  bool canOpen(const std::filesystem::path& path) const override {
    return hasMsrAction3dName(path) && isRegularFile(path) && numberCount(firstLine(path)) == 4;
  }
  Result<Capture> open(const std::filesystem::path& path,
                       const PluginOptions& options) const override {
    const Location where{.file = path.string()};
    auto fps = options.number("fps", kMsrAction3dFps);
    if (!fps) return Status(fps.status()).within(where);
    auto inferred = flagOption(options, "inferred", true);
    if (!inferred) return Status(inferred.status()).within(where);
    return readMsrAction3d(path,
                           MsrAction3dOptions{.fps = *fps, .zeroConfidenceInferred = *inferred});
  }
};

class NtuImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "ntu_skeleton"; }
  std::string description() const override {
    return "NTU RGB+D .skeleton (Kinect v2, 25 joints, one track per body)";
  }
  std::vector<std::string> extensions() const override { return {".skeleton"}; }
  bool canOpen(const std::filesystem::path& path) const override {
    return lowerExtension(path) == ".skeleton" && isRegularFile(path) &&
           numberCount(firstLine(path)) == 1;
  }
  Result<Capture> open(const std::filesystem::path& path, const PluginOptions&) const override {
    return readNtuSkeleton(path);
  }
};

class KinectCsvImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "kinect_csv"; }
  std::string description() const override {
    return "Kinect v2 style CSV/TSV: <Joint>_X/_Y/_Z[/_State] columns, optional time column";
  }
  std::vector<std::string> extensions() const override { return {".csv", ".tsv"}; }
  bool canOpen(const std::filesystem::path& path) const override {
    const std::string extension = lowerExtension(path);
    if ((extension != ".csv" && extension != ".tsv") || !isRegularFile(path)) return false;
    auto header = readCsvHeader(path);
    return header && kinectHeaderMapping(*header);
  }
  Result<Capture> open(const std::filesystem::path& path, const PluginOptions&) const override {
    auto header = readCsvHeader(path);
    if (!header) return header.status();
    auto mapping = kinectHeaderMapping(*header);
    if (!mapping) return Status(mapping.status()).within(Location{.file = path.string()});
    return readColumnCsv(path, *mapping);
  }
};

// Any table, with a mapping file: the `mapping` option or <name>.joints beside the table.
class ColumnCsvImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "column_csv"; }
  std::string description() const override {
    return "any CSV/TSV skeleton table with a joint-set mapping file (<table>.joints)";
  }
  std::vector<std::string> extensions() const override { return {".csv", ".tsv", ".txt"}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"mapping", "the mapping file (default: the table's name with .joints)"}};
  }
  bool canOpen(const std::filesystem::path& path) const override {
    const std::string extension = lowerExtension(path);
    return (extension == ".csv" || extension == ".tsv" || extension == ".txt") &&
           isRegularFile(path) && isRegularFile(defaultMapping(path));
  }
  Result<Capture> open(const std::filesystem::path& path,
                       const PluginOptions& options) const override {
    const std::filesystem::path mappingFile =
        options.text("mapping").value_or(defaultMapping(path).string());
    auto mapping = readColumnMapping(mappingFile);
    if (!mapping) return mapping.status();
    return readColumnCsv(path, *mapping);
  }

 private:
  static std::filesystem::path defaultMapping(const std::filesystem::path& path) {
    std::filesystem::path mapping = path;
    return mapping.replace_extension(".joints");
  }
};

#ifdef SEGUE_HAVE_MSRC12_READER
class Msrc12Importer final : public CaptureImporter {
 public:
  std::string name() const override { return "msrc12"; }
  std::string description() const override {
    return "MSRC-12 gesture .csv + .tagstream (Kinect v1, tags become markers)";
  }
  std::vector<std::string> extensions() const override { return {".csv"}; }
  bool canOpen(const std::filesystem::path& path) const override {
    return lowerExtension(path) == ".csv" && isRegularFile(path) && isMsrc12Csv(path);
  }
  Result<Capture> open(const std::filesystem::path& path, const PluginOptions&) const override {
    return readMsrc12(path);
  }
};
#endif

void registerKinectSkeletons(PluginRegistrar* registrar) {
#ifdef SEGUE_HAVE_MSRC12_READER
  registrar->addImporter(std::make_shared<Msrc12Importer>());
#endif
  registrar->addImporter(std::make_shared<UtKinectImporter>());
  registrar->addImporter(std::make_shared<MsrAction3dImporter>());
  registrar->addImporter(std::make_shared<NtuImporter>());
  registrar->addImporter(std::make_shared<KinectCsvImporter>());
  registrar->addImporter(std::make_shared<ColumnCsvImporter>());
}

}  // namespace
}  // namespace segue::plugins

SEGUE_PLUGIN("kinect_skeletons", "1.0",
             "Kinect skeleton datasets and tables: MSRC-12, UTKinect, MSR Action3D, NTU RGB+D, "
             "CSV/TSV",
             &segue::plugins::registerKinectSkeletons)
