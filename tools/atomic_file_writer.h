// Writes a file so that its target is either left as it was or replaced by the complete new
// content: the bytes go to a temporary file in the target's directory, which is flushed,
// fsync'ed, checked for its size and only then renamed over the target. A reader (or the next
// tool in a pipeline) never sees a partial file, and writing a file onto itself (an in-place
// `optimize m.obj m.obj`) cannot lose it.
//
// Test-only failure injection: QMS_TEST_FAIL_WRITE_AFTER_BYTES=N makes every write fail with
// ENOSPC once N bytes of a file were written, so tests can provoke a full disk without
// mounting one. It is read here and nowhere else; it has no use outside the tests.
#ifndef QMS_TOOLS_ATOMIC_FILE_WRITER_H
#define QMS_TOOLS_ATOMIC_FILE_WRITER_H

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace qms_tools {

// "cannot write 'FILE': REASON", with the strerror() text of the failing call.
struct Write_error : std::runtime_error
{
  Write_error(const std::string& file, const std::string& reason)
    : std::runtime_error("cannot write '" + file + "': " + reason) {}
};

namespace atomic_file_writer_internal {

// The temporary file being written, for a signal handler that ends the process at once
// (remove_temporary_file_in_progress()): a fixed buffer and a flag, both safe to read there.
inline char* temporary_path_buffer()
{
  static char buffer[4096];
  return buffer;
}
inline volatile std::sig_atomic_t& temporary_path_set()
{
  static volatile std::sig_atomic_t set = 0;
  return set;
}

inline std::size_t injected_failure_after_bytes()
{
  const char* s = std::getenv("QMS_TEST_FAIL_WRITE_AFTER_BYTES");
  if(!s || !*s) return (std::numeric_limits<std::size_t>::max)();
  char* end = nullptr;
  const unsigned long long n = std::strtoull(s, &end, 10);
  return (end && *end == '\0') ? std::size_t(n) : (std::numeric_limits<std::size_t>::max)();
}

// An output buffer on a file descriptor that remembers the first failing write's errno and
// counts the bytes that reached the file.
class Fd_streambuf : public std::streambuf
{
public:
  explicit Fd_streambuf(int fd) : fd_(fd), buffer_(1 << 16), fail_after_(injected_failure_after_bytes())
  {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  std::size_t bytes_written() const { return written_; }
  int error() const { return error_; }
  bool flush_all() { return sync() == 0; }

protected:
  int_type overflow(int_type c) override
  {
    if(!drain()) return traits_type::eof();
    if(!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

private:
  bool drain()
  {
    if(error_ != 0) return false;
    const char* p = pbase();
    std::size_t n = std::size_t(pptr() - pbase());
    while(n > 0) {
      std::size_t chunk = n;
      if(written_ >= fail_after_) { error_ = ENOSPC; return false; } // (test-only, see above)
      if(chunk > fail_after_ - written_) chunk = fail_after_ - written_;
      const ssize_t w = ::write(fd_, p, chunk);
      if(w < 0) {
        if(errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      p += w;
      n -= std::size_t(w);
      written_ += std::size_t(w);
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return true;
  }

  int fd_;
  std::vector<char> buffer_;
  std::size_t written_ = 0, fail_after_;
  int error_ = 0;
};

inline std::string directory_of(const std::string& path)
{
  const std::string::size_type slash = path.rfind('/');
  if(slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

inline std::string name_of(const std::string& path)
{
  const std::string::size_type slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

} // namespace atomic_file_writer_internal

// Removes the temporary file a writer is filling, if any; only async-signal-safe calls, for
// a handler that then _exit()s (the target stays as it was).
inline void remove_temporary_file_in_progress()
{
  if(atomic_file_writer_internal::temporary_path_set())
    ::unlink(atomic_file_writer_internal::temporary_path_buffer());
}

// Throws Write_error if `target` cannot be written because its directory is missing or not a
// directory: checked before a long run, so that it fails at once rather than at the end.
inline void check_target_directory(const std::string& target)
{
  const std::string dir = atomic_file_writer_internal::directory_of(target);
  struct stat st;
  if(::stat(dir.c_str(), &st) != 0) throw Write_error(target, std::strerror(errno));
  if(!S_ISDIR(st.st_mode)) throw Write_error(target, std::strerror(ENOTDIR));
}

// One file: stream() is written, then commit() puts it in place; without commit() (an
// exception, an early return) the temporary file is removed and the target left alone.
class Atomic_file_writer
{
public:
  explicit Atomic_file_writer(const std::string& target) : target_(target)
  {
    using namespace atomic_file_writer_internal;
    // A symbolic link stays one: the file it points to is replaced.
    std::string path = target;
    char resolved[4096];
    for(int hops = 0; hops < 40; ++hops) {
      const ssize_t n = ::readlink(path.c_str(), resolved, sizeof resolved - 1);
      if(n < 0) break;
      resolved[n] = '\0';
      path = (resolved[0] == '/' || path.find('/') == std::string::npos) ? std::string(resolved)
                                                                          : directory_of(path) + "/" + resolved;
    }
    final_ = path;
    const std::string base = directory_of(final_) + "/." + name_of(final_) + ".tmp" + std::to_string(::getpid());
    for(unsigned k = 0;; ++k) {
      temporary_ = base + "." + std::to_string(k);
      if(temporary_.size() >= 4096) throw Write_error(target_, std::strerror(ENAMETOOLONG));
      std::strcpy(temporary_path_buffer(), temporary_.c_str());
      temporary_path_set() = 1;
      // 0666 less the umask, as a plain open() would create the target.
      fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if(fd_ >= 0) break;
      const int e = errno;
      temporary_path_set() = 0;
      if(e != EEXIST || k > 1000) throw Write_error(target_, std::strerror(e));
    }
    buffer_.reset(new Fd_streambuf(fd_));
    stream_.reset(new std::ostream(buffer_.get()));
  }
  Atomic_file_writer(const Atomic_file_writer&) = delete;
  Atomic_file_writer& operator=(const Atomic_file_writer&) = delete;
  ~Atomic_file_writer() { discard(); }

  std::ostream& stream() { return *stream_; }

  // `ok`: whether the caller's writer reported success. Throws Write_error (the temporary file
  // removed) unless every byte reached the disk and the file replaced the target.
  void commit(bool ok = true)
  {
    std::ostream& os = *stream_;
    os.flush();
    if(!buffer_->flush_all() || !os || !ok) fail(buffer_->error() ? std::strerror(buffer_->error()) : "the writer failed");
    if(::fsync(fd_) != 0) fail(std::strerror(errno));
    struct stat st;
    if(::fstat(fd_, &st) != 0) fail(std::strerror(errno));
    if(std::size_t(st.st_size) != buffer_->bytes_written())
      fail("the file has " + std::to_string(st.st_size) + " bytes, " + std::to_string(buffer_->bytes_written()) +
           " were written");
    // An existing target keeps its permissions.
    struct stat old;
    if(::stat(final_.c_str(), &old) == 0) (void)::fchmod(fd_, old.st_mode & 07777);
    const int fd = fd_;
    fd_ = -1;
    if(::close(fd) != 0) fail(std::strerror(errno));
    if(::rename(temporary_.c_str(), final_.c_str()) != 0) fail(std::strerror(errno));
    atomic_file_writer_internal::temporary_path_set() = 0;
    committed_ = true;
    // The new name on disk too (the content already is); a failure here loses nothing written.
    const int dir = ::open(atomic_file_writer_internal::directory_of(final_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if(dir >= 0) {
      (void)::fsync(dir);
      ::close(dir);
    }
  }

private:
  [[noreturn]] void fail(const std::string& reason)
  {
    discard();
    throw Write_error(target_, reason);
  }
  void discard()
  {
    if(fd_ >= 0) {
      ::close(fd_);
      fd_ = -1;
    }
    if(!committed_ && !temporary_.empty()) {
      ::unlink(temporary_.c_str());
      atomic_file_writer_internal::temporary_path_set() = 0;
      temporary_.clear();
    }
  }

  std::string target_, final_, temporary_;
  int fd_ = -1;
  bool committed_ = false;
  std::unique_ptr<atomic_file_writer_internal::Fd_streambuf> buffer_;
  std::unique_ptr<std::ostream> stream_;
};

// Writes `target` with `write(std::ostream&) -> bool` through an Atomic_file_writer.
template <class Write>
void write_file_atomically(const std::string& target, const Write& write)
{
  Atomic_file_writer w(target);
  const bool ok = write(w.stream());
  w.commit(ok);
}

} // namespace qms_tools

#endif
