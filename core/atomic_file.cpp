#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "core/errors.hpp"

namespace centrist::core {
namespace fs = std::filesystem;

namespace {

fs::path temporary_beside(const fs::path& target) {
  // pid + a per-process counter: concurrent writers never share a name.
  static std::atomic<unsigned> counter{0};
  fs::path tmp = target;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  return tmp;
}

void sync_file(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

void write_file_atomically(const fs::path& target, const std::function<void(std::ostream&)>& write) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(target, "output folder '" + folder.string() + "' does not exist");
  if (fs::is_directory(target, ec)) throw InputError(target, "output path is a folder");
  const fs::path tmp = temporary_beside(target);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) {
        throw InputError(target, std::string("cannot create output file (") + std::strerror(errno) + ")");
      }
      errno = 0;
      write(out);
      out.flush();
      if (out) out.close();  // close() flushes what is left and reports its errors
      if (!out) {
        // errno of the failing write(2)/close(2): ENOSPC, EFBIG (file size
        // limit), EDQUOT, EIO...
        const int err = errno;
        throw InputError(target, std::string("write failed (") + (err ? std::strerror(err) : "I/O error") +
                                     "; disk full or file size limit?)");
      }
    }
    sync_file(tmp);
    fs::rename(tmp, target, ec);
    if (ec) throw InputError(target, "cannot rename temporary file into place (" + ec.message() + ")");
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

void write_file_atomically(const fs::path& target, std::string_view bytes) {
  write_file_atomically(target, [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

}  // namespace centrist::core
