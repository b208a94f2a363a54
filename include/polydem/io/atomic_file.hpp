#pragma once
// Atomic file output: everything is written to a temporary file in the target's
// directory, which replaces the target only on commit(). A file never
// committed is removed, so an error (a full disk, a file size limit) leaves no
// partial output behind and the earlier target untouched.
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

namespace polydem {

namespace detail {
class FdStreamBuf;
}

class AtomicFile {
 public:
  /// Creates the (empty) temporary file next to `target`. Throws
  /// std::invalid_argument naming the directory if it cannot be created there.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  ///< removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& target() const { return target_; }
  /// Where to write (by stream() or by any other writer that takes a file name).
  const std::filesystem::path& temp_path() const { return temp_; }
  /// A binary output stream on the temporary file (opened on first use). The
  /// first failed write puts it in the bad state; close() reports it.
  std::ostream& stream();
  /// Flushes and closes the stream, then flushes the temporary file to the
  /// disk (fsync). Throws std::runtime_error "cannot write 'TARGET': REASON"
  /// (e.g. "No space left on device", "File too large") on any failure; the
  /// target is not touched. Several files can be closed before any is
  /// committed, so that one failure replaces none of them.
  void close();
  /// close(), then renames the temporary file onto the target. Throws
  /// std::runtime_error on a write or rename failure (the temporary file is
  /// then removed by the destructor).
  void commit();
  bool committed() const { return committed_; }

 private:
  std::filesystem::path target_, temp_;
  std::unique_ptr<detail::FdStreamBuf> buf_;
  std::unique_ptr<std::ostream> out_;
  bool closed_ = false, committed_ = false;
};

}  // namespace polydem
