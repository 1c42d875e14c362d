#include <string>

#include "io/session_log/session_log.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

void session_log(std::string_view bytes) {
  try {
    io::replay_session_log_bytes(
        bytes, "fuzz.vlog", [](const std::string&) {}, [](const RawScan&, const PosePrior&) {},
        [](const io::LoggedDrive&) {});
  } catch (const io::SessionLogError&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::session_log)
