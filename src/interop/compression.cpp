#include "compression.hpp"

#include <bzlib.h>
#include <lz4frame.h>
#include <zstd.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace activeslam::interop::detail {

namespace {
// A chunk's size comes from the file: refuse, before allocating it, a size beyond what the
// compressed bytes can hold (max_ratio) or beyond 1 GiB (rosbag2 and rosbag write chunks of
// 1 to 768 KiB by default).
void check_size(std::uint64_t size, std::size_t n, std::uint64_t max_ratio) {
  if (size > (std::uint64_t{1} << 30) || size > max_ratio * n + 4096)
    throw std::runtime_error("a chunk of " + std::to_string(n) + " bytes claiming " +
                             std::to_string(size) + " bytes uncompressed");
}
}  // namespace

Bytes zstd_decompress(const std::uint8_t* p, std::size_t n, std::uint64_t size) {
  const unsigned long long framed = ZSTD_getFrameContentSize(p, n);
  if (framed == ZSTD_CONTENTSIZE_ERROR) throw std::runtime_error("zstd: not a zstd frame");
  if (framed != ZSTD_CONTENTSIZE_UNKNOWN && framed != size)
    throw std::runtime_error("a zstd frame of " + std::to_string(framed) + " bytes in a chunk of " +
                             std::to_string(size));
  check_size(size, n, std::uint64_t{1} << 20);
  Bytes out(size);
  const std::size_t r = ZSTD_decompress(out.data(), out.size(), p, n);
  if (ZSTD_isError(r)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(r));
  if (r != size) throw std::runtime_error("zstd data of " + std::to_string(r) + " bytes, not the " +
                                          std::to_string(size) + " the chunk says");
  return out;
}

Bytes lz4_frame_decompress(const std::uint8_t* p, std::size_t n, std::uint64_t size) {
  check_size(size, n, 256);  // LZ4's best ratio is about 255
  Bytes out(size);
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
    throw std::runtime_error("lz4: cannot create a decompression context");
  std::size_t done_out = 0, done_in = 0, r = 1;
  while (r != 0 && done_in < n) {
    std::size_t out_len = out.size() - done_out, in_len = n - done_in;
    r = LZ4F_decompress(ctx, out.data() + done_out, &out_len, p + done_in, &in_len, nullptr);
    if (LZ4F_isError(r)) break;
    done_out += out_len;
    done_in += in_len;
    if (out_len == 0 && in_len == 0) break;
  }
  LZ4F_freeDecompressionContext(ctx);
  if (LZ4F_isError(r)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(r));
  if (r != 0 || done_out != size)
    throw std::runtime_error("lz4 data of " + std::to_string(done_out) + " bytes, not the " +
                             std::to_string(size) + " the chunk says");
  return out;
}

Bytes bz2_decompress(const std::uint8_t* p, std::size_t n, std::uint64_t size) {
  check_size(size, n, std::uint64_t{1} << 20);
  if (size > std::numeric_limits<unsigned>::max() || n > std::numeric_limits<unsigned>::max())
    throw std::runtime_error("a bz2 chunk over 4 GiB");
  Bytes out(size);
  unsigned out_len = static_cast<unsigned>(size);
  const int r = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &out_len,
                                           const_cast<char*>(reinterpret_cast<const char*>(p)),
                                           static_cast<unsigned>(n), 0, 0);
  if (r != BZ_OK) throw std::runtime_error("bz2: error " + std::to_string(r));
  if (out_len != size)
    throw std::runtime_error("bz2 data of " + std::to_string(out_len) + " bytes, not the " +
                             std::to_string(size) + " the chunk says");
  return out;
}

}  // namespace activeslam::interop::detail
