#pragma once
// The camera options importers share: fx, fy, cx, cy (pixels) and width, height (whole pixels,
// 1..65536), each overriding the matching field of `k` when given.

#include <cmath>
#include <string>
#include <utility>

#include "segue/capture/DepthFrame.h"
#include "segue/plugin/PluginApi.h"

namespace segue::plugins {

inline Status applyIntrinsicsOptions(const PluginOptions& options, Intrinsics& k) {
  for (auto [key, target] : {std::pair{"fx", &k.fx}, {"fy", &k.fy}, {"cx", &k.cx}, {"cy", &k.cy}}) {
    auto value = options.number(key, *target);
    if (!value) return value.status();
    *target = *value;
  }
  for (auto [key, target] : {std::pair{"width", &k.width}, {"height", &k.height}}) {
    auto value = options.number(key, *target);
    if (!value) return value.status();
    if (*value < 1.0 || *value > 65536.0 || *value != std::floor(*value)) {
      return Status(StatusCode::InvalidArgument,
                    std::string("option ") + key + " must be an integer 1..65536");
    }
    *target = static_cast<int>(*value);
  }
  return Status::ok();
}

}  // namespace segue::plugins
