// The Kobuki's feedback stream: what activeslam_kobuki does with the bytes of its serial port
// (FeedbackParser::feed, in pieces of any size). The parser must not crash, must deliver only
// packets it counted, and must not hold on to more than one packet's worth of bytes. (A
// packet without sub-payloads, AA 55 00 00, is valid and comes out empty.)

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "activeslam/drivers/kobuki_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace activeslam::drivers::kobuki;
  if (size == 0) return 0;
  // The first byte picks the size of the reads the port hands over.
  const size_t piece = 1 + data[0] % 64;
  FeedbackParser parser;
  std::vector<Feedback> out;
  for (size_t at = 1; at < size; at += piece) {
    const size_t n = at + piece <= size ? piece : size - at;
    parser.feed(data + at, n, out);
    // Header (2) + length (1) + up to 255 payload bytes + checksum (1).
    if (parser.pending() > 2 + 1 + 255 + 1) std::abort();
  }
  if (out.size() != parser.stats().packets) std::abort();
  return 0;
}
