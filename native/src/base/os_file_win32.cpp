// The C runtime's descriptors in binary mode; _commit is FlushFileBuffers underneath.
#include <windows.h>

#include <direct.h>
#include <fcntl.h>
#include <io.h>
#include <sys/stat.h>

#include <cerrno>
#include <climits>

#include "base/os_file.hpp"

namespace steadyhand::os {

int create_for_write(const std::string& path) noexcept {
  return ::_open(path.c_str(), _O_WRONLY | _O_CREAT | _O_TRUNC | _O_BINARY | _O_NOINHERIT,
                 _S_IREAD | _S_IWRITE);
}

long write_some(int fd, const void* data, size_t n) noexcept {
  const unsigned chunk = n > INT_MAX ? static_cast<unsigned>(INT_MAX) : static_cast<unsigned>(n);
  return static_cast<long>(::_write(fd, data, chunk));
}

bool truncate_to(int fd, uint64_t size) noexcept {
  return ::_chsize_s(fd, static_cast<long long>(size)) == 0;
}

void sync_data(int fd) noexcept { (void)::_commit(fd); }

void close_fd(int fd) noexcept { (void)::_close(fd); }

bool replace_file(const std::string& from, const std::string& to) noexcept {
  if (MoveFileExA(from.c_str(), to.c_str(), MOVEFILE_REPLACE_EXISTING | MOVEFILE_WRITE_THROUGH))
    return true;
  errno = EACCES;
  return false;
}

std::FILE* open_memory(const void* data, size_t size) noexcept {
  char dir[MAX_PATH + 1];
  char name[MAX_PATH + 1];
  DWORD n = GetTempPathA(sizeof dir, dir);
  if (n == 0 || n > sizeof dir || GetTempFileNameA(dir, "shm", 0, name) == 0) return nullptr;
  // _O_TEMPORARY: deleted when the last descriptor closes (also if the process dies).
  int fd = ::_open(name, _O_RDWR | _O_BINARY | _O_TEMPORARY | _O_NOINHERIT, _S_IREAD | _S_IWRITE);
  if (fd < 0) {
    DeleteFileA(name);
    return nullptr;
  }
  const auto* p = static_cast<const unsigned char*>(data);
  size_t done = 0;
  while (done < size) {
    long w = write_some(fd, p + done, size - done);
    if (w <= 0) {
      ::_close(fd);
      return nullptr;
    }
    done += static_cast<size_t>(w);
  }
  ::_lseeki64(fd, 0, SEEK_SET);
  std::FILE* f = ::_fdopen(fd, "rb");
  if (!f) ::_close(fd);
  return f;
}

bool make_directory(const std::string& path) noexcept {
  return ::_mkdir(path.c_str()) == 0 || errno == EEXIST;
}

}  // namespace steadyhand::os
