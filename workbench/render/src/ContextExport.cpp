#include "ContextExport.h"

#include <vtkContextView.h>
#include <vtkGL2PSExporter.h>
#include <vtkNew.h>
#include <vtkPDFExporter.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

#include <unistd.h>
#include <system_error>

namespace segue::render::detail {

std::filesystem::path partialPathFor(const std::filesystem::path& path) {
  std::filesystem::path partial = path;
  partial.replace_filename(path.stem().string() + ".partial-" + std::to_string(::getpid()) +
                           path.extension().string());
  return partial;
}

Status commitPartial(const std::filesystem::path& partial, const std::filesystem::path& path) {
  std::error_code error;
  const auto size = std::filesystem::file_size(partial, error);
  if (error || size == 0) {
    std::filesystem::remove(partial, error);
    return Status(StatusCode::IoError, "the exporter wrote nothing", {.file = path.string()});
  }
  std::filesystem::rename(partial, path, error);
  if (error) {
    std::filesystem::remove(partial, error);
    return Status(StatusCode::IoError, "cannot replace the file: " + error.message(),
                  {.file = path.string()});
  }
  return Status::ok();
}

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

Status exportContextView(vtkContextView& view, FigureFormat format,
                         const std::filesystem::path& path) {
  vtkRenderWindow* window = view.GetRenderWindow();
  window->Render();
  switch (format) {
    case FigureFormat::Png:
      return writeWindowPng(*window, path);
    case FigureFormat::Svg: {
      // GL2PS appends the extension to a prefix; text stays text so the SVG is searchable.
      const std::filesystem::path partial = partialPathFor(path);
      std::filesystem::path prefix = partial;
      prefix.replace_extension();
      vtkNew<vtkGL2PSExporter> exporter;
      exporter->SetRenderWindow(window);
      exporter->SetFileFormatToSVG();
      exporter->CompressOff();
      exporter->SetSortToOff();
      exporter->TextAsPathOff();
      exporter->SetFilePrefix(prefix.c_str());
      exporter->Write();
      std::filesystem::path written = prefix;
      written += ".svg";
      if (written != partial) {
        std::error_code ignored;
        std::filesystem::rename(written, partial, ignored);
      }
      return commitPartial(partial, path);
    }
    case FigureFormat::Pdf: {
      // VTK's PDF exporter keeps images (heatmap cells) which GL2PS here cannot embed.
      const std::filesystem::path partial = partialPathFor(path);
      vtkNew<vtkPDFExporter> exporter;
      exporter->SetRenderWindow(window);
      exporter->SetFileName(partial.c_str());
      exporter->Write();
      return commitPartial(partial, path);
    }
  }
  return Status(StatusCode::InvalidArgument, "unknown figure format", {.file = path.string()});
}

}  // namespace segue::render::detail
