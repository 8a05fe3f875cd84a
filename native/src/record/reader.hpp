// Streaming reader of recordings: validates the preamble (rejecting other and future
// versions), then yields every intact record in file order. Damaged bytes (CRC mismatch,
// bad framing, a record cut off by a crash) are reported with their byte offset and skipped:
// the reader resynchronises on the next intact record. Nothing damaged is ever returned.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "record/format.hpp"

namespace steadyhand::record {

struct Record {
  uint16_t type = 0;
  uint64_t offset = 0;  ///< byte offset of the record header in the file
  std::vector<uint8_t> payload;
  std::string text() const { return std::string(payload.begin(), payload.end()); }
};

struct ReadIssue {
  uint64_t offset = 0;  ///< where the damage starts
  uint64_t length = 0;  ///< bytes skipped
  bool at_end = false;  ///< the file ends inside it (an interrupted recording)
  std::string message;
};

class Reader {
 public:
  /// Opens and checks the preamble. Throws Error(SH_ERROR_IO) if the file cannot be read,
  /// Error(SH_ERROR_FORMAT) if it is not a recording or has a version this build does not read.
  explicit Reader(const std::string& path);
  /// Reads from an open stream (e.g. fmemopen), which the reader closes; `name` is used in
  /// messages.
  Reader(std::FILE* adopt, const std::string& name);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  uint32_t version() const { return version_; }
  const std::string& path() const { return path_; }

  /// The next intact record; false at the end of the file. Damage met on the way is appended
  /// to issues() (and to the new_issues count) before the record after it is returned.
  /// Throws Error(SH_ERROR_IO) on a read error.
  bool next(Record& out);

  const std::vector<ReadIssue>& issues() const { return issues_; }
  /// "corrupt data at byte 1234 (CRC mismatch): 80 bytes skipped" for issue i.
  static std::string describe(const ReadIssue& issue);

 private:
  /// Makes at least `n` bytes from `pos_` available if the file has them; returns how many are.
  size_t fill(size_t n);
  /// Checks for an intact record at buffer index i (available bytes avail). 0 = no, else its
  /// total size. `why` gets the reason when no.
  size_t intact_at(size_t i, size_t avail, const char** why);
  void read_preamble();

  std::string path_;
  std::FILE* file_ = nullptr;
  uint32_t version_ = 0;
  std::vector<uint8_t> buf_;
  size_t start_ = 0;   ///< index in buf_ of the first unconsumed byte
  uint64_t base_ = 0;  ///< file offset of buf_[0]
  bool eof_ = false;
  std::vector<ReadIssue> issues_;
};

/// Reads a whole file: every intact record and the issues. Throws like Reader.
struct ReadAll {
  uint32_t version = 0;
  std::vector<Record> records;
  std::vector<ReadIssue> issues;
};
ReadAll read_all(const std::string& path);
/// The same from bytes in memory (tests, tools).
ReadAll read_all(const std::vector<uint8_t>& bytes);

}  // namespace steadyhand::record
