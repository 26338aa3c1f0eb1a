// Trajectory files: the CSV of DESIGN.md, and the front that picks a reader by the file's kind.
#include "armature/trajectories_io.h"

#include "armature/json.h"

#include <fcntl.h>
#include <omp.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

namespace armature {
namespace {

constexpr std::string_view kHeader = "frame,point,x,y";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// What is wrong with a field; the caller adds the file and line.
struct FieldError {
  std::string what;
};

class RowParser {
 public:
  [[noreturn]] void fail(const std::string& what) const { throw FieldError{what}; }

  int parse_id(std::string_view field, const char* name) const {
    field = trim(field);
    int value = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec == std::errc::result_out_of_range) fail(std::string(name) + " id out of range: '" + std::string(field) + "'");
    if (ec != std::errc() || end != field.data() + field.size() || field.empty()) {
      // An integral number written as a float is an id too: numpy's savetxt writes every cell
      // of a float array as 3.000000000000000000e+00.
      double number = 0;
      const auto [stop, error] = std::from_chars(field.data(), field.data() + field.size(), number);
      if (error != std::errc() || stop != field.data() + field.size() || field.empty() || number != std::floor(number)) {
        fail(std::string(name) + " must be an integer id, got '" + std::string(field) + "'");
      }
      if (!(number >= std::numeric_limits<int>::min() && number <= std::numeric_limits<int>::max())) {
        fail(std::string(name) + " id out of range: '" + std::string(field) + "'");
      }
      value = static_cast<int>(number);
    }
    if (value < 0) fail(std::string(name) + " id must be ≥ 0, got " + std::to_string(value));
    return value;
  }

  double parse_coordinate(std::string_view field, const char* name) const {
    field = trim(field);
    double value = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec != std::errc() || end != field.data() + field.size() || field.empty()) {
      fail(std::string(name) + " must be a number of pixels, got '" + std::string(field) + "'");
    }
    if (!std::isfinite(value)) {
      fail(std::string(name) + " must be finite, got '" + std::string(field) + "'");
    }
    return value;
  }
};

// A chunk of whole lines, read by one thread, and what reading it found.
struct Chunk {
  std::string_view text;
  bool mapped = false;     // text is a read-only file mapping, whose pages may be given back
  size_t lines = 0;        // lines in the chunk
  size_t first_line = 0;   // lines of the file before it
  size_t error_line = 0;   // chunk-relative, 1-based; 0: none
  std::string error;
  std::vector<int> ids;    // the first pass's: each row's point id
  int max_frame = 0;
  bool repeated = false;   // the second pass's: a row fills a slot filled before
};

// Calls row(fields, line) for each line of the chunk that is not blank or a comment, with its
// first four fields and its chunk-relative line (1-based), and counts the chunk's lines. A
// FieldError that `row` throws becomes the chunk's error and ends the walk. `columns` is the
// header's number of fields: four named, then any the reader leaves alone.
template <class Row>
void for_each_line(Chunk& chunk, size_t columns, const Row& row) {
  const char* p = chunk.text.data();
  const char* const end = p + chunk.text.size();
  // A mapped file is faulted in a window at a time ahead of the reader (one call, not a fault
  // per page: these are expensive on virtual machines) and given back behind it, so that a large
  // file does not stay resident beside the table it becomes. A page touched again (the one a
  // chunk shares with the next, or in the second pass) is read from the page cache again.
  const uintptr_t page = static_cast<uintptr_t>(::sysconf(_SC_PAGESIZE));
  constexpr uintptr_t kWindow = uintptr_t{8} << 20;
  const uintptr_t stop = reinterpret_cast<uintptr_t>(end);
  uintptr_t released = reinterpret_cast<uintptr_t>(p) / page * page, ahead = released;
  size_t line = 0;
  while (p < end) {
    if (chunk.mapped && reinterpret_cast<uintptr_t>(p) >= ahead) {
      const uintptr_t here = reinterpret_cast<uintptr_t>(p) / page * page;
      if (here > released + kWindow) {
        ::madvise(reinterpret_cast<void*>(released), here - released, MADV_DONTNEED);
        released = here;
      }
      ahead = std::min(here + kWindow, stop);
#ifdef MADV_POPULATE_READ
      ::madvise(reinterpret_cast<void*>(here), ahead - here, MADV_POPULATE_READ);  // advice only: may fail
#endif
    }
    // One scan of the line, cutting it at commas.
    std::string_view fields[4];
    size_t count = 0;
    const char* field = p;
    for (; p < end && *p != '\n'; ++p) {
      if (*p != ',') continue;
      if (count < 4) fields[count] = std::string_view(field, p - field);
      ++count;
      field = p + 1;
    }
    if (count < 4) fields[count] = std::string_view(field, p - field);
    ++count;
    const std::string_view raw(fields[0].data(), p - fields[0].data());
    if (p < end) ++p;  // the newline
    ++line;
    const std::string_view content = trim(raw);
    if ((count == 1 && content.empty()) || (!content.empty() && content.front() == '#')) continue;  // blank, comment
    try {
      if (count != columns) {
        RowParser().fail("expected " + std::to_string(columns) + " fields (frame,point,x,y" +
                         (columns > 4 ? ", then the header's other columns" : "") + "), got " + std::to_string(count));
      }
      row(fields, line);
    } catch (const FieldError& e) {
      chunk.error_line = line;
      chunk.error = e.what;
      break;
    }
  }
  chunk.lines = line;
}

// The chunks' first error in file order, as an Error naming the file and line; none: nothing.
void throw_first_error(const std::vector<Chunk>& chunks, const std::string& source) {
  for (const Chunk& c : chunks) {
    if (c.error_line) throw Error(source + ":" + std::to_string(c.first_line + c.error_line) + ": " + c.error);
  }
}

// The file is read twice, each time in parallel chunks, and holds no rows in between: the first
// pass checks every line's fields and ids and collects the ids; the second parses the
// coordinates into the points × frames table. Dense tracks (20 000 × 300) would otherwise keep
// six million rows beside the table they fill. A file with an error is read once more, serially,
// for the error a reading in file order meets first.
Trajectories parse_csv(std::string_view text, const std::string& source, int threads, bool mapped) {
  // The header is the first non-blank line, "#" before it allowed (numpy's savetxt writes
  // "# frame,point,x,y"); columns after the four named ones are read past.
  size_t header_line = 0;
  size_t columns = 4;
  for (bool found = false; !found;) {
    if (text.empty()) throw Error(source + ": empty file; expected the header '" + std::string(kHeader) + "'");
    const size_t eol = text.find('\n');
    const std::string_view content = trim(text.substr(0, eol));
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
    ++header_line;
    if (content.empty()) continue;
    std::string header;
    for (char c : content) {
      if (c != ' ' && c != '\t') header += c;
    }
    if (!header.empty() && header.front() == '#') header.erase(0, 1);
    const bool extra = header.size() > kHeader.size() && header[kHeader.size()] == ',';
    if (header.compare(0, kHeader.size(), kHeader) != 0 || (header.size() > kHeader.size() && !extra)) {
      throw Error(source + ":" + std::to_string(header_line) + ": expected the header '" +
                  std::string(kHeader) + "' (other columns may follow), got '" + std::string(content) + "'");
    }
    columns = 1 + static_cast<size_t>(std::count(header.begin(), header.end(), ','));
    found = true;
  }
  if (text.size() >= UINT32_MAX) throw Error(source + ": larger than 4 GiB");

  // Chunks of whole lines.
  const int workers = threads > 0 ? threads : omp_get_num_procs();
  const int count = text.size() < (1u << 20) ? 1 : workers;
  std::vector<Chunk> chunks(count);
  for (size_t k = 0, start = 0; k < chunks.size(); ++k) {
    size_t end = k + 1 == chunks.size() ? text.size() : text.size() * (k + 1) / chunks.size();
    end = std::min(text.size(), text.find('\n', std::max<size_t>(end, start)) + 1);
    if (end == 0) end = text.size();  // no newline after `end`
    chunks[k].text = text.substr(start, end - start);
    chunks[k].mapped = mapped;
    start = end;
  }
  // The whole file as one chunk, for the serial readings that find an error in file order.
  auto whole_file = [&] {
    Chunk whole;
    whole.text = text;
    whole.mapped = mapped;
    whole.first_line = header_line;
    return whole;
  };
  // A parse error anywhere comes before every other: the lines are read again in order, every
  // field parsed, up to the first that fails.
  auto throw_first_parse_error = [&] {
    Chunk whole = whole_file();
    const RowParser parser;
    for_each_line(whole, columns, [&](const std::string_view* f, size_t) {
      parser.parse_id(f[0], "frame");
      parser.parse_id(f[1], "point");
      parser.parse_coordinate(f[2], "x");
      parser.parse_coordinate(f[3], "y");
    });
    throw_first_error({whole}, source);
  };

  // First pass: fields and ids.
#pragma omp parallel for num_threads(count) schedule(static, 1)
  for (int k = 0; k < count; ++k) {
    Chunk& c = chunks[k];
    c.ids.reserve(c.text.size() / 32);
    const RowParser parser;
    for_each_line(c, columns, [&](const std::string_view* f, size_t) {
      c.max_frame = std::max(c.max_frame, parser.parse_id(f[0], "frame"));
      c.ids.push_back(parser.parse_id(f[1], "point"));
    });
  }
  size_t total = 0;
  int max_frame = 0, max_id = 0;
  for (size_t k = 0; k < chunks.size(); ++k) {
    Chunk& c = chunks[k];
    c.first_line = k == 0 ? header_line : chunks[k - 1].first_line + chunks[k - 1].lines;
    if (c.error_line) throw_first_parse_error();
    total += c.ids.size();
    max_frame = std::max(max_frame, c.max_frame);
    for (int id : c.ids) max_id = std::max(max_id, id);
  }
  if (total == 0) throw Error(source + ": no observations after the header");

  Trajectories tracks;
  if (max_id <= 4 * static_cast<double>(total)) {  // ids are dense enough for a table
    std::vector<char> seen(static_cast<size_t>(max_id) + 1, 0);
    for (const Chunk& c : chunks) {
      for (int id : c.ids) seen[id] = 1;
    }
    for (int id = 0; id <= max_id; ++id) {
      if (seen[id]) tracks.point_ids.push_back(id);
    }
  } else {
    for (const Chunk& c : chunks) tracks.point_ids.insert(tracks.point_ids.end(), c.ids.begin(), c.ids.end());
    std::sort(tracks.point_ids.begin(), tracks.point_ids.end());
    tracks.point_ids.erase(std::unique(tracks.point_ids.begin(), tracks.point_ids.end()),
                           tracks.point_ids.end());
  }
  for (Chunk& c : chunks) std::vector<int>().swap(c.ids);
  const size_t n = tracks.point_ids.size();
  // A point may miss frames (a tracker loses it); the table is points × frames all the same, so
  // one that the rows would mostly leave empty is refused before it is allocated: a frame id of
  // 10^9 in a small file is a typing error, not 10^9 frames to make room for.
  const int64_t frames = int64_t{max_frame} + 1;
  const int64_t slots = frames * static_cast<int64_t>(n);
  if (slots > 64 * static_cast<int64_t>(total) + (int64_t{1} << 20)) {
    char share[32];
    std::snprintf(share, sizeof share, "%.3g", 100.0 * static_cast<double>(total) / static_cast<double>(slots));
    throw Error(source + ": " + std::to_string(total) + " observations of " + std::to_string(n) +
                " points over frames 0.." + std::to_string(max_frame) + " fill " + share +
                " % of the points × frames table; expected tracks seen in most frames (frame ids count "
                "from 0, each row is one point in one frame)");
  }
  tracks.num_frames = static_cast<int>(frames);
  const bool dense = tracks.point_ids.back() + 1 == static_cast<int>(n);
  auto index_of = [&](int id) {
    return dense ? id
                 : static_cast<int>(std::lower_bound(tracks.point_ids.begin(),
                                                     tracks.point_ids.end(), id) -
                                    tracks.point_ids.begin());
  };
  tracks.p_image.assign(n * tracks.num_frames, Eigen::Vector2d::Constant(std::nan("")));
  // Second pass: the coordinates, into the table. line_of marks each slot filled, by the line
  // that fills it; a slot claimed twice is a repeated row, reported below in file order.
  std::vector<uint32_t> line_of(n * tracks.num_frames, 0);
#pragma omp parallel for num_threads(count) schedule(static, 1)
  for (int k = 0; k < count; ++k) {
    Chunk& c = chunks[k];
    const RowParser parser;
    for_each_line(c, columns, [&](const std::string_view* f, size_t line) {
      const int frame = parser.parse_id(f[0], "frame"), i = index_of(parser.parse_id(f[1], "point"));
      const Eigen::Vector2d xy(parser.parse_coordinate(f[2], "x"), parser.parse_coordinate(f[3], "y"));
      uint32_t none = 0;
      if (!__atomic_compare_exchange_n(&line_of[static_cast<size_t>(frame) * n + i], &none,
                                       static_cast<uint32_t>(c.first_line + line), false, __ATOMIC_RELAXED,
                                       __ATOMIC_RELAXED)) {
        c.repeated = true;
        return;
      }
      tracks.at(frame, i) = xy;
    });
  }
  for (const Chunk& c : chunks) {
    if (c.error_line) throw_first_parse_error();
  }
  if (std::any_of(chunks.begin(), chunks.end(), [](const Chunk& c) { return c.repeated; })) {
    std::fill(line_of.begin(), line_of.end(), 0);
    Chunk whole = whole_file();
    const RowParser parser;
    for_each_line(whole, columns, [&](const std::string_view* f, size_t line) {
      const int frame = parser.parse_id(f[0], "frame"), point = parser.parse_id(f[1], "point");
      uint32_t& first = line_of[static_cast<size_t>(frame) * n + index_of(point)];
      if (first != 0) {
        parser.fail("point " + std::to_string(point) + " at frame " + std::to_string(frame) +
                    " was already given on line " + std::to_string(first));
      }
      first = static_cast<uint32_t>(header_line + line);
    });
    throw_first_error({whole}, source);
  }
  chunks.clear();
  // No row filled a slot twice, so the table is full when there are as many rows as slots.
  if (static_cast<int64_t>(total) < slots) {
    tracks.seen.assign(n * tracks.num_frames, 0);
    for (size_t i = 0; i < n; ++i) {
      for (int t = 0; t < tracks.num_frames; ++t) {
        tracks.seen[i * tracks.num_frames + t] = line_of[static_cast<size_t>(t) * n + i] != 0;
      }
    }
  }
  validate_trajectories(tracks, source);
  return tracks;
}

}  // namespace

Trajectories parse_trajectories_csv(std::string_view text, const std::string& source, int threads) {
  return parse_csv(text, source, threads, false);
}

Trajectories read_trajectories_csv(const std::string& path, int threads) {
  if (path == "-") return parse_trajectories_csv(read_text_file(path), path, threads);
  // Mapped rather than read: the text is scanned once, and copying it would cost as much.
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw Error(path + ": cannot open for reading");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return parse_trajectories_csv(read_text_file(path), path, threads);  // not a regular file: a stream
  }
  const size_t size = static_cast<size_t>(st.st_size);
  if (size == 0) {
    ::close(fd);
    return parse_trajectories_csv(std::string_view(), path, threads);
  }
  // Faulted in as the parser reads it, read ahead sequentially, and given back behind it.
  void* data = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (data == MAP_FAILED) throw Error(path + ": cannot map for reading");
  ::madvise(data, size, MADV_SEQUENTIAL);
  struct Unmap {
    void* data;
    size_t size;
    ~Unmap() { ::munmap(data, size); }
  } unmap{data, size};
  return parse_csv(std::string_view(static_cast<const char*>(data), size), path, threads, true);
}

std::string trajectories_to_csv(const Trajectories& tracks) {
  std::string out(kHeader);
  out += '\n';
  char buf[128];
  for (int t = 0; t < tracks.num_frames; ++t) {
    for (int i = 0; i < tracks.num_points(); ++i) {
      if (!tracks.visible(t, i)) continue;
      // to_chars without a precision writes the shortest text that reads back to the same double;
      // two ints and two doubles take at most 11 + 11 + 24 + 24 characters, well inside buf.
      char* p = buf;
      char* const end = buf + sizeof buf - 1;  // room for each separator
      p = std::to_chars(p, end, t).ptr;
      *p++ = ',';
      p = std::to_chars(p, end, tracks.point_ids[i]).ptr;
      *p++ = ',';
      p = std::to_chars(p, end, tracks.at(t, i).x()).ptr;
      *p++ = ',';
      p = std::to_chars(p, end, tracks.at(t, i).y()).ptr;
      *p++ = '\n';
      out.append(buf, p);
    }
  }
  return out;
}

void write_trajectories_csv(const Trajectories& tracks, const std::string& path) {
  write_text_file_atomic(path, trajectories_to_csv(tracks));
}

Trajectories read_trajectories(const std::string& path, int threads) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".mat") return read_hopkins_mat(path).tracks;
  if (ext == ".csv" || ext.empty()) return read_trajectories_csv(path, threads);
  throw Error(path + ": unknown kind of trajectory file '" + ext +
              "' (expected .csv: frame,point,x,y rows, or .mat: a Hopkins 155 sequence)");
}

}  // namespace armature
