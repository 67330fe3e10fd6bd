#include "WindowPng.h"

#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

#include <system_error>

#include "AtomicFile.h"

namespace segue::render::detail {

Status writeWindowPng(vtkRenderWindow& window, const std::filesystem::path& path) {
  const std::filesystem::path partial = partialPathFor(path);
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(&window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(partial.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() != 0) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    return Status(StatusCode::IoError, "cannot write the PNG file", {.file = path.string()});
  }
  return commitPartial(partial, path);
}

}  // namespace segue::render::detail
