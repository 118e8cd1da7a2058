#include "files.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

namespace gapless::cli {

namespace {

std::string reason(int err) {
  switch (err) {
    case ELOOP:
      return "too many levels of symbolic links (a symlink loop?)";
    case ENOENT:
      return "no such file";
    case ENOTDIR:
      return "a part of the path is not a folder";
    case EACCES:
    case EPERM:
      return "permission denied";
    case ENOSPC:
      return "no space left on the disk";
    case EDQUOT:
      return "the disk quota is exceeded";
    case EROFS:
      return "the disk is read-only";
    case EISDIR:
      return "it is a folder";
    case ENAMETOOLONG:
      return "the name is too long";
    default:
      return std::strerror(err);
  }
}

std::string mb(double bytes) { return std::to_string(static_cast<long long>(bytes / 1048576)); }

std::string too_big(const std::string& path, double bytes) {
  return path + ": the file is " + mb(bytes) +
         " MB, over the 2048 MB limit of the command-line tool (it holds the file, the parsed "
         "trial and the fill's working copies in memory); split the trial into shorter parts";
}

// Binary bytes in the first chunk that cannot start a C3D (whose byte 2 is
// 0x50): no text reader will take the rest, so there is no point reading it.
bool hopeless_start(const std::string& b) {
  if (b.size() >= 2 && static_cast<unsigned char>(b[1]) == 0x50) return false;
  const std::size_t n = b.size() < 65536 ? b.size() : 65536;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(b[i]);
    if (c == 0 || (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v'))
      return true;
  }
  return false;
}

bool write_all(int fd, const std::string& data, int* err) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      *err = errno;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}


}  // namespace

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

bool is_dir(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string base_name(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  const std::size_t slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

std::string extension_of(const std::string& path) {
  const std::string name = base_name(path);
  const std::size_t dot = name.find_last_of('.');
  if (dot == std::string::npos || dot == 0) return "";
  return lower(name.substr(dot + 1));
}

bool read_input_bytes(const std::string& path, std::string* bytes, std::string* error,
                      int fifo_wait_seconds) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    *error = path + ": cannot open (" + reason(errno) + ")";
    return false;
  }
  if (S_ISDIR(st.st_mode)) {
    *error = path +
             ": is a folder, not a marker file (to fill every file in it, name them: "
             "gapless fill FOLDER/*.c3d -o OUTFOLDER)";
    return false;
  }
  const bool regular = S_ISREG(st.st_mode);
  if (regular && static_cast<double>(st.st_size) > kMaxInputBytes) {
    *error = too_big(path, static_cast<double>(st.st_size));
    return false;
  }
  // O_NONBLOCK so that opening a FIFO with no writer does not hang here.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = path + ": cannot open (" + reason(errno) + ")";
    return false;
  }
  if (S_ISFIFO(st.st_mode)) {
    pollfd p{fd, POLLIN, 0};
    int ready = 0;
    do ready = ::poll(&p, 1, fifo_wait_seconds * 1000);
    while (ready < 0 && errno == EINTR);
    if (ready == 0) {
      ::close(fd);
      *error = path + ": a named pipe (FIFO) that nothing wrote to in " +
               std::to_string(fifo_wait_seconds) + " s; start the program that writes it first";
      return false;
    }
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  bytes->clear();
  // A regular file is read into one buffer of its size (and a byte more, to
  // see the end): growing by chunks would fill and copy it again.
  if (regular) bytes->reserve(static_cast<std::size_t>(st.st_size) + 1);
  constexpr std::size_t kChunk = 1 << 20;
  bool sniffed = regular;  // a regular file's size is already bounded
  for (;;) {
    const std::size_t old = bytes->size();
    const std::size_t room = bytes->capacity() - old;
    const std::size_t want = regular && room > 0 ? room : kChunk;
    bytes->resize(old + want);
    const ssize_t n = ::read(fd, &(*bytes)[old], want);
    if (n < 0) {
      const int err = errno;
      bytes->resize(old);
      if (err == EINTR) continue;
      ::close(fd);
      *error = path + ": read failed (" + reason(err) + ")";
      return false;
    }
    bytes->resize(old + static_cast<std::size_t>(n));
    if (n == 0) break;
    if (!sniffed && bytes->size() >= 65536) {
      sniffed = true;
      if (hopeless_start(*bytes)) {
        bytes->resize(65536);  // enough for the reader to say what it is
        break;
      }
    }
    if (static_cast<double>(bytes->size()) > kMaxInputBytes) {
      ::close(fd);
      *error = path + ": more than 2048 MB arrived from this stream, over the limit of the " +
               "command-line tool; stopped reading (split the trial into shorter parts)";
      bytes->clear();
      return false;
    }
  }
  ::close(fd);
  return true;
}

namespace {

std::string octal_mode(mode_t mode) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%03o", static_cast<unsigned>(mode & 0777));
  return buf;
}

// A symlink that another user planted in a shared folder (sticky and
// world-writable, as /tmp), owned neither by the caller nor by the folder's
// owner: the kernel's protected_symlinks rule does not let a process
// follow it, and the CLI, which follows links itself to replace their
// target, does not either.
bool untrusted_link(const std::string& path) {
  struct stat lst {}, dir {};
  if (::lstat(path.c_str(), &lst) != 0 || !S_ISLNK(lst.st_mode)) return false;
  if (::stat(folder_of(path).c_str(), &dir) != 0) return false;
  const bool shared = (dir.st_mode & S_ISVTX) && (dir.st_mode & S_IWOTH);
  return shared && lst.st_uid != ::geteuid() && lst.st_uid != dir.st_uid;
}

// The file a symlink that points to nothing yet names (its last link's
// target, relative to that link's folder); "" where `path` is not such a
// link. `loop`: the links go round (ELOOP).
std::string dangling_target(const std::string& path, bool* loop) {
  *loop = false;
  struct stat lst {}, st {};
  if (::lstat(path.c_str(), &lst) != 0 || !S_ISLNK(lst.st_mode)) return "";
  if (::stat(path.c_str(), &st) == 0) return "";
  if (errno == ELOOP) {
    *loop = true;
    return "";
  }
  std::string at = path;
  for (int hop = 0; hop < 40; ++hop) {
    char buf[PATH_MAX];
    const ssize_t n = ::readlink(at.c_str(), buf, sizeof buf - 1);
    if (n < 0) return at;  // no longer a link: the file to create
    if (untrusted_link(at)) {
      *loop = true;  // not followed
      return "";
    }
    std::string next(buf, static_cast<std::size_t>(n));
    if (next.empty()) return "";
    if (next[0] != '/') next = folder_of(at) + "/" + next;
    at = next;
  }
  *loop = true;
  return "";
}

}  // namespace

FileId identify(const std::string& path) {
  FileId id;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.device = st.st_dev;
    id.inode = st.st_ino;
  }
  // A symlink to a file not there yet stands for that file.
  bool loop = false;
  const std::string dangling = id.exists ? "" : dangling_target(path, &loop);
  const std::string& named = dangling.empty() ? path : dangling;
  char buf[PATH_MAX];
  const std::string folder = folder_of(named);
  if (::realpath(folder.c_str(), buf) != nullptr) {
    id.normalized = std::string(buf) + "/" + base_name(named);
  } else {
    id.normalized = named;
  }
  return id;
}

bool same_file(const FileId& a, const FileId& b) {
  if (a.exists && b.exists) return a.device == b.device && a.inode == b.inode;
  return lower(a.normalized) == lower(b.normalized);
}


bool write_output(const std::string& path, const std::string& data, std::string* error) {
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  bool loop = false;
  const std::string dangling = exists ? "" : dangling_target(path, &loop);
  if (untrusted_link(path)) {
    *error = path +
             ": is a symlink that another user owns in a shared folder; not followed (as the "
             "kernel's protected_symlinks rule would not)";
    return false;
  }
  if (loop) {
    *error = path + ": is a symlink loop (or a chain through another user's link in a shared "
                    "folder); name an output file";
    return false;
  }
  if (exists && (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode))) {
    // Not a file to replace: write through. A FIFO with no reader would
    // block forever, so it is opened without blocking first.
    const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      *error =
          path + ": cannot write (" +
          (errno == ENXIO ? std::string("a named pipe (FIFO) with no reader") : reason(errno)) +
          ")";
      return false;
    }
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    int err = 0;
    const bool ok = write_all(fd, data, &err);
    ::close(fd);
    if (!ok) *error = path + ": write failed (" + reason(err) + ")";
    return ok;
  }
  if (exists && !S_ISREG(st.st_mode)) {
    *error = path + (S_ISDIR(st.st_mode)
                         ? std::string(": is a folder; name an output file (or give several "
                                       "inputs to write into a folder)")
                         : std::string(": is not a regular file (a block device or socket); "
                                       "refusing to write over it"));
    return false;
  }
  // A file whose owner took every write permission away is not replaced
  // (root could replace it, and would not be asked).
  if (exists && (st.st_mode & 0222) == 0) {
    *error = path + ": is write-protected (mode " + octal_mode(st.st_mode) +
             "); not replaced: name another output, or make it writable first";
    return false;
  }
  // Through a symlink, the file it points to is replaced, not the link; a
  // link to a file not there yet creates that file.
  std::string target = dangling.empty() ? path : dangling;
  char resolved[PATH_MAX];
  if (exists && ::realpath(path.c_str(), resolved) != nullptr) target = resolved;
  std::string tmpl = folder_of(target) + "/." + base_name(target) + ".gapless-XXXXXX";
  const int fd = ::mkstemp(&tmpl[0]);
  if (fd < 0) {
    *error = path + ": cannot write a temporary file in " + folder_of(target) + " (" +
             reason(errno) + ")";
    return false;
  }
  mode_t mode = 0;
  if (exists) {
    mode = st.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  ::fchmod(fd, mode);
  int err = 0;
  bool ok = write_all(fd, data, &err);
  if (ok && ::fsync(fd) != 0) ok = false, err = errno;
  if (::close(fd) != 0 && ok) ok = false, err = errno;
  if (!ok) {
    ::unlink(tmpl.c_str());
    *error = path + ": write failed (" + reason(err) + "); the previous file, if any, is unchanged";
    return false;
  }
  if (::rename(tmpl.c_str(), target.c_str()) != 0) {
    err = errno;
    ::unlink(tmpl.c_str());
    *error = path + ": cannot replace the file (" + reason(err) + ")";
    return false;
  }
  return true;
}


bool update_summary(const std::string& path, const std::string& header,
                    const std::vector<std::pair<std::string, std::string>>& rows,
                    std::string* error) {
  const std::string dir = path.find('/') == std::string::npos
                              ? "."
                              : path.substr(0, path.rfind('/') == 0 ? 1 : path.rfind('/'));
  const int lock = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (lock >= 0) ::flock(lock, LOCK_EX);
  std::string old, ignored;
  std::ostringstream csv;
  csv << header;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
      read_input_bytes(path, &old, &ignored) && old.rfind(header, 0) == 0) {
    std::istringstream lines(old.substr(header.size()));
    std::string line;
    while (std::getline(lines, line)) {
      bool replaced = false;
      for (const auto& row : rows) replaced |= line.rfind(row.first + ",", 0) == 0;
      if (!replaced && !line.empty()) csv << line << "\n";
    }
  }
  for (const auto& row : rows) csv << row.second;
  const bool ok = write_output(path, csv.str(), error);
  if (lock >= 0) ::close(lock);  // releases the lock
  return ok;
}

}  // namespace gapless::cli
