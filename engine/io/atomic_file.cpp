#include "engine/io/atomic_file.h"

#include "engine/core/error.h"
#include "engine/io/mesh_io.h"

#include <cerrno>
#include <cstring>
#include <functional>
#include <system_error>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace evenmesh::detail {
namespace {

std::string errno_text(int error) { return std::error_code(error, std::generic_category()).message(); }

}  // namespace

AtomicOutputFile::AtomicOutputFile(std::filesystem::path path)
    : path_(std::move(path)), buffer_(std::make_unique_for_overwrite<char[]>(kBufferSize)) {
  const std::filesystem::path name = path_.filename();
  if (name.empty() || name == "." || name == "..") fail("not a file name");
  const std::filesystem::path folder = path_.parent_path();
  // Exclusive creation makes the name unique even between threads of this process and stale temporaries
  // of a crashed one; starting from the thread id keeps the number of retries small.
  std::string prefix(1, '.');  // built piecewise: "." + std::string trips a GCC 12 -Wrestrict false positive
  prefix += name.string();
  prefix += ".tmp-";
  prefix += std::to_string(::getpid());
  prefix += '-';
  std::size_t n = std::hash<std::thread::id>{}(std::this_thread::get_id()) % 1000000;
  constexpr int kMaxAttempts = 1000;
  for (int attempt = 0;; ++attempt, ++n) {
    temp_path_ = folder / (prefix + std::to_string(n));
    fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0) break;
    const int error = errno;
    if (error == EINTR) continue;
    if (error != EEXIST || attempt >= kMaxAttempts) {
      temp_path_.clear();
      fail("cannot create a temporary file in folder '" + (folder.empty() ? std::string(".") : folder.string()) +
           "': " + errno_text(error));
    }
  }
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) discard();
}

void AtomicOutputFile::discard() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (!temp_path_.empty()) {
    ::unlink(temp_path_.c_str());
    temp_path_.clear();
  }
}

void AtomicOutputFile::fail(const std::string& message) const { throw IoError(path_.string() + ": " + message); }

void AtomicOutputFile::write_fully(const char* data, std::size_t size) {
  while (size > 0) {
    const ::ssize_t written = ::write(fd_, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      fail("write failed: " + errno_text(errno));
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
}

void AtomicOutputFile::flush() {
  write_fully(buffer_.get(), used_);
  used_ = 0;
}

void AtomicOutputFile::write(std::string_view bytes) {
  if (bytes.empty()) return;  // a default string_view has a null data(), which memcpy must not see
  if (bytes.size() <= kBufferSize - used_) {
    std::memcpy(buffer_.get() + used_, bytes.data(), bytes.size());
    used_ += bytes.size();
    return;
  }
  flush();
  write_fully(bytes.data(), bytes.size());
}

void AtomicOutputFile::commit() {
  if (committed_ || fd_ < 0) fail("internal: commit called twice");
  flush();
  // Without the sync a crash soon after the rename could leave an empty file under the final name.
  if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS) fail("fsync failed: " + errno_text(errno));
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("close failed: " + errno_text(errno));
  std::error_code ec;
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) fail("cannot rename the temporary file into place: " + ec.message());
  temp_path_.clear();
  committed_ = true;
}

}  // namespace evenmesh::detail

namespace evenmesh {

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  detail::AtomicOutputFile out(path);
  out.write(bytes);
  out.commit();
}

}  // namespace evenmesh
