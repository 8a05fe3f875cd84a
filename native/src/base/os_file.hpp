// The few file-system calls that differ between POSIX and Windows: the recorder's durable
// writes, replacing a file (calibration), creating a directory (the tools). Descriptors are
// C runtime descriptors on both (POSIX open(2); Windows _open, binary mode). Errors: the call
// returns its failure value and errno says why (std::strerror names it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace steadyhand::os {

/// Creates or truncates `path` for writing, not inherited by child processes: >= 0, or -1.
int create_for_write(const std::string& path) noexcept;
/// Writes up to n bytes: the number written, or -1.
long write_some(int fd, const void* data, size_t n) noexcept;
/// Cuts the file to `size` bytes: true on success.
bool truncate_to(int fd, uint64_t size) noexcept;
/// Forces written data to the disk (fdatasync; Windows: _commit, i.e. FlushFileBuffers).
void sync_data(int fd) noexcept;
void close_fd(int fd) noexcept;
/// Renames `from` to `to`, replacing `to` if it exists (Windows' rename refuses that).
bool replace_file(const std::string& from, const std::string& to) noexcept;
/// A read-only stream over `size` bytes (fmemopen; Windows: a temporary file deleted on close,
/// in %TEMP%, holding a copy). nullptr on failure. Close it with std::fclose.
std::FILE* open_memory(const void* data, size_t size) noexcept;
/// Creates one directory (0755 where modes exist); true if it exists afterwards.
bool make_directory(const std::string& path) noexcept;

}  // namespace steadyhand::os
