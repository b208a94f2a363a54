#pragma once
// Atomic file output: everything is written to a temporary file in the target's
// directory, which replaces the target only on commit(). A file never
// committed is removed, so an error (a full disk, a file size limit) leaves no
// partial output behind and the earlier target untouched.
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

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

/// The outputs of one program run, replaced together: every file is written
/// in full and synced before any replaces its target, so a failed write (a
/// full disk, a file size limit) replaces none of them and leaves no
/// temporary file. polygen and polyshear write all their results through one.
class AtomicFileSet {
 public:
  AtomicFileSet() = default;
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;
  ~AtomicFileSet() = default;  ///< files not committed are removed (AtomicFile)

  /// Stages `target` (its temporary file is created now: a bad directory
  /// fails here, before any work, with AtomicFile's std::invalid_argument).
  /// The reference stays valid until the set is destroyed.
  AtomicFile& add(std::filesystem::path target);
  /// Closes every file (AtomicFile::close), then renames each onto its
  /// target, in the order added. Throws std::runtime_error naming the file on
  /// the first failure; a failed write throws before any target is replaced.
  /// The set is empty afterwards and can be used again.
  void commit();
  std::size_t size() const { return files_.size(); }

 private:
  std::vector<std::unique_ptr<AtomicFile>> files_;
};

}  // namespace polydem
