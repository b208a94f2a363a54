#pragma once
// Atomic file output: everything is written to a temporary file in the target's
// directory, which replaces the target only on commit(). A file never
// committed is removed, so an error leaves no partial output behind.
#include <filesystem>
#include <fstream>
#include <string>

namespace polydem {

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
  /// A binary output stream on the temporary file (opened on first use).
  std::ofstream& stream();
  /// Closes the stream, checks it, and renames the temporary file onto the
  /// target. Throws std::runtime_error on a write or rename failure (the
  /// temporary file is then removed).
  void commit();
  bool committed() const { return committed_; }

 private:
  std::filesystem::path target_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace polydem
