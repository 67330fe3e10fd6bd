#pragma once
// Reads a written PNG back for pixel checks: rows from the top, RGB.

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "ReadText.h"
#include "segue/render/ColorMap.h"

namespace segue::test {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<render::Rgb> pixels;
  render::Rgb at(int x, int y) const {
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(x)];
  }
  int count(const render::Rgb& colour, int tolerance) const;
};

inline bool near(const render::Rgb& a, const render::Rgb& b, int tolerance) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
         std::abs(a.b - b.b) <= tolerance;
}

inline int RgbImage::count(const render::Rgb& colour, int tolerance) const {
  int n = 0;
  for (const render::Rgb& p : pixels)
    n += near(p, colour, tolerance) ? 1 : 0;
  return n;
}

inline RgbImage readPng(const std::filesystem::path& file) {
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  RgbImage out;
  const int* dims = image->GetDimensions();
  out.width = dims[0];
  out.height = dims[1];
  const int components = image->GetNumberOfScalarComponents();
  out.pixels.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      // VTK's row 0 is the bottom of the picture.
      const auto* p =
          static_cast<const unsigned char*>(image->GetScalarPointer(x, out.height - 1 - y, 0));
      render::Rgb& rgb = out.pixels[static_cast<std::size_t>(y) * out.width + x];
      rgb = components >= 3 ? render::Rgb{p[0], p[1], p[2]} : render::Rgb{p[0], p[0], p[0]};
    }
  }
  return out;
}

}  // namespace segue::test
