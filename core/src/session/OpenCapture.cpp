// The one place that decides how a capture path is read: native folders here, every other
// format through the importer hook that the plugin host installs.

#include <system_error>

#include "segue/capture/Msrc12Reader.h"
#include "segue/capture/NativeFormat.h"
#include "segue/session/Session.h"

namespace segue {

Result<Capture> openCapture(const std::filesystem::path& path, std::size_t cacheBytes) {
  // "captures/x/capture.json" names the folder it describes.
  if (path.filename() == "capture.json" && isNativeCapture(path.parent_path())) {
    return readNativeCapture(path.parent_path(), cacheBytes);
  }
  if (isNativeCapture(path)) return readNativeCapture(path, cacheBytes);
  // MSRC-12 is read by core itself, so it opens even where no plugin is loaded.
  if (isMsrc12Csv(path)) return readMsrc12(path);
  if (const CaptureOpenerHook& hook = captureOpenerHook()) {
    if (auto opened = hook(path, cacheBytes)) return std::move(*opened);
  }
  std::error_code error;
  const Location here{.file = path.string()};
  if (!std::filesystem::exists(path, error)) {
    return Status(StatusCode::NotFound, "no such capture file or folder", here);
  }
  if (std::filesystem::is_directory(path, error)) {
    return Status(StatusCode::Unsupported,
                  "folder is not a capture: it has no capture.json and no importer reads it", here);
  }
  return Status(StatusCode::Unsupported, "no importer reads this kind of file", here);
}

}  // namespace segue
