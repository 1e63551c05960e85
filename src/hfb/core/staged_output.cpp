#include "hfb/core/staged_output.hpp"

#include <algorithm>
#include <string>
#include <system_error>
#include <unistd.h>

#include "hfb/core/error.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

// A sibling path unique to this process: "<name>.tmp-<pid>-<n>".
fs::path staging_path_for(const fs::path& target) {
  static int counter = 0;
  fs::path absolute = fs::absolute(target).lexically_normal();
  if (!absolute.has_filename()) absolute = absolute.parent_path();
  const std::string name = absolute.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                           "-" + std::to_string(counter++);
  return absolute.parent_path() / name;
}

// Refuses targets that would overwrite (or delete, for folders) one of the inputs.
void check_not_an_input(const fs::path& target, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  const fs::path t = fs::weakly_canonical(target, ec);
  for (const fs::path& input : inputs) {
    const fs::path i = fs::weakly_canonical(input, ec);
    const auto [end, _] = std::mismatch(t.begin(), t.end(), i.begin(), i.end());
    if (end == t.end()) {
      throw UsageError("output '" + target.string() + "' would overwrite the input '" +
                       input.string() + "'; choose another output path");
    }
  }
}

void ensure_parent_exists(const fs::path& path) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) {
    throw IoError("cannot create folder '" + path.parent_path().string() + "': " + ec.message());
  }
}

// Moves `staging` onto `target`, replacing what was there.
void replace(const fs::path& staging, const fs::path& target) {
  std::error_code ec;
  if (fs::is_directory(target, ec)) {
    const fs::path old = staging_path_for(target);
    fs::rename(target, old, ec);
    if (!ec) fs::rename(staging, target, ec);
    if (!ec) fs::remove_all(old, ec);
  } else {
    fs::rename(staging, target, ec);
  }
  if (ec) {
    throw IoError("cannot move '" + staging.string() + "' to '" + target.string() +
                  "': " + ec.message());
  }
}

}  // namespace

StagedDirectory::StagedDirectory(fs::path target, const std::vector<fs::path>& protected_inputs)
    : target_(std::move(target)), staging_(staging_path_for(target_)) {
  check_not_an_input(target_, protected_inputs);
  ensure_parent_exists(staging_);
  std::error_code ec;
  fs::create_directories(staging_, ec);
  if (ec) throw IoError("cannot create folder '" + staging_.string() + "': " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDirectory::commit() {
  replace(staging_, target_);
  committed_ = true;
}

StagedFile::StagedFile(fs::path target, const std::vector<fs::path>& protected_inputs)
    : target_(std::move(target)), staging_(staging_path_for(target_)) {
  check_not_an_input(target_, protected_inputs);
  ensure_parent_exists(staging_);
  // Keep the extension so that writers that dispatch on it still work.
  staging_ += target_.extension();
}

StagedFile::~StagedFile() {
  if (committed_) return;
  std::error_code ec;
  fs::remove(staging_, ec);
}

void StagedFile::commit() {
  if (fs::is_directory(target_)) {
    throw IoError("cannot write '" + target_.string() + "': it is a folder");
  }
  replace(staging_, target_);
  committed_ = true;
}

}  // namespace hfb
