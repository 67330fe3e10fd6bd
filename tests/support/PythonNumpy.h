#pragma once
// Debian's Python with NumPy, for tests that check what Segue writes by loading it the way a
// researcher would (scripts/install-deps.sh installs python3-numpy).

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ReadText.h"

namespace segue::test {

// A Python that can import numpy, or empty (the PATH's python3 may be one without it).
inline std::string pythonWithNumpy() {
  for (const char* candidate : {"python3", "/usr/bin/python3"}) {
    const std::string probe = std::string(candidate) + " -c 'import numpy' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return candidate;
  }
  return {};
}

struct PythonRun {
  int exitCode = -1;
  std::string out;
  std::string err;
};

// Runs `script` (Python source) with `arguments` (already quoted for the shell); its exit code
// and output streams.
inline PythonRun runPython(const std::string& python, const std::string& script,
                           const std::string& arguments, const std::filesystem::path& scratch) {
  const auto source = scratch / "check.py";
  std::ofstream(source) << script;
  const auto out = scratch / "python-stdout.txt";
  const auto err = scratch / "python-stderr.txt";
  const auto quoted = [](const std::filesystem::path& path) { return "'" + path.string() + "'"; };
  const std::string command =
      python + " " + quoted(source) + " " + arguments + " >" + quoted(out) + " 2>" + quoted(err);
  const int status = std::system(command.c_str());
  PythonRun result;
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readText(out);
  result.err = readText(err);
  return result;
}

// Loads an .npz with numpy.load (no pickles allowed) and prints every array as JSON:
// {"name": {"dtype": "float32", "shape": [...], "values": [... flattened, NaN as null]}}.
inline constexpr const char* kNpzToJson = R"(import json, sys, numpy as np
archive = np.load(sys.argv[1], allow_pickle=False)
out = {}
for name in archive.files:
    a = archive[name]
    flat = a.reshape(-1).tolist()
    if a.dtype.kind == 'f':
        flat = [None if v != v else v for v in flat]
    out[name] = {'dtype': str(a.dtype), 'shape': list(a.shape), 'values': flat}
print(json.dumps(out))
)";

}  // namespace segue::test
