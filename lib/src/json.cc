// JSON and text-file helpers shared by every reader and writer.
#include "armature/json.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <system_error>

namespace armature {

std::string shortest_text(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

std::string whole_number_text(double v) {
  char buf[400];  // the largest double has 309 digits
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed).ptr);
}

namespace {
// The whole file in a buffer that is not zeroed first.
std::pair<std::unique_ptr<char[]>, size_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path + ": cannot open for reading");
  const std::streamsize size = in.tellg();
  if (size < 0) throw Error(path + ": cannot tell its size");
  std::unique_ptr<char[]> buffer(new char[static_cast<size_t>(size) + 1]);
  in.seekg(0);
  if (!in.read(buffer.get(), size)) throw Error(path + ": read error");
  return {std::move(buffer), static_cast<size_t>(size)};
}

}  // namespace

std::string read_text_file(const std::string& path) {
  struct stat st {};
  if (path == "-" || (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))) {
    // Standard input, a pipe or a device: no size to take first.
    std::ifstream named;
    if (path != "-") {
      named.open(path, std::ios::binary);
      if (!named) throw Error(path + ": cannot open for reading");
    }
    std::istream& in = path == "-" ? std::cin : named;
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw Error(path + ": read error");
    return text;
  }
  const auto [buffer, size] = read_file(path);
  return std::string(buffer.get(), size);
}

namespace {

// Writes all of `text` to `fd`; false on an error (errno set).
bool write_all(int fd, const std::string& text) {
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

std::string errno_text() { return std::strerror(errno); }

// The temporaries of `name` in `dir` that an earlier write left when it was killed: their
// writer's process no longer exists.
void remove_stale_temporaries(const std::filesystem::path& dir, const std::string& prefix) {
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string file = it->path().filename().string();
    if (file.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = file.substr(prefix.size());  // "<pid>-XXXXXX"
    long pid = 0;
    const auto [ptr, err] = std::from_chars(rest.data(), rest.data() + rest.size(), pid);
    if (err != std::errc() || ptr == rest.data() || *ptr != '-' || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) ::unlink(it->path().c_str());
  }
}

}  // namespace

void write_text_file_atomic(const std::string& given, const std::string& text) {
  namespace fs = std::filesystem;
  if (given == "-") {
    if (!write_all(STDOUT_FILENO, text)) throw Error("-: cannot write to standard output: " + errno_text());
    return;
  }
  if (given.empty()) throw Error("an empty output path");
  // A link is followed: the file it names is replaced, the link kept.
  std::string path = given;
  struct stat st {};
  if (::lstat(given.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    std::error_code ec;
    const fs::path target = fs::weakly_canonical(given, ec);
    if (ec) throw Error(given + ": cannot resolve the link: " + ec.message());
    path = target.string();
  }
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) throw Error(given + ": is a directory");
    // A device or a FIFO is written as it is, never replaced by a file.
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) throw Error(given + ": cannot open for writing: " + errno_text());
    const bool ok = write_all(fd, text);
    const std::string why = ok ? "" : errno_text();
    ::close(fd);
    if (!ok) throw Error(given + ": write error: " + why);
    return;
  }
  // A fresh temporary beside the target, its name unpredictable and created exclusively (a
  // name that exists, a planted link included, is never opened), then renamed over the target.
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = "." + target.filename().string() + ".partial-";
  remove_stale_temporaries(dir, prefix);
  std::string temp = (dir / (prefix + std::to_string(::getpid()) + "-XXXXXX")).string();
  const int fd = ::mkostemp(temp.data(), O_CLOEXEC);
  if (fd < 0) throw Error(given + ": cannot create a file in " + dir.string() + ": " + errno_text());
  const bool written = write_all(fd, text) && ::fsync(fd) == 0;
  const std::string why = written ? "" : errno_text();
  if (::close(fd) != 0 || !written) {
    ::unlink(temp.c_str());
    throw Error(given + ": write error: " + (why.empty() ? errno_text() : why));
  }
  // mkostemp's 0600, widened as a new file would be (the umask applies).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(temp.c_str(), 0666 & ~mask);
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string error = errno_text();
    ::unlink(temp.c_str());
    throw Error(given + ": cannot write: " + error);
  }
}

nlohmann::ordered_json parse_json(const std::string& text, const std::string& source) {
  // The nesting, counted outside strings, before the parser sees it.
  int depth = 0;
  bool in_string = false;
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (in_string) {
      if (c == '\\') ++k;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        throw Error(source + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels (at byte " +
                    std::to_string(k + 1) + ")");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::out_of_range& e) {
    throw Error(source + ": a number out of range (" + e.what() + ")");
  } catch (const nlohmann::json::exception& e) {
    throw Error(source + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw Error(source + ": expected a JSON object");
  return j;
}

const nlohmann::ordered_json& json_array(const nlohmann::ordered_json& j, const char* key,
                                         const std::string& where) {
  if (!j.contains(key) || !j.at(key).is_array()) {
    throw Error(where + ": \"" + key + "\" must be an array");
  }
  return j.at(key);
}

nlohmann::ordered_json track_to_json(const std::vector<Eigen::Vector2d>& track) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& p : track) {
    if (p.allFinite()) {
      out.push_back({p.x(), p.y()});
    } else {
      out.push_back(nullptr);  // a frame where it is not seen
    }
  }
  return out;
}

std::vector<Eigen::Vector2d> json_track(const nlohmann::ordered_json& j, const char* key, int frames,
                                        const std::string& where) {
  const auto xys = json_field<std::vector<std::optional<std::array<double, 2>>>>(j, key, where);
  if (static_cast<int>(xys.size()) != frames) {
    throw Error(where + "." + key + ": expected " + std::to_string(frames) +
                " positions (one per frame), got " + std::to_string(xys.size()));
  }
  std::vector<Eigen::Vector2d> out;
  out.reserve(xys.size());
  for (const auto& xy : xys) {
    out.push_back(xy ? Eigen::Vector2d((*xy)[0], (*xy)[1]) : Eigen::Vector2d::Constant(std::nan("")));
  }
  return out;
}

}  // namespace armature
