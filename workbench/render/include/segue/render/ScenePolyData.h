#pragma once
// VTK polydata for one capture frame: the point cloud (coloured by depth, by segment label, by
// distance to the skeleton or by the registered colour camera) and skeletons (joints as points
// drawn as spheres, bones as lines drawn as tubes). The colouring functions are plain data so
// workers can run them; building polydata happens where the VTK objects live (the GUI thread or an
// offscreen renderer).

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <vtkSmartPointer.h>

#include "segue/capture/ColourFrame.h"
#include "segue/capture/DepthFrame.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/render/ColorMap.h"
#include "segue/skeleton/JointSet.h"

class vtkActor;
class vtkPolyData;

namespace segue::render {

enum class CloudColouring : std::uint8_t {
  Depth,               // near to far through the colour map
  SegmentLabel,        // one categorical colour per label (label < 0: background grey)
  DistanceToSkeleton,  // 0 m (low colour) to maxDistance (high colour)
  Uniform,
  CameraImage,  // the colour camera's pixel (captures whose colour is registered to the depth)
  Person,       // the segmented person light and shaded by depth, everything else dim
};
const char* toString(CloudColouring colouring);
// The colouring named as toString() names it; nullopt for any other name.
std::optional<CloudColouring> cloudColouringFromString(std::string_view name);

// z range of the points, for colouring by depth consistently over a capture.
ValueRange depthRange(std::span<const Eigen::Vector3f> points);

std::vector<Rgb> colourByDepth(std::span<const Eigen::Vector3f> points, const ValueRange& range,
                               ColorMapKind map = ColorMapKind::Viridis);
std::vector<Rgb> colourByLabel(std::span<const int> labels);
std::vector<Rgb> colourByDistance(std::span<const float> distances, float maxDistance,
                                  ColorMapKind map = ColorMapKind::Viridis);

// Each point's colour in `image`, a colour frame registered to the depth camera `depth`: the
// point is projected to its depth pixel, whose centre is scaled to the image's size. Points
// behind the camera or outside the image are black.
std::vector<Rgb> colourByImage(std::span<const Eigen::Vector3f> points, const Intrinsics& depth,
                               const ColourFrame& image);

// Which points of `cloud` belong to the person (1) and which do not (0): a point belongs when
// its voxel of side `leafMetres`, or one touching it, holds a point of `person` (the segmented
// person, downsampled on a grid of that leaf).
std::vector<std::uint8_t> personMask(std::span<const Eigen::Vector3f> cloud,
                                     std::span<const Eigen::Vector3f> person, float leafMetres);

// The person's points light, shaded darker with depth over `personRange` so that the body reads
// in 3D and every skeleton colour stands out on it; the rest in a dim grey that recedes.
std::vector<Rgb> colourByPerson(std::span<const Eigen::Vector3f> points,
                                std::span<const std::uint8_t> mask, const ValueRange& personRange);
// The ends of the person's shading ramp (near, far) and the background's colour, for legends.
inline constexpr Rgb kPersonNear{238, 236, 230};
inline constexpr Rgb kPersonFar{120, 118, 128};
inline constexpr Rgb kBackgroundPoint{72, 74, 84};

// Distance of each point to the nearest bone segment of the skeleton (joints that are not
// tracked are left out, and bones touching them). Display only: the fit-accuracy measure of
// the analysis library is what numbers are reported from. Empty skeleton: +infinity.
std::vector<float> distanceToBones(std::span<const Eigen::Vector3f> points,
                                   std::span<const Eigen::Vector3f> joints,
                                   std::span<const TrackingState> states, const JointSet& set);

// Vertices with a "Colors" RGB point array (colours.size() == points.size(), or empty for none).
vtkSmartPointer<vtkPolyData> makeCloudPolyData(std::span<const Eigen::Vector3f> points,
                                               std::span<const Rgb> colours);
// An actor with an empty input that draws its input in the input's own point colours (the
// "Colors" array): what clouds and skeletons are shown with (set its mapper's input).
vtkSmartPointer<vtkActor> makeDirectColourActor();
// One for such clouds: hidden, as points of `pointSize` pixels.
vtkSmartPointer<vtkActor> makeCloudActor(float pointSize);

// One vertex per joint that is tracked or inferred (inferred ones darker), one line per bone
// whose ends are both present. Point ids follow the joints that are kept, in joint order.
vtkSmartPointer<vtkPolyData> makeSkeletonPolyData(std::span<const Eigen::Vector3f> joints,
                                                  std::span<const TrackingState> states,
                                                  const JointSet& set, Rgb colour);

}  // namespace segue::render
