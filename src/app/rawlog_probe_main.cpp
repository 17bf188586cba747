// activeslam_rawlog_probe FILE HEADROOM_BYTES: reads an MRPT rawlog in a process of its own,
// its address space limited, for slam::read_rawlog_guarded (which runs it and reads its exit
// status and the refusal it writes to descriptor 3; include/activeslam/slam/rawlog.hpp).
#include <cstdlib>
#include <iostream>
#include <string>

#include "activeslam/slam/rawlog.hpp"

int main(int argc, char** argv) {
  char* end = nullptr;
  const unsigned long long headroom = argc == 3 ? std::strtoull(argv[2], &end, 10) : 0;
  if (argc != 3 || end == argv[2] || *end != '\0' || headroom == 0) {
    std::cerr << "usage: activeslam_rawlog_probe FILE HEADROOM_BYTES (run by activeslam_rawlog)\n";
    return 64;
  }
  return activeslam::slam::probe_rawlog(argv[1], static_cast<std::size_t>(headroom),
                                        activeslam::slam::kRawlogProbeVerdictFd);
}
