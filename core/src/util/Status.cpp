#include "segue/util/Status.h"

namespace segue {

const char* toString(StatusCode code) {
  switch (code) {
    case StatusCode::Ok:
      return "ok";
    case StatusCode::NotFound:
      return "not found";
    case StatusCode::Malformed:
      return "malformed";
    case StatusCode::Truncated:
      return "truncated";
    case StatusCode::Unsupported:
      return "unsupported";
    case StatusCode::IoError:
      return "I/O error";
    case StatusCode::InvalidArgument:
      return "invalid argument";
    case StatusCode::Cancelled:
      return "cancelled";
    case StatusCode::Internal:
      return "internal error";
  }
  return "unknown";
}

std::string Status::describe() const {
  if (isOk()) return "ok";
  std::string text;
  auto append = [&text](const std::string& part) {
    if (!text.empty()) text += ", ";
    text += part;
  };
  if (!where_.file.empty()) append(where_.file);
  if (where_.line >= 0) append("line " + std::to_string(where_.line));
  if (where_.frame >= 0) append("frame " + std::to_string(where_.frame));
  if (!where_.field.empty()) append(where_.field);
  if (!text.empty()) text += ": ";
  text += toString(code_);
  if (!message_.empty()) text += ": " + message_;
  return text;
}

Status& Status::within(const Location& outer) {
  if (where_.file.empty()) where_.file = outer.file;
  if (where_.line < 0) where_.line = outer.line;
  if (where_.frame < 0) where_.frame = outer.frame;
  if (where_.field.empty()) where_.field = outer.field;
  return *this;
}

}  // namespace segue
