#include "record/reader.hpp"

#include <cerrno>
#include <cstring>

#include "base/error.hpp"
#include "base/os_file.hpp"
#include "record/crc32c.hpp"

namespace steadyhand::record {

Reader::Reader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) {
    throw Error(SH_ERROR_IO, "cannot open recording '" + path + "': " + std::strerror(errno));
  }
  read_preamble();
}

Reader::Reader(std::FILE* adopt, const std::string& name) : path_(name), file_(adopt) {
  if (!file_) throw Error(SH_ERROR_IO, "cannot read recording '" + name + "'");
  read_preamble();
}

void Reader::read_preamble() {
  const std::string& path = path_;
  uint8_t pre[kPreambleSize];
  size_t n = std::fread(pre, 1, sizeof(pre), file_);
  auto fail = [&](const std::string& why) {
    std::fclose(file_);
    file_ = nullptr;
    throw Error(SH_ERROR_FORMAT, "recording '" + path + "': " + why);
  };
  if (n < 8 || std::memcmp(pre, kMagic, 8) != 0) {
    fail("not a steadyhand recording (no \"SHREC\" magic at byte 0)");
  }
  if (n < kPreambleSize) fail("file header cut off (" + std::to_string(n) + " of 16 bytes)");
  if (get_u32(pre + 12) != crc32c(pre, 12)) fail("file header damaged (CRC mismatch at byte 8)");
  version_ = get_u32(pre + 8);
  if (version_ > kFormatVersion) {
    fail("format version " + std::to_string(version_) + " is newer than this library reads (" +
         std::to_string(kFormatVersion) + "); use a newer steadyhand");
  }
  if (version_ == 0) fail("format version 0 is not valid");
  base_ = kPreambleSize;
}

Reader::~Reader() {
  if (file_) std::fclose(file_);
}

size_t Reader::fill(size_t n) {
  size_t avail = buf_.size() - start_;
  if (avail >= n || eof_) return avail;
  // Compact, then read in chunks of at least 64 kB.
  if (start_ > 0) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(start_));
    base_ += start_;
    start_ = 0;
  }
  while (buf_.size() < n && !eof_) {
    size_t want = std::max<size_t>(n - buf_.size(), 65536);
    size_t at = buf_.size();
    buf_.resize(at + want);
    size_t got = std::fread(buf_.data() + at, 1, want, file_);
    buf_.resize(at + got);
    if (got < want) {
      if (std::ferror(file_)) {
        throw Error(SH_ERROR_IO,
                    "read error in recording '" + path_ + "': " + std::strerror(errno));
      }
      eof_ = true;
    }
  }
  return buf_.size() - start_;
}

size_t Reader::intact_at(size_t i, size_t avail, const char** why) {
  // i and avail are relative to start_.
  const uint8_t* p = buf_.data() + start_ + i;
  size_t left = avail - i;
  if (left < kRecordHeaderSize) {
    *why = "incomplete record header";
    return 0;
  }
  if (get_u32(p) != kSync) {
    *why = "no record sync word";
    return 0;
  }
  uint32_t len = get_u32(p + 4);
  if (len > kMaxPayload) {
    *why = "impossible record length";
    return 0;
  }
  if (left < kRecordHeaderSize + len) {
    *why = "record extends past the end of the file";
    return 0;
  }
  uint32_t crc = crc32c(p + 4, 8);
  crc = crc32c(p + kRecordHeaderSize, len, crc);
  if (crc != get_u32(p + 12)) {
    *why = "CRC mismatch";
    return 0;
  }
  return kRecordHeaderSize + len;
}

bool Reader::next(Record& out) {
  if (!file_) return false;
  size_t avail = fill(kRecordHeaderSize);
  if (avail == 0) return false;
  // Make the whole record available if its header claims a plausible length.
  auto want_for = [&](size_t i) -> size_t {
    const uint8_t* p = buf_.data() + start_ + i;
    if (avail - i >= 8 && get_u32(p) == kSync) {
      uint32_t len = get_u32(p + 4);
      if (len <= kMaxPayload) return i + kRecordHeaderSize + len;
    }
    return i + kRecordHeaderSize;
  };
  avail = fill(want_for(0));
  const char* why = "";
  size_t size = intact_at(0, avail, &why);
  if (size == 0) {
    // Damage: scan forward for the next intact record.
    const char* first_why = why;
    size_t i = 1;
    for (;; ++i) {
      avail = fill(i + kRecordHeaderSize);
      if (i >= avail) break;
      const uint8_t* p = buf_.data() + start_ + i;
      if (avail - i >= 4 && get_u32(p) != kSync) continue;
      avail = fill(want_for(i));
      size = intact_at(i, avail, &why);
      if (size) break;
    }
    ReadIssue issue;
    issue.offset = base_ + start_;
    issue.length = std::min(i, avail);
    issue.at_end = size == 0;
    issue.message = first_why;
    issues_.push_back(issue);
    start_ += issue.length;
    if (size == 0) {
      start_ = buf_.size();
      return false;
    }
  }
  const uint8_t* p = buf_.data() + start_;
  out.type = get_u16(p + 8);
  out.offset = base_ + start_;
  out.payload.assign(p + kRecordHeaderSize, p + size);
  start_ += size;
  return true;
}

std::string Reader::describe(const ReadIssue& issue) {
  if (issue.at_end) {
    return "damaged or incomplete data at byte " + std::to_string(issue.offset) + " (" +
           issue.message + "): the last " + std::to_string(issue.length) +
           " bytes of the file hold no complete record (an interrupted recording?)";
  }
  return "corrupt record at byte " + std::to_string(issue.offset) + " (" + issue.message +
         "): " + std::to_string(issue.length) + " bytes skipped to the next intact record";
}

namespace {
ReadAll read_everything(Reader& r) {
  ReadAll all;
  all.version = r.version();
  Record rec;
  while (r.next(rec)) all.records.push_back(std::move(rec));
  all.issues = r.issues();
  return all;
}
}  // namespace

ReadAll read_all(const std::string& path) {
  Reader r(path);
  return read_everything(r);
}

ReadAll read_all(const std::vector<uint8_t>& bytes) {
  std::FILE* f = os::open_memory(bytes.data(), bytes.size());
  Reader r(f, "(memory)");
  return read_everything(r);
}

}  // namespace steadyhand::record
