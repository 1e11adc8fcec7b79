#include "core/spill_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/errors.hpp"

namespace centrist::core {

SpillFile::SpillFile(const std::filesystem::path& directory) : directory_(directory) {
  std::string name = (directory / "centrist-spill-XXXXXX").string();
  fd_ = ::mkstemp(name.data());
  if (fd_ < 0) {
    throw InputError(directory, std::string("cannot create a temporary file (") + std::strerror(errno) +
                                    "); set TMPDIR to a writable folder with room for the job's data");
  }
  ::unlink(name.c_str());
}

SpillFile::~SpillFile() { ::close(fd_); }

std::uint64_t SpillFile::append(const void* data, std::uint64_t size) {
  const std::uint64_t start = size_;
  const char* p = static_cast<const char*>(data);
  std::uint64_t at = start;
  while (size > 0) {
    const ssize_t n = ::pwrite(fd_, p, size, static_cast<off_t>(at));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw InputError(directory_, std::string("cannot write a temporary file (") +
                                       (n < 0 ? std::strerror(errno) : "no progress") + ", " + std::to_string(at) +
                                       " bytes written); free disk space or set TMPDIR to another folder");
    }
    p += n;
    size -= static_cast<std::uint64_t>(n);
    at += static_cast<std::uint64_t>(n);
  }
  size_ = at;
  return start;
}

void SpillFile::read(std::uint64_t offset, void* data, std::uint64_t size) const {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::pread(fd_, p, size, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw InputError(directory_, "cannot read back a temporary file at byte " + std::to_string(offset) +
                                       " (truncated or I/O error)");
    }
    p += n;
    size -= static_cast<std::uint64_t>(n);
    offset += static_cast<std::uint64_t>(n);
  }
}

}  // namespace centrist::core
