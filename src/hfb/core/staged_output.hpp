// Outputs are written to a temporary sibling of their target and renamed into place at the
// end, so an interrupted run never leaves half-written results behind.
#pragma once

#include <filesystem>
#include <vector>

namespace hfb {

/// A folder written under a temporary name beside `target` and moved onto `target` by
/// commit(). Destroying it without commit() removes the temporary folder.
class StagedDirectory {
 public:
  /// Throws IoError when the temporary folder cannot be created, and UsageError when
  /// `target` is one of `protected_inputs` or contains one of them.
  explicit StagedDirectory(std::filesystem::path target,
                           const std::vector<std::filesystem::path>& protected_inputs = {});
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  ~StagedDirectory();

  /// Where to write now.
  [[nodiscard]] const std::filesystem::path& path() const { return staging_; }
  /// Replaces `target` with the staged folder. Throws IoError on failure.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

/// The same for a single file: write to path(), then commit().
class StagedFile {
 public:
  explicit StagedFile(std::filesystem::path target,
                      const std::vector<std::filesystem::path>& protected_inputs = {});
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile();

  [[nodiscard]] const std::filesystem::path& path() const { return staging_; }
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace hfb
