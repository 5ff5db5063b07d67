#include "io/atomic_file.hpp"

#include <unistd.h>

#include "io/errors.hpp"

namespace hexmpc::io {

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)),
      tmp_(target_.parent_path() / ("." + target_.filename().string() + "." + std::to_string(::getpid()) + ".tmp")) {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw OutputError("cannot write " + tmp_.string() + " (is the directory writable?)");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw OutputError("writing " + tmp_.string() + " failed (disk full?)");
  out_.close();
  std::error_code ec;
  std::filesystem::rename(tmp_, target_, ec);
  if (ec) throw OutputError("cannot rename " + tmp_.string() + " to " + target_.string() + ": " + ec.message());
  committed_ = true;
}

void ensure_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) return;
  if (std::filesystem::exists(dir, ec)) throw OutputError(dir.string() + " exists and is not a directory");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create directory " + dir.string() + ": " + ec.message());
}

}  // namespace hexmpc::io
