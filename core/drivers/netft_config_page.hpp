#pragma once
// The ATI Net F/T's configuration page: HTTP GET /netftapi2.xml on the
// sensor's port 80 returns the active configuration as XML, among it
//   <cfgcpf>  counts per force unit     <scfgfu> the force unit  ("N", "lbf", ...)
//   <cfgcpt>  counts per torque unit    <scfgtu> the torque unit ("Nm", "lbf-in", ...)
// (field names as ATI's Net F/T manual and its public sample clients use them;
// unverified against a real sensor here). The RDT records carry counts, so a
// counts-per-unit in deploy.yaml that disagrees with the sensor scales every
// force and every force limit silently; the driver compares them at start-up.

#include <cstdint>
#include <string>

namespace hrcscan::drivers {

/// What the configuration page says about the scale of the RDT counts.
struct NetFtConfiguration {
  double counts_per_force = 0.0;   ///< cfgcpf
  double counts_per_torque = 0.0;  ///< cfgcpt
  std::string force_unit;          ///< scfgfu ("" if the page has none)
  std::string torque_unit;         ///< scfgtu ("" if the page has none)
};

/// Parses the XML text of netftapi2.xml. Returns false with `error` naming the
/// field if cfgcpf or cfgcpt is missing, empty, not a number, or not positive.
bool parse_netft_configuration(const std::string& xml, NetFtConfiguration& out, std::string& error);

enum class ConfigPageResult {
  kOk,         ///< `out` holds the page's values
  kNoAnswer,   ///< nothing listens, or no byte came within the timeout
  kMalformed,  ///< an answer that is not a 200 reply with a parsable page (`error` says how)
};

/// Parses a whole HTTP reply (status line, headers, the page): kOk or kMalformed with `error`.
ConfigPageResult parse_netft_config_reply(const std::string& reply, NetFtConfiguration& out, std::string& error);

/// GET http://address:port/netftapi2.xml within `timeout_s` (HTTP/1.0, the whole body up to 256 KiB).
ConfigPageResult fetch_netft_configuration(const std::string& address, std::uint16_t port, double timeout_s,
                                           NetFtConfiguration& out, std::string& error);

}  // namespace hrcscan::drivers
