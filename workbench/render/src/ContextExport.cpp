#include "ContextExport.h"

#include <vtkContextView.h>
#include <vtkGL2PSExporter.h>
#include <vtkNew.h>
#include <vtkPDFExporter.h>
#include <vtkRenderWindow.h>

#include <system_error>

#include "AtomicFile.h"
#include "WindowPng.h"

namespace segue::render::detail {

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
