#pragma once
// Private to the library: a walk over an ONNX file's protobuf before OpenCV's importer sees
// it. OpenCV 4.6 trusts a tensor's dims over its data: an initializer whose values are
// missing (dims [13, 8], no raw_data) becomes an empty weight blob, and the Gemm layer built
// from it divides by its zero size (SIGFPE). So every tensor the graph holds (initializers,
// Constant nodes' values, in subgraphs too) must carry exactly the values its dims and type
// say, and the protobuf must be well formed; anything else is refused, naming the tensor.

#include <algorithm>
#include <cstdint>
#include <string>

#include "activeslam/common/config_error.hpp"

namespace activeslam::common {

namespace onnx_check_detail {

// ONNX's TensorProto.DataType -> bytes per value in raw_data; 0: not a type we accept.
inline int element_bytes(std::uint64_t t) {
  switch (t) {
    case 1: case 6: case 12: return 4;           // FLOAT, INT32, UINT32
    case 2: case 3: case 9: return 1;            // UINT8, INT8, BOOL
    case 4: case 5: case 10: case 16: return 2;  // UINT16, INT16, FLOAT16, BFLOAT16
    case 7: case 11: case 13: case 14: return 8; // INT64, DOUBLE, UINT64, COMPLEX64
    case 15: return 16;                          // COMPLEX128
    default: return 0;                           // UNDEFINED, STRING, newer types
  }
}

class Walker {
 public:
  Walker(const std::string& bytes, const std::string& path) : b_(bytes), path_(path) {}

  void model() { message(0, b_.size(), Kind::kModel, 0, "model"); }

 private:
  enum class Kind { kModel, kGraph, kNode, kAttribute, kTensor };

  struct Tensor {
    std::string name;
    std::uint64_t dims_product = 1;
    std::string dims;
    std::uint64_t data_type = 0;
    std::uint64_t typed_values = 0;  // in float_data, int32_data, ... together
    std::uint64_t raw_bytes = 0;
    bool has_raw = false;
    bool external = false;
  };

  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw ConfigError(path_, where, problem + " (a corrupt or hand-edited ONNX file?)");
  }
  [[noreturn]] void malformed(const std::string& where, const std::string& problem) const {
    fail(where, "not a well-formed ONNX file: " + problem);
  }

  std::uint64_t varint(size_t& at, size_t end, const std::string& where) const {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (at >= end) malformed(where, "protobuf truncated inside a number at byte " + std::to_string(at));
      const auto c = static_cast<unsigned char>(b_[at++]);
      v |= std::uint64_t{c & 0x7fu} << shift;
      if (!(c & 0x80)) return v;
    }
    malformed(where, "protobuf number longer than 10 bytes at byte " + std::to_string(at));
  }

  // Values of a packed repeated field of the given wire type, in [at, end).
  std::uint64_t packed_count(size_t at, size_t end, int wire, const std::string& where) const {
    if (wire == 5 || wire == 1) {
      const size_t w = wire == 5 ? 4 : 8;
      if ((end - at) % w) malformed(where, "packed fixed-size values of a length not a multiple of " + std::to_string(w));
      return (end - at) / w;
    }
    std::uint64_t n = 0;
    while (at < end) {
      varint(at, end, where);
      ++n;
    }
    return n;
  }

  void message(size_t at, size_t end, Kind kind, int depth, const std::string& where) {
    if (depth > 32) fail(where, "graphs nested deeper than 32");
    Tensor t;
    while (at < end) {
      const std::uint64_t key = varint(at, end, where);
      const int field = static_cast<int>(key >> 3);
      const int wire = static_cast<int>(key & 7);
      if (field == 0) malformed(where, "protobuf field number 0 at byte " + std::to_string(at));
      std::uint64_t value = 0;
      size_t start = at, stop = at;
      switch (wire) {
        case 0: value = varint(at, end, where); break;
        case 1: case 5: {
          const size_t w = wire == 1 ? 8 : 4;
          if (end - at < w) malformed(where, "protobuf truncated at byte " + std::to_string(at));
          at += w;
          break;
        }
        case 2: {
          const std::uint64_t n = varint(at, end, where);
          if (n > end - at)
            malformed(where, "protobuf field of " + std::to_string(n) + " bytes with " +
                            std::to_string(end - at) + " left at byte " + std::to_string(at));
          start = at;
          stop = at + static_cast<size_t>(n);
          at = stop;
          break;
        }
        default:
          malformed(where, "protobuf wire type " + std::to_string(wire) + " at byte " + std::to_string(at));
      }
      switch (kind) {
        case Kind::kModel:
          if (field == 7 && wire == 2) message(start, stop, Kind::kGraph, depth + 1, "graph");
          break;
        case Kind::kGraph:
          if (field == 1 && wire == 2) message(start, stop, Kind::kNode, depth + 1, where + ".node");
          if (field == 5 && wire == 2) message(start, stop, Kind::kTensor, depth + 1, where + ".initializer");
          break;
        case Kind::kNode:
          if (field == 5 && wire == 2) message(start, stop, Kind::kAttribute, depth + 1, where + ".attribute");
          break;
        case Kind::kAttribute:
          if ((field == 5 || field == 10) && wire == 2)  // t, tensors
            message(start, stop, Kind::kTensor, depth + 1, where + ".t");
          if ((field == 6 || field == 11) && wire == 2)  // g, graphs
            message(start, stop, Kind::kGraph, depth + 1, where + ".g");
          break;
        case Kind::kTensor:
          tensor_field(t, field, wire, value, start, stop, where);
          break;
      }
    }
    if (kind == Kind::kTensor) check(t, where);
  }

  void tensor_field(Tensor& t, int field, int wire, std::uint64_t value, size_t start, size_t stop,
                    const std::string& where) {
    auto add_dim = [&](std::uint64_t d) {
      if (static_cast<std::int64_t>(d) < 0) fail(where, "a tensor dimension is negative");
      t.dims += (t.dims.empty() ? "" : ", ") + std::to_string(d);
      // 2^40 values is far beyond any network this project runs; the bound keeps the product
      // from overflowing.
      if (d > 0 && t.dims_product > (std::uint64_t{1} << 40) / d) fail(where, "a tensor of over 2^40 values");
      t.dims_product *= d;
    };
    switch (field) {
      case 1:  // dims
        if (wire == 0) add_dim(value);
        else if (wire == 2)
          for (size_t at = start; at < stop;) add_dim(varint(at, stop, where));
        break;
      case 2: t.data_type = value; break;
      case 4: case 5: case 7: case 10: case 11: {  // float, int32, int64, double, uint64 data
        const int element_wire = field == 4 ? 5 : field == 10 ? 1 : 0;  // fixed32, fixed64, varint
        t.typed_values += wire == 2 ? packed_count(start, stop, element_wire, where) : 1;
        break;
      }
      case 6: ++t.typed_values; break;  // string_data
      case 8: t.name = b_.substr(start, std::min<size_t>(stop - start, 60)); break;
      case 9: t.has_raw = true; t.raw_bytes = stop - start; break;
      case 13: t.external = true; break;
      case 14: t.external = t.external || value == 1; break;
      default: break;
    }
  }

  void check(const Tensor& t, const std::string& where) const {
    const std::string w = where + " '" + t.name + "' [" + t.dims + "]";
    if (t.external) fail(w, "the values are stored outside the file, which this loader does not read");
    if (t.data_type == 8) {  // STRING
      if (t.typed_values != t.dims_product)
        fail(w, "holds " + std::to_string(t.typed_values) + " strings, its dims say " + std::to_string(t.dims_product));
      return;
    }
    const int bytes = element_bytes(t.data_type);
    if (bytes == 0) fail(w, "data_type " + std::to_string(t.data_type) + " is not a tensor type this loader reads");
    if (t.has_raw) {
      if (t.raw_bytes != t.dims_product * static_cast<std::uint64_t>(bytes))
        fail(w, "raw_data holds " + std::to_string(t.raw_bytes) + " bytes, its dims and type say " +
                    std::to_string(t.dims_product * static_cast<std::uint64_t>(bytes)));
      return;
    }
    const std::uint64_t per_value = t.data_type == 14 || t.data_type == 15 ? 2 : 1;  // complex: 2
    if (t.typed_values != t.dims_product * per_value)
      fail(w, "holds " + std::to_string(t.typed_values) + " values, its dims say " +
                  std::to_string(t.dims_product * per_value));
  }

  const std::string& b_;
  const std::string& path_;
};

}  // namespace onnx_check_detail

/// Throws ConfigError naming `path` and the tensor unless `bytes` is a well-formed protobuf
/// whose every tensor holds the values its dims and type say.
inline void check_onnx_tensors(const std::string& bytes, const std::string& path) {
  onnx_check_detail::Walker(bytes, path).model();
}

}  // namespace activeslam::common
