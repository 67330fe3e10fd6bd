#pragma once
// MSRC-12 Kinect gesture recordings (Fothergill et al., CHI 2012): `<name>.csv` holds one line
// per frame, `t x0 y0 z0 w0 ... x19 y19 z19 w19` (t in microseconds, Kinect SDK v1 skeleton
// space: +x to the sensor's left, +y up, +z away; w = 0 where no skeleton was seen), and
// `<name>.tagstream` beside it marks the moment of each gesture repetition.
//
// Positions are converted to the camera optical frame (+x right, +y down, +z forward):
// x -> -x, y -> -y, z -> z. Tags become FrameMarkers labelled with the gesture id ("G1").

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>

#include "segue/capture/Capture.h"
#include "segue/util/Status.h"

namespace segue {

inline constexpr int kMsrc12Joints = 20;
inline constexpr int kMsrc12Columns = 1 + 4 * kMsrc12Joints;  // 81

// One Kinect v1 track ("sensor") with timestamps in seconds from the first frame and the fps
// from the median frame step; markers from the .tagstream when it exists. Every problem is a
// Status naming the file and line. Nothing is returned half-read.
Result<Capture> readMsrc12(const std::filesystem::path& csv);

// A .csv whose first line holds exactly 81 numbers: what openCapture hands to readMsrc12.
bool isMsrc12Csv(const std::filesystem::path& file);

// What an MSRC-12 file name says: `P<A>_<B>_<C>[A]_p<D>` is gesture C (1-12) performed by
// person D (1-30) after instruction A_B (a trailing `A` after C marks two instructions).
struct Msrc12Name {
  int gesture = 0;
  int person = 0;
  std::string instruction;  // "1_1", "2_2A", ...
};
std::optional<Msrc12Name> parseMsrc12Name(std::string_view stem);

// The dataset's own conversion of a tagstream tick to the csv clock (microseconds), in integer
// arithmetic: (tick * 1000 + 49875 / 2) / 49875.
std::int64_t msrc12TickToMicroseconds(std::int64_t tick);

}  // namespace segue
