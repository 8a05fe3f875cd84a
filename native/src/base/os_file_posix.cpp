#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

#include "base/os_file.hpp"

namespace steadyhand::os {

int create_for_write(const std::string& path) noexcept {
  return ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
}

long write_some(int fd, const void* data, size_t n) noexcept {
  return static_cast<long>(::write(fd, data, n));
}

bool truncate_to(int fd, uint64_t size) noexcept {
  return ::ftruncate(fd, static_cast<off_t>(size)) == 0;
}

void sync_data(int fd) noexcept { (void)::fdatasync(fd); }

void close_fd(int fd) noexcept { (void)::close(fd); }

bool replace_file(const std::string& from, const std::string& to) noexcept {
  return std::rename(from.c_str(), to.c_str()) == 0;
}

std::FILE* open_memory(const void* data, size_t size) noexcept {
  // fmemopen needs a non-empty buffer; an empty one still reads as empty.
  static const unsigned char kEmpty = 0;
  void* p = size == 0 ? const_cast<unsigned char*>(&kEmpty) : const_cast<void*>(data);
  return fmemopen(p, size, "rb");
}

bool make_directory(const std::string& path) noexcept {
  return ::mkdir(path.c_str(), 0755) == 0 || errno == EEXIST;
}

}  // namespace steadyhand::os
