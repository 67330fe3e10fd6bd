// The same bytes as a Kinect v2 style table and as a column mapping file for it.
#include "ColumnCsvReader.h"
#include "FuzzInput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace segue::plugins;
  const auto table = segue::fuzz::writeInput(data, size, "fuzz.csv");
  if (auto header = readCsvHeader(table)) {
    if (auto mapping = kinectHeaderMapping(*header)) (void)readColumnCsv(table, *mapping);
  }
  const auto mappingFile = segue::fuzz::writeInput(data, size, "fuzz.joints");
  if (auto mapping = readColumnMapping(mappingFile)) (void)readColumnCsv(table, *mapping);
  return 0;
}
