// An output folder that a run or a sweep owns: what it may write there is
// recorded in a manifest of its kind (runfiles::kRunManifest,
// sweep::kSweepManifest), one writer holds it at a time (flock on
// runfiles::kLockFile for the writer's lifetime), and nothing in it that the
// manifest does not list is removed or overwritten.
//
// The rules, checked before anything is simulated:
//   * `dir` is not empty, not `/`, not the home folder, and neither the
//     current folder nor one above it;
//   * a folder that exists is a folder, and is empty (our lock file aside),
//     or holds a manifest of this kind; a non-empty folder without one is
//     refused unless `force`;
//   * even with `force`, a name the writer would write that exists and is
//     not listed in this kind's manifest is refused (it is the user's);
//   * a folder another writer holds is refused at once, naming its pid and
//     host.
// Only the outputs listed in the earlier manifest of this kind are removed
// (prepare()); the new manifest lists what this writer may write, and
// seal() narrows it to what it did write.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace cddr::runner {

/// A folder refused by the rules above (an input error: exit 2).
struct FolderRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class FolderKind { Run, Sweep };

class OutputFolder {
 public:
  /// Checks `dir` by the rules above, creates it if needed and takes its
  /// lock. `outputs`: the top-level names this writer may write (files or
  /// folders; each also with ".part" while being written). Throws
  /// FolderRefused, or std::runtime_error when the folder cannot be made.
  OutputFolder(const std::string& dir, FolderKind kind, std::vector<std::string> outputs, bool force);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Removes the outputs the earlier manifest of this kind lists (and their
  /// ".part" files) and writes the manifest of this writer (every output).
  void prepare();
  /// Rewrites the manifest with the outputs that exist now.
  void seal();
  const std::string& dir() const { return m_dir; }

 private:
  std::string m_dir, m_manifest;
  FolderKind m_kind;
  std::vector<std::string> m_outputs, m_listed;  ///< listed: in the earlier manifest of this kind
  int m_lockFd = -1;
};

/// Adds to the manifest of kind `kind` in `dir` (when there is one) the
/// names of `outputs` that exist there now: for a writer that adds outputs
/// to another's folder (`cddr report` draws a run's plots into it).
void recordOutputs(const std::string& dir, FolderKind kind, const std::vector<std::string>& outputs);

/// Why `dir` cannot be an output folder by its place alone (empty, `/`, the
/// home folder, the current folder or one above it), or "" when it can.
std::string outFolderPlaceProblem(const std::string& dir);

}  // namespace cddr::runner
