#pragma once
// Whole-file writes that appear complete or not at all: a temporary file beside the target,
// every write and the close checked, flushed to disk, then renamed over it (and the folder
// flushed, so that the rename survives a power cut). Failures name the file; the old file stays
// as it was. Every writer of Segue goes through here.

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "segue/util/Status.h"

namespace segue {

// A file written piece by piece (append), or by a library that takes a path (write
// temporary() yourself, then commit). Dropped without a successful commit(), the temporary is
// removed and the target left as it was.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::filesystem::path target);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  const std::filesystem::path& target() const { return target_; }
  // ".<stem>.tmp-<pid>-<n><extension>" beside the target: same file system, so the rename is
  // atomic.
  const std::filesystem::path& temporary() const { return temporary_; }

  // Appends; the first failure (a full disk, a quota, a file-size limit) is kept and returned
  // by every later call and by commit().
  Status append(std::string_view bytes);
  // Flushes the temporary (written by append() or by someone else) to disk, closes it, renames
  // it over the target and flushes the folder. Refuses an empty temporary written by someone
  // else when `allowEmpty` is false (a library that failed silently).
  Status commit(bool allowEmpty = true);
  // commit() in two steps, for several files that must all be replaced or none: finish() every
  // one (flushed and closed, nothing renamed yet), then commit() each.
  Status finish(bool allowEmpty = true);

 private:
  Status openIfNeeded();

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  int descriptor_ = -1;
  Status failure_ = Status::ok();
  bool finished_ = false;
  bool committed_ = false;
};

Status writeFileAtomically(const std::filesystem::path& file, std::string_view content);

// Removes what writers killed before they finished left in `folder`: entries named `prefix`
// followed by "<pid>-", of a process that no longer runs, untouched for a minute (so a writer in
// another PID namespace that shares the folder is not disturbed). Returns how many went. Writers
// call it for their own target's temporaries before they start.
int removeStaleTemporaries(const std::filesystem::path& folder, const std::string& prefix);

// Writes several files so that either all of them are replaced or none is: every temporary
// file is written first, then all are renamed.
struct PendingFile {
  std::filesystem::path file;
  std::string content;
};
Status writeFilesAtomically(std::span<const PendingFile> files);

}  // namespace segue
