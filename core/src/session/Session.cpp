#include "segue/session/Session.h"

namespace segue {

const ParameterValue* ParameterSet::find(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

double ParameterSet::getDouble(const std::string& key, double fallback) const {
  const ParameterValue* value = find(key);
  if (value == nullptr) return fallback;
  if (const auto* number = std::get_if<double>(value)) return *number;
  if (const auto* integer = std::get_if<std::int64_t>(value)) return static_cast<double>(*integer);
  return fallback;
}

std::int64_t ParameterSet::getInt(const std::string& key, std::int64_t fallback) const {
  const ParameterValue* value = find(key);
  const auto* integer = value == nullptr ? nullptr : std::get_if<std::int64_t>(value);
  return integer == nullptr ? fallback : *integer;
}

bool ParameterSet::getBool(const std::string& key, bool fallback) const {
  const ParameterValue* value = find(key);
  const auto* flag = value == nullptr ? nullptr : std::get_if<bool>(value);
  return flag == nullptr ? fallback : *flag;
}

std::string ParameterSet::getString(const std::string& key, const std::string& fallback) const {
  const ParameterValue* value = find(key);
  const auto* text = value == nullptr ? nullptr : std::get_if<std::string>(value);
  return text == nullptr ? fallback : *text;
}

std::vector<std::string> ParameterSet::getStrings(const std::string& key,
                                                  const std::vector<std::string>& fallback) const {
  const ParameterValue* value = find(key);
  const auto* list = value == nullptr ? nullptr : std::get_if<std::vector<std::string>>(value);
  return list == nullptr ? fallback : *list;
}

const SessionCapture* Session::findCapture(std::string_view name) const {
  for (const SessionCapture& entry : captures_) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

Status Session::addCapture(std::shared_ptr<Capture> capture, std::filesystem::path path) {
  if (!capture) return Status(StatusCode::InvalidArgument, "no capture given");
  if (path.empty()) {
    return Status(StatusCode::InvalidArgument,
                  "capture '" + capture->name() + "' needs the path it is stored at");
  }
  if (findCapture(capture->name()) != nullptr) {
    return Status(
        StatusCode::InvalidArgument,
        "session '" + name_ + "' already holds a capture named '" + capture->name() + "'");
  }
  captures_.push_back({capture->name(), std::move(path), std::move(capture)});
  return Status::ok();
}

std::filesystem::path Session::resolve(const std::filesystem::path& relative) const {
  if (relative.is_absolute()) return relative.lexically_normal();
  // A session not yet saved has no folder; its relative paths are taken from the current one.
  const std::filesystem::path base =
      filePath_.empty() ? std::filesystem::current_path() : filePath_.parent_path();
  return (base / relative).lexically_normal();
}

}  // namespace segue

namespace segue {

std::optional<std::filesystem::path> findSessionFile(const std::filesystem::path& path) {
  std::error_code error;
  if (std::filesystem::is_regular_file(path, error)) {
    const bool sessionName = path.extension() == ".json" && path.filename() != "capture.json";
    return sessionName ? std::optional(path) : std::nullopt;
  }
  if (!std::filesystem::is_directory(path, error)) return std::nullopt;
  for (const char* name : {"session.segue.json", "session.json"}) {
    if (std::filesystem::is_regular_file(path / name, error)) return path / name;
  }
  // Otherwise the folder's one "*.segue.json"; other JSON files (recipes) are not sessions.
  std::optional<std::filesystem::path> only;
  for (const auto& entry : std::filesystem::directory_iterator(path, error)) {
    const std::string name = entry.path().filename().string();
    const bool segueJson = name.size() > 11 && name.ends_with(".segue.json");
    if (!segueJson || !entry.is_regular_file(error)) continue;
    if (only) return std::nullopt;  // several: the path does not say which
    only = entry.path();
  }
  return only;
}

}  // namespace segue
