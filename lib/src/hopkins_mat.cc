// Hopkins 155 MAT files, read with matio.
#include "armature/trajectories_io.h"

#include "armature/json.h"

#include <matio.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <vector>

namespace armature {
namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

VarPtr read_double(mat_t* mat, const char* name, const std::string& path) {
  VarPtr v(Mat_VarRead(mat, name));
  if (!v) throw Error(path + ": no variable '" + name + "' (or it cannot be read)");
  if (v->class_type != MAT_C_DOUBLE || v->isComplex || !v->data) {
    throw Error(path + ": variable '" + name + "' must be a real double array");
  }
  return v;
}

// A data element's tag at `p` (8 bytes available): its type and size, and where its data starts
// (the small format packs up to 4 bytes into the tag).
struct Tag {
  uint32_t type = 0, bytes = 0;
  size_t header = 8;  // bytes before the data
};
Tag tag_at(const unsigned char* p) {
  uint32_t w[2];
  std::memcpy(w, p, 8);
  if (w[0] >> 16) return {w[0] & 0xffff, w[0] >> 16, 4};
  return {w[0], w[1], 8};
}

constexpr uint32_t kMiInt8 = 1, kMiInt32 = 5, kMiUint32 = 6, kMiMatrix = 14, kMiCompressed = 15;

// The MAT container walked before matio reads it. matio sizes its allocations from the headers
// it reads (a variable's rank, name and dimensions, a cell's or struct's contents), so a file of
// a few hundred bytes could make it allocate gigabytes (the fuzzer found one). Every variable must
// be a numeric or character array with a header that fits its element, a name of at most 63
// bytes and at most kMaxMatValues values. Only each variable's header is inflated.
void check_container(const std::string& path) {
  const std::string file = read_text_file(path);
  const auto* bytes = reinterpret_cast<const unsigned char*>(file.data());
  const auto refuse = [&](size_t at, const std::string& what) {
    throw Error(path + ": byte " + std::to_string(at) + ": " + what);
  };
  if (file.size() < 128) throw Error(path + ": not a MATLAB file (" + std::to_string(file.size()) + " bytes)");
  uint16_t version;
  std::memcpy(&version, bytes + 124, 2);
  if (file.compare(126, 2, "IM") != 0) {
    throw Error(path + ": not a little-endian MATLAB 5 file (the files MATLAB writes with -v6 or -v7)");
  }
  if (version != 0x0100) throw Error(path + ": MATLAB file version " + std::to_string(version) +
                                     " is not read (save with -v7; -v7.3 is HDF5)");
  for (size_t at = 128; at < file.size();) {
    if (file.size() - at < 8) refuse(at, "a truncated element");
    const Tag outer = tag_at(bytes + at);
    if (outer.header != 8 || outer.bytes > file.size() - at - 8) {
      refuse(at, "an element of " + std::to_string(outer.bytes) + " bytes, the file has " +
                     std::to_string(file.size() - at - 8) + " left");
    }
    // The variable's first bytes, enough for its flags, dimensions, name and data tag, and how
    // many bytes it has; a compressed one is inflated into a small buffer (its head kept) until
    // it has shown the size its tag declares, or ended.
    constexpr size_t kHeader = 512;
    std::string head;
    size_t size = 0;
    if (outer.type == kMiCompressed) {
      z_stream z{};
      if (inflateInit(&z) != Z_OK) refuse(at, "cannot start zlib");
      z.next_in = const_cast<unsigned char*>(bytes + at + 8);
      z.avail_in = outer.bytes;
      std::vector<unsigned char> buffer(1 << 16);
      const auto declared = [&] { return head.size() < 8 ? SIZE_MAX : 8 + size_t{tag_at(reinterpret_cast<const unsigned char*>(head.data())).bytes}; };
      int status = Z_OK;
      while (status == Z_OK && size < declared()) {
        z.next_out = buffer.data();
        z.avail_out = static_cast<uInt>(buffer.size());
        status = inflate(&z, Z_NO_FLUSH);
        const size_t got = buffer.size() - z.avail_out;
        if (head.size() < kHeader) head.append(reinterpret_cast<const char*>(buffer.data()), std::min(got, kHeader - head.size()));
        size += got;
      }
      inflateEnd(&z);
      if (status != Z_OK && status != Z_STREAM_END) refuse(at, "corrupt compressed data");
    } else if (outer.type == kMiMatrix) {
      head = file.substr(at, std::min<size_t>(8 + outer.bytes, kHeader));
      size = 8 + outer.bytes;
    } else {
      refuse(at, "an element of type " + std::to_string(outer.type) + " where a variable was expected");
    }
    // head: the matrix tag, then array flags, dimensions and name, each a tag and its data.
    const auto* h = reinterpret_cast<const unsigned char*>(head.data());
    size_t pos = 0;
    const auto left = [&] { return pos < head.size() ? head.size() - pos : 0; };
    const auto next = [&](uint32_t type, const char* what) {
      if (left() < 8) refuse(at, std::string("a variable without its ") + what);
      const Tag t = tag_at(h + pos);
      if (t.type != type || t.bytes > left() - t.header) {
        refuse(at, std::string("a variable whose ") + what + " is malformed or longer than " +
                       std::to_string(kHeader) + " bytes");
      }
      const unsigned char* data = h + pos + t.header;
      pos += t.header == 4 ? 8 : 8 + (t.bytes + 7) / 8 * 8;
      return std::make_pair(data, t.bytes);
    };
    if (head.size() < 8 || tag_at(h).type != kMiMatrix) refuse(at, "a compressed element that is not a variable");
    const uint32_t matrix_bytes = tag_at(h).bytes;
    if (matrix_bytes > size - 8) {
      refuse(at, "a variable that declares " + std::to_string(matrix_bytes) + " bytes and holds " + std::to_string(size - 8));
    }
    pos = 8;
    const auto [flags, flag_bytes] = next(kMiUint32, "array flags");
    const auto [dims, dim_bytes] = next(kMiInt32, "dimensions");
    const auto [name, name_bytes] = next(kMiInt8, "name");
    if (flag_bytes != 8) refuse(at, "array flags of " + std::to_string(flag_bytes) + " bytes, expected 8");
    const int kind = flags[0];  // mxCLASS: 4 char, 6 double, 7 single, 8–15 integers
    if (kind != 4 && !(kind >= 6 && kind <= 15)) {
      refuse(at, "a variable of MATLAB class " + std::to_string(kind) + " (a cell, struct, object or sparse "
                 "array); only numeric and character arrays are read");
    }
    if (dim_bytes < 8 || dim_bytes % 4 != 0) refuse(at, "a variable with " + std::to_string(dim_bytes) + " bytes of dimensions");
    if (name_bytes > 63) refuse(at, "a variable name of " + std::to_string(name_bytes) + " bytes (at most 63)");
    double values = 1;
    for (uint32_t k = 0; k < dim_bytes / 4; ++k) {
      int32_t d;
      std::memcpy(&d, dims + 4 * k, 4);
      if (d < 0) refuse(at, "a negative dimension");
      values *= d;
    }
    const std::string variable = "variable '" + std::string(reinterpret_cast<const char*>(name), name_bytes) + "'";
    if (values > kMaxMatValues) {
      refuse(at, variable + " holds " + whole_number_text(values) + " values, more than " +
                     whole_number_text(kMaxMatValues) + " (the reader's limit)");
    }
    // Its (real) data: exactly its values, within the variable. matio reads no more than the data
    // holds and leaves the rest of the array zero.
    if (left() < 8) refuse(at, variable + " without its data, or a header longer than " + std::to_string(kHeader) + " bytes");
    const Tag data = tag_at(h + pos);
    static const std::map<uint32_t, int> kSize = {{1, 1}, {2, 1}, {3, 2}, {4, 2}, {5, 4}, {6, 4}, {7, 4},
                                                  {9, 8}, {12, 8}, {13, 8}, {16, 1}, {17, 2}, {18, 4}};
    const auto element = kSize.find(data.type);
    if (element == kSize.end()) refuse(at, variable + " with data of type " + std::to_string(data.type));
    if (data.bytes != values * element->second || pos + data.header + data.bytes > 8 + size_t{matrix_bytes}) {
      refuse(at, variable + " holds " + std::to_string(data.bytes) + " bytes of data for " + whole_number_text(values) +
                     " values of " + std::to_string(element->second) + " bytes");
    }
    at += 8 + (outer.type == kMiCompressed ? outer.bytes : (outer.bytes + 7) / 8 * 8);
  }
}

}  // namespace

HopkinsMat read_hopkins_mat(const std::string& path) {
  check_container(path);
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw Error(path + ": cannot open as a MATLAB file");
  const VarPtr y = read_double(mat.get(), "y", path);
  if (y->rank != 3 || y->dims[0] != 3) throw Error(path + ": 'y' must be 3 × points × frames");
  const size_t points = y->dims[1], frames = y->dims[2];
  const VarPtr s = read_double(mat.get(), "s", path);
  if (static_cast<size_t>(s->nbytes / sizeof(double)) != points) {
    throw Error(path + ": 's' must hold one label per point (" + std::to_string(points) + ")");
  }
  if (points == 0 || frames == 0) throw Error(path + ": 'y' holds no points or no frames");
  HopkinsMat seq;
  const double* yd = static_cast<const double*>(y->data);
  std::vector<std::vector<Eigen::Vector2d>> p(frames, std::vector<Eigen::Vector2d>(points));
  for (size_t f = 0; f < frames; ++f) {
    for (size_t i = 0; i < points; ++i) {
      const double* h = yd + 3 * (i + points * f);  // column-major
      p[f][i] = Eigen::Vector2d(h[0], h[1]) / h[2];
    }
  }
  seq.tracks = Trajectories::from_frames(p);
  const double* sd = static_cast<const double*>(s->data);
  for (size_t i = 0; i < points; ++i) {
    if (!(sd[i] >= 1 && sd[i] <= static_cast<double>(points)) || sd[i] != std::floor(sd[i])) {
      throw Error(path + ": 's' label of point " + std::to_string(i) + " must be an integer in [1, " +
                  std::to_string(points) + "] (one group per point at most)");
    }
    seq.labels.push_back(static_cast<int>(sd[i]) - 1);
  }
  seq.groups = *std::max_element(seq.labels.begin(), seq.labels.end()) + 1;
  validate_trajectories(seq.tracks, path);
  return seq;
}

}  // namespace armature
