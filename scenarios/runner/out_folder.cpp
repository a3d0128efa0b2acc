// An output folder a run or a sweep owns; see out_folder.hpp.
#include "out_folder.hpp"

#include "run_files.hpp"
#include "sweep_table.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cddr::runner {
namespace {

namespace fs = std::filesystem;

const std::string& manifestName(FolderKind k) {
  return k == FolderKind::Run ? runfiles::kRunManifest : sweep::kSweepManifest;
}
const char* kindWord(FolderKind k) { return k == FolderKind::Run ? "run" : "sweep"; }

/// The names a manifest at `path` lists when it is one of kind `kind`;
/// false when there is none or it is of another kind or unreadable.
bool readManifest(const fs::path& path, FolderKind kind, std::vector<std::string>& names) {
  std::ifstream is(path, std::ios::binary);
  if (!is) return false;
  std::ostringstream ss;
  ss << is.rdbuf();
  try {
    const auto j = nlohmann::json::parse(ss.str());
    if (j.at("kind").get<std::string>() != kindWord(kind)) return false;
    names = j.at("files").get<std::vector<std::string>>();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

void writeManifest(const fs::path& path, FolderKind kind, const std::vector<std::string>& names) {
  nlohmann::json j;
  j["kind"] = kindWord(kind);
  j["written_by"] = "cddr";
  j["files"] = names;
  const fs::path tmp = path.string() + ".part";
  {
    std::ofstream os(tmp, std::ios::binary);
    os << j.dump(2) << "\n";
    if (!os.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot write " + path.string() + ": " + ec.message());
}

bool isOurs(const std::string& name) {
  return name == runfiles::kLockFile || name == runfiles::kRunManifest || name == sweep::kSweepManifest ||
         name == runfiles::kRunManifest + ".part" || name == sweep::kSweepManifest + ".part";
}

/// "pid 123 on host h" from a lock file's text ("123 h\n").
std::string holder(int fd) {
  char buf[300] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::istringstream is(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0));
  long pid = 0;
  std::string host;
  if (!(is >> pid >> host)) return "another cddr process";
  return "cddr pid " + std::to_string(pid) + " on host " + host;
}

bool isAtOrAbove(const fs::path& a, const fs::path& b) {  // a is b or an ancestor of b
  auto ia = a.begin(), ib = b.begin();
  for (; ia != a.end(); ++ia, ++ib) {
    if (ia->empty()) continue;  // a trailing separator
    if (ib == b.end() || *ia != *ib) return false;
  }
  return true;
}

}  // namespace

std::string outFolderPlaceProblem(const std::string& dir) {
  if (dir.empty()) return "must not be empty";
  std::error_code ec;
  const fs::path abs = fs::weakly_canonical(fs::absolute(dir), ec);
  if (ec) return "cannot be resolved: " + ec.message();
  if (abs == abs.root_path()) return "must not be the root folder /";
  if (const char* home = std::getenv("HOME"); home && *home) {
    const fs::path h = fs::weakly_canonical(home, ec);
    if (!ec && abs == h) return "must not be the home folder " + h.string();
  }
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  if (!ec && isAtOrAbove(abs, cwd))
    return abs == cwd ? "must not be the current folder" : "must not be a folder above the current one (" +
                                                             abs.string() + ")";
  return "";
}

OutputFolder::OutputFolder(const std::string& dir, FolderKind kind, std::vector<std::string> outputs, bool force)
    : m_dir(dir), m_kind(kind), m_outputs(std::move(outputs)) {
  const std::string where = std::string("--out ") + (dir.empty() ? "\"\"" : dir);
  if (const std::string p = outFolderPlaceProblem(dir); !p.empty()) throw FolderRefused(where + ": " + p);
  const fs::path d(dir);
  m_manifest = (d / manifestName(kind)).string();
  std::error_code ec;
  if (fs::exists(d, ec) && !fs::is_directory(d, ec)) throw FolderRefused(where + ": exists and is not a folder");
  fs::create_directories(d, ec);
  if (ec) throw std::runtime_error(where + ": cannot create the folder: " + ec.message());

  const std::string lock = (d / runfiles::kLockFile).string();
  const bool hadLock = fs::exists(lock, ec);
  auto takeLock = [&] {
    m_lockFd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (m_lockFd < 0) throw FolderRefused(where + ": cannot write in the folder: " + std::strerror(errno));
    if (::flock(m_lockFd, LOCK_EX | LOCK_NB) != 0) {
      const std::string who = holder(m_lockFd);
      ::close(m_lockFd);
      m_lockFd = -1;
      throw FolderRefused(where + ": the folder is in use by " + who + "; wait for it to end or choose another --out");
    }
  };
  // A folder another writer holds is refused first, whatever it holds.
  if (hadLock) takeLock();
  try {
    const bool owned = readManifest(m_manifest, kind, m_listed);
    std::vector<std::string> foreign;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string name = e.path().filename().string();
      if (!isOurs(name)) foreign.push_back(name);
    }
    std::sort(foreign.begin(), foreign.end());
    if (!owned && !foreign.empty() && !force) {
      const FolderKind other = kind == FolderKind::Run ? FolderKind::Sweep : FolderKind::Run;
      std::vector<std::string> ignored;
      const bool otherKind = readManifest(d / manifestName(other), other, ignored);
      throw FolderRefused(where + ": the folder is not empty (it holds `" + foreign.front() + "`" +
                          (foreign.size() > 1 ? " and " + std::to_string(foreign.size() - 1) + " more" : "") + ") and " +
                          (otherKind ? std::string("holds a cddr ") + kindWord(other) + "'s outputs"
                                     : std::string("was not written by a cddr ") + kindWord(kind)) +
                          "; choose an empty or new folder, or give --force to write beside its files (nothing "
                          "of them is removed)");
    }
    // Never over a name this writer did not write before.
    for (const std::string& out : m_outputs)
      for (const std::string& name : {out, out + ".part"}) {
        const bool listed = std::find(m_listed.begin(), m_listed.end(), out) != m_listed.end();
        if (!listed && fs::exists(fs::symlink_status(d / name, ec)))
          throw FolderRefused(where + ": `" + (d / name).string() + "` is not a cddr " + kindWord(kind) +
                              "'s output (the folder's manifest does not list it) and would be overwritten; move "
                              "it away or choose another --out");
      }
    if (!hadLock) takeLock();
    const std::string me = std::to_string(::getpid()) + " " + sweep::hostName() + "\n";
    if (::ftruncate(m_lockFd, 0) != 0 || ::pwrite(m_lockFd, me.data(), me.size(), 0) < 0)
      throw std::runtime_error(where + ": cannot write " + lock + ": " + std::strerror(errno));
  } catch (...) {
    if (m_lockFd >= 0) ::close(m_lockFd);
    m_lockFd = -1;
    throw;
  }
}

OutputFolder::~OutputFolder() {
  if (m_lockFd >= 0) {
    // The holder's record goes with the lock (the file stays: a writer
    // waiting on it must not lock a file that is no longer the folder's).
    if (::ftruncate(m_lockFd, 0) != 0) {
    }
    ::close(m_lockFd);
  }
}

void OutputFolder::prepare() {
  const fs::path d(m_dir);
  std::error_code ec;
  for (const std::string& name : m_listed) {
    // Only names of this kind's outputs, whatever else a manifest says.
    if (std::find(m_outputs.begin(), m_outputs.end(), name) == m_outputs.end()) continue;
    fs::remove_all(d / name, ec);
    if (ec) throw std::runtime_error("cannot remove the earlier " + std::string(kindWord(m_kind)) + "'s " +
                                     (d / name).string() + ": " + ec.message());
    fs::remove(d / (name + ".part"), ec);
  }
  writeManifest(m_manifest, m_kind, m_outputs);
  m_listed = m_outputs;
}

void OutputFolder::seal() {
  const fs::path d(m_dir);
  std::vector<std::string> present;
  std::error_code ec;
  for (const std::string& name : m_outputs)
    if (fs::exists(fs::symlink_status(d / name, ec)) || fs::exists(fs::symlink_status(d / (name + ".part"), ec)))
      present.push_back(name);
  writeManifest(m_manifest, m_kind, present);
}

void recordOutputs(const std::string& dir, FolderKind kind, const std::vector<std::string>& outputs) {
  const fs::path manifest = fs::path(dir) / manifestName(kind);
  std::vector<std::string> listed;
  if (!readManifest(manifest, kind, listed)) return;
  std::error_code ec;
  bool added = false;
  for (const std::string& name : outputs)
    if (std::find(listed.begin(), listed.end(), name) == listed.end() &&
        fs::exists(fs::symlink_status(fs::path(dir) / name, ec))) {
      listed.push_back(name);
      added = true;
    }
  if (added) writeManifest(manifest, kind, listed);
}

}  // namespace cddr::runner
