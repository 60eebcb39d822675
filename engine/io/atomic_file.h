#pragma once
// Internal: a buffered output file that becomes visible under its final name only when commit() succeeds.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace evenmesh::detail {

/// The constructor creates a temporary file ".<name>.tmp-<pid>-<n>" in the destination folder (exclusive
/// creation, so concurrent writers never share one). commit() flushes, fsyncs, closes and renames it onto
/// the destination. Destroying the object without a successful commit removes the temporary file, so an
/// exception thrown while writing leaves neither a partial file nor a changed destination. Every failure
/// throws IoError naming the destination path.
class AtomicOutputFile {
 public:
  /// The largest n that reserve() accepts.
  static constexpr std::size_t kBufferSize = std::size_t{1} << 20;

  explicit AtomicOutputFile(std::filesystem::path path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  /// A pointer to at least n (<= kBufferSize) writable bytes; call advance() with the number used.
  char* reserve(std::size_t n) {
    if (kBufferSize - used_ < n) flush();
    return buffer_.get() + used_;
  }
  void advance(std::size_t n) { used_ += n; }
  void write(std::string_view bytes);

  /// Flushes, syncs and renames the temporary file onto the destination. Call once, last.
  void commit();

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  /// Throws IoError "<path>: <message>".
  [[noreturn]] void fail(const std::string& message) const;

 private:
  void flush();
  void write_fully(const char* data, std::size_t size);
  void discard() noexcept;

  std::filesystem::path path_;
  std::filesystem::path temp_path_;
  int fd_ = -1;
  std::unique_ptr<char[]> buffer_;
  std::size_t used_ = 0;
  bool committed_ = false;
};

}  // namespace evenmesh::detail
