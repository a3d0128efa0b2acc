// The resolved scenario as YAML text (toYaml), written from the declared
// fields in their order, each section once.
#include "key_tree.hpp"
#include "loader.hpp"
#include "scenario_schema.hpp"
#include "scenario_yaml.hpp"

#include <sstream>

namespace cddr::scenario {

std::string toYaml(const Scenario& s) {
  std::ostringstream o;
  o << "# cddr scenario, fully resolved: every key, defaults filled in (SI units).\n";
  if (!s.source_file.empty())  // one comment line, whatever bytes the path holds
    o << "# loaded from: " << yaml::printable(s.source_file, kMaxShownPath) << "\n";
  std::vector<std::string> open;  // the sections written so far, outermost first
  for (const schema::Field& f : schema::fields()) {
    const std::vector<std::string> parts = tree::split(f.path);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    open.resize(common);
    for (std::size_t d = common; d + 1 < parts.size(); ++d) {
      o << std::string(2 * d, ' ') << parts[d] << ":\n";
      open.push_back(parts[d]);
    }
    o << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << schema::yamlValue(f, s) << "\n";
  }
  return o.str();
}

}  // namespace cddr::scenario
