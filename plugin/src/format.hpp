// Numbers in the plugin's messages, written one way (not a public header).
#pragma once

#include <sstream>
#include <string>

namespace cddr::detail {

/// A number in a message, as an ostream writes it (6 significant digits).
inline std::string formatValue(double value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

}  // namespace cddr::detail
