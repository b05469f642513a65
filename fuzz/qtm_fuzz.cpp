// libFuzzer target: the QTM real-time packets a live server sends (mocap_io/qtm_protocol.h) on
// arbitrary bytes, split into packets as the client does: every data packet decodes or throws
// InputError, every XML packet's labels parse or throw InputError; a crash, a sanitizer report or
// another exception is a finding.
#include <cmath>
#include <cstdint>
#include <span>

#include "core/error.h"
#include "mocap_io/qtm_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace boneless::mocap::qtm;
  PacketAssembler assembler("fuzz");
  // Fed in two pieces, as a socket may deliver them.
  const std::size_t half = size / 2;
  try {
    assembler.feed(std::span(data, half));
    assembler.feed(std::span(data + half, size - half));
    while (auto p = assembler.next()) {
      try {
        if (p->type == std::uint32_t(PacketType::kData)) {
          const Frame3d f = decode_data_3d(*p, "fuzz");
          if (!f.residuals.empty() && f.residuals.size() != f.positions.size()) __builtin_trap();
        } else if (p->type == std::uint32_t(PacketType::kXml)) {
          const Parameters3d params = decode_parameters_xml(packet_text(*p), "fuzz");
          if (params.frequency < 0 || std::isnan(params.frequency)) __builtin_trap();
        } else {
          (void)packet_text(*p);
        }
      } catch (const boneless::InputError&) {
      }
    }
  } catch (const boneless::InputError&) {  // a header that cannot be resynchronised
  }
  return 0;
}
