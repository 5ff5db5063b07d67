#pragma once
// Files written whole or not at all: data goes to a hidden temporary file beside the target,
// which is renamed over the target on commit(). Destroyed without commit(), the temporary file
// is removed, so an error never leaves a partial file under the final name.
#include <filesystem>
#include <fstream>
#include <string>

namespace hexmpc::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes, checks for write errors, and renames into place. Throws OutputError.
  void commit();
  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return tmp_; }

 private:
  std::filesystem::path target_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Creates `dir` (and parents) or throws OutputError saying why.
void ensure_directory(const std::filesystem::path& dir);

}  // namespace hexmpc::io
