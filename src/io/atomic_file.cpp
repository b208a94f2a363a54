#include "polydem/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <streambuf>
#include <vector>

namespace polydem {

namespace detail {

/// A buffered output stream buffer on a file descriptor that keeps the errno
/// of the first failed write (std::ofstream loses it).
class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd) : fd_(fd), buffer_(1 << 16) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  ~FdStreamBuf() override {
    if (fd_ >= 0) ::close(fd_);
  }
  int error() const { return error_; }
  /// Flushes, syncs and closes; false (with error()) on any failure.
  bool finish() {
    const bool flushed = flush();
    if (flushed && ::fsync(fd_) != 0) error_ = errno;
    if (::close(fd_) != 0 && error_ == 0) error_ = errno;
    fd_ = -1;
    return flushed && error_ == 0;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!flush()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return flush() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n >= static_cast<std::streamsize>(buffer_.size())) {  // large blocks bypass the buffer
      if (!flush() || !write_all(s, static_cast<std::size_t>(n))) return 0;
      return n;
    }
    return std::streambuf::xsputn(s, n);
  }

 private:
  bool flush() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    const bool ok = write_all(pbase(), n);
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return ok;
  }
  bool write_all(const char* p, std::size_t n) {
    if (error_ != 0) return false;
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        error_ = w < 0 ? errno : EIO;
        return false;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }
  int fd_;
  int error_ = 0;
  std::vector<char> buffer_;
};

}  // namespace detail

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  if (target_.filename().empty()) throw std::invalid_argument("output '" + target_.string() + "': expected a file name");
  std::filesystem::path dir = target_.parent_path();
  if (dir.empty()) dir = ".";
  std::string pattern = (dir / ("." + target_.filename().string() + ".tmp.XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    throw std::invalid_argument("output '" + target_.string() + "': cannot create a file in directory '" +
                                dir.string() + "': " + std::strerror(errno));
  ::fchmod(fd, 0644);
  ::close(fd);
  temp_ = pattern;
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.reset();
    buf_.reset();  // closes the descriptor if close() was not reached
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

std::ostream& AtomicFile::stream() {
  if (closed_) throw std::logic_error("AtomicFile::stream() after close(): '" + target_.string() + "'");
  if (!out_) {
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) throw std::runtime_error("cannot write '" + target_.string() + "': " + std::strerror(errno));
    buf_ = std::make_unique<detail::FdStreamBuf>(fd);
    out_ = std::make_unique<std::ostream>(buf_.get());
  }
  return *out_;
}

void AtomicFile::close() {
  if (closed_) return;
  closed_ = true;
  int error = 0;
  if (out_) {
    out_->flush();
    const bool stream_ok = static_cast<bool>(*out_);
    if (!buf_->finish() || !stream_ok) error = buf_->error() != 0 ? buf_->error() : EIO;
    out_.reset();
    buf_.reset();
  } else {
    // Written by another writer through temp_path(): sync what it wrote.
    const int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) error = errno;
    else {
      if (::fsync(fd) != 0) error = errno;
      ::close(fd);
    }
  }
  if (error != 0) throw std::runtime_error("cannot write '" + target_.string() + "': " + std::strerror(error));
}

void AtomicFile::commit() {
  if (committed_) return;
  close();
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) throw std::runtime_error("cannot rename onto '" + target_.string() + "': " + ec.message());
  committed_ = true;
}

AtomicFile& AtomicFileSet::add(std::filesystem::path target) {
  files_.push_back(std::make_unique<AtomicFile>(std::move(target)));
  return *files_.back();
}

void AtomicFileSet::commit() {
  for (auto& f : files_) f->close();
  for (auto& f : files_) f->commit();
  files_.clear();
}

}  // namespace polydem
