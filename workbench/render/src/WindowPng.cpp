#include "WindowPng.h"

#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

#include "segue/util/AtomicFile.h"

namespace segue::render::detail {

Status writeWindowPng(vtkRenderWindow& window, const std::filesystem::path& path) {
  AtomicFileWriter out(path);
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(&window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(out.temporary().c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() != 0) {
    return Status(StatusCode::IoError, "cannot write the PNG file", {.file = path.string()});
  }
  return out.commit(false);
}

}  // namespace segue::render::detail
