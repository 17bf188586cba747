#pragma once
// The decompressors of the bag formats' chunks, each to a known size. Each throws
// std::runtime_error saying what failed; the caller names the file and the chunk.

#include <cstddef>
#include <cstdint>

#include "activeslam/interop/ros_serialize.hpp"

namespace activeslam::interop::detail {

Bytes zstd_decompress(const std::uint8_t* p, std::size_t n, std::uint64_t size);
Bytes lz4_frame_decompress(const std::uint8_t* p, std::size_t n, std::uint64_t size);
Bytes bz2_decompress(const std::uint8_t* p, std::size_t n, std::uint64_t size);

}  // namespace activeslam::interop::detail
